"""Capillary verification against solutions nobody tuned (docs/theory.md): the static
drop's Laplace jump and spurious currents, the mode-n oscillation against Rayleigh and
Lamb (period and viscous decay), the square drop rounding and the coalescence.

Each function runs the solver and returns :class:`~evapsph.verification.checks.Check`s
with the measured figures; ``evapsph validate`` runs the long versions
(:mod:`evapsph.verification.report`), the test suite the same functions with shorter
settings.
"""
from __future__ import annotations

import math

import numpy as np

from evapsph.analysis import diagnostics as dg
from evapsph.theory.lattice import predicted_mode2_error
from evapsph.theory.solutions import lamb_decay_rate_sphere, lamb_period_sphere
from evapsph.config import load_config
from evapsph.engine.solver import Simulation, SimulationUnstable
from evapsph.physics.phases import BOUNDARY, LIQUID
from evapsph.verification.checks import (Check, advance_sampling, variant_suffix, damped_sine_fit,  # noqa: F401
    decay_rate, oscillation_period, rayleigh_period)


def _at_rest(centre, radius: float, margin: float):
    """A sampler of a drop at rest: (t, Laplace jump, largest fluid speed), the jump between
    the particles at least ``margin`` inside and outside the surface (dg.pressure_jump)."""
    def sample(s):
        st = s.state
        return (s.t, dg.pressure_jump(st.x, st.phase, st.p, centre, radius, margin),
                float(np.hypot(*st.v[st.phase != BOUNDARY].T).max()))
    return sample


def static_drop(r_over_dx: float = 15, end_time: float = 5e-3, radius: float = 3e-4, box: float = 1.6e-3,
                **over) -> list[Check]:
    """A drop at rest in a square box of side ``box`` (rounded to whole dx): Laplace jump
    sigma/R and spurious currents (docs/theory.md)."""
    dx = radius / r_over_dx
    box = 2 * round(0.5 * box / dx) * dx
    sets = [f"domain.dx={dx!r}", f"domain.width={box!r}", f"domain.height={box!r}",
            f"droplets.0.x={box / 2!r}", f"droplets.0.y={box / 2!r}", f"droplets.0.radius={radius!r}"]
    sets += [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("static-droplet", sets)
    sim = Simulation(cfg)
    sigma, rho_l = cfg.liquid.sigma, cfg.liquid.rho
    centre = (box / 2, box / 2)

    rows = np.array(advance_sampling(sim, end_time, end_time / 50, _at_rest(centre, radius, 2 * sim.support)))
    t, jump, vmax = rows.T
    late = t >= 0.5 * end_time
    dp = float(jump[late].mean())
    u_cap = math.sqrt(sigma / (rho_l * radius))
    series = {"t": t, "jump": jump, "vmax": vmax}
    return [
        Check(f"static drop R/dx={r_over_dx:g}{variant_suffix(cfg)}: Laplace jump", dp, sigma / radius,
              0.10 if r_over_dx < 15 else 0.05, "Pa", details={"R/dx": r_over_dx}, series=series),
        Check(f"static drop R/dx={r_over_dx:g}{variant_suffix(cfg)}: max speed at end / sqrt(sigma/(rho R))", float(vmax[-1] / u_cap),
              0.0, 0.05, "", kind="max", details={"u_cap": u_cap}, series=series,
              expected="" if r_over_dx >= 15 else (
                  "the spurious currents of a coarse drop: the colour field's curvature errs by about dx/R (measured "
                  "0.119 / 0.067 u_c at R/dx = 7.5 with h = 1.3 / 1.35 dx, 0.0067 / 0.0043 at R/dx = 15)")),
    ]


def _mode_signal(r_over_dx, end_time, radius, amplitude, mode, over, angle=0.0, box=1.6e-3):
    """Run a drop started with the potential flow of surface mode ``mode`` with a crest at
    ``angle`` degrees; returns the resolved config and the sampled (t, m r^n cos(n (theta -
    angle)) moment, and the mean non-affine displacement D^2_min (dx^2) at the end of the
    liquid that starts 3 dx or more inside the surface (diagnostics.nonaffine_displacement)."""
    dx = radius / r_over_dx
    box = 2 * round(0.5 * box / dx) * dx
    sets = [f"domain.dx={dx!r}", f"domain.width={box!r}", f"domain.height={box!r}",
            f"droplets.0.x={box / 2!r}", f"droplets.0.y={box / 2!r}", f"droplets.0.radius={radius!r}",
            f"droplets.0.amplitude={amplitude!r}", f"droplets.0.mode={mode}",
            f"droplets.0.mode_angle={angle!r}"]
    sets += [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("oscillating-droplet", sets)
    sim = Simulation(cfg)
    x0 = sim.state.x.copy()
    inner = (sim.state.phase == LIQUID) & (np.hypot(x0[:, 0] - box / 2, x0[:, 1] - box / 2) < radius - 3 * dx)
    rows = np.array(advance_sampling(sim, end_time, end_time / 200, lambda s: (
        s.t, dg.mode_moment(s.state.x, s.state.phase, s.state.m, mode, angle))))
    d2 = float(np.nanmean(dg.nonaffine_displacement(x0, sim.state.x, inner, dx)))
    return cfg, rows[:, 0], rows[:, 1], d2


def oscillating_drop(r_over_dx: float = 15, end_time: float = 5e-3, radius: float = 3e-4,
                     amplitude: float = 0.1, mode: int = 2, angle: float = 0.0, box: float = 1.6e-3,
                     **over) -> list[Check]:
    """A drop started with the potential flow of surface mode ``mode`` (amplitude in m/s
    at the surface, a crest at ``angle`` degrees from the lattice's x axis): its period from
    the zero crossings of the moment sum m r^n cos(n (theta - angle)) against the 2D
    Rayleigh value (``box``: the square box's side, rounded to whole dx)."""
    cfg, t, d, d2 = _mode_signal(r_over_dx, end_time, radius, amplitude, mode, over, angle, box)
    T = oscillation_period(t, d)
    ref = rayleigh_period(mode, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, radius)
    key = "Ixx-Iyy" if mode == 2 else f"mode-{mode} moment"
    name = f"mode-{mode} oscillation R/dx={r_over_dx:.3g}, h={cfg.domain.h_factor:g} dx{variant_suffix(cfg, h=False)}"
    if angle:
        name += f", crest at {angle:g} deg"
    fit = damped_sine_fit(t, d)
    default_lattice = (cfg.numerics.kernel == "hyperbolic" and cfg.domain.h_factor == 1.3 and mode == 2
                       and cfg.domain.lattice == "square" and not cfg.numerics.gradient_correction)
    return [Check(name + ": period", T, ref, 0.10, "s", series={"t": t, key: d},
                  details={"fit_period": fit["period"], "fit_decay_rate": fit["decay_rate"], "nonaffine_d2": d2},
                  expected="the square lattice's shear modulus at h = 1.3 dx, predicted -10.7 % "
                           "(docs/verification.md)" if default_lattice else "")]


def static_sphere(end_time: float = 3e-3, **over) -> list[Check]:
    """The sphere of ``static-droplet-axisymmetric`` (R/dx = 15) at rest: its Laplace jump
    2 sigma / R at ``end_time`` (the liquid within R/2 of the centre less the gas beyond
    1.5 R, particle means) and the largest speed from 1 ms on, sampled every 0.25 ms,
    against the issue's 0.05 sqrt(sigma / (rho R))."""
    cfg = load_config("static-droplet-axisymmetric", [f"{k}={v}" for k, v in over.items()])
    sim = Simulation(cfg)
    d = cfg.droplets[0]
    u_cap = math.sqrt(cfg.liquid.sigma / (cfg.liquid.rho * d.radius))

    rows = np.array(advance_sampling(sim, end_time, 2.5e-4, _at_rest((0.0, d.y), d.radius, 0.5 * d.radius)))
    t, jump, speed = rows.T
    speed = speed / u_cap
    series = {"t": t, "jump / (2 sigma/R)": jump / (2 * cfg.liquid.sigma / d.radius), "max speed / u_cap": speed}
    name = f"static sphere R/dx={d.radius / cfg.domain.dx:.3g}"
    return [Check(f"{name}: Laplace jump", float(jump[-1]), 2 * cfg.liquid.sigma / d.radius, 0.05, "Pa",
                  series=series),
            Check(f"{name}: max speed from 1 ms / sqrt(sigma/(rho R))", float(speed[t >= 1e-3 - 1e-12].max()),
                  0.0, 0.05, "", kind="max", details={"u_cap": u_cap}, series=series)]


def oscillating_sphere(end_time: float = 3e-3, amplitude: float = 0.05, **over) -> list[Check]:
    """The sphere of ``oscillating-droplet-axisymmetric`` (R/dx = 15) started with the
    potential flow of its axisymmetric mode 2: its period from the zero crossings of the
    ring-mass moment sum m (z^2 - r^2 / 2) against Lamb's (theory.lamb_period_sphere), within
    10 % (the check's criterion; measured -4 %). The deficit that the liquid lattice's
    shear modulus predicts for the sphere (:func:`evapsph.theory.lattice.mode2_period_ratio_sphere`,
    -11.9 %), which the scheme with the hoop weight V_j^2 r_j matched, Lamb's period, the
    damped-sine fit's period and decay rate and Lamb's viscous decay rate 5 nu / R^2 go in
    ``details``."""
    cfg = load_config("oscillating-droplet-axisymmetric",
                      [f"droplets.0.amplitude={amplitude!r}"] + [f"{k}={v}" for k, v in over.items()])
    sim = Simulation(cfg)
    d = cfg.droplets[0]

    def moment(s):
        return s.t, dg.sphere_moment(s.state.x, s.state.phase, s.state.m, d.y)

    rows = np.array(advance_sampling(sim, end_time, end_time / 200, moment))
    t, sig = rows[:, 0], rows[:, 1]
    ref = lamb_period_sphere(2, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, d.radius)
    fit = damped_sine_fit(t, sig)
    lamb_rate = lamb_decay_rate_sphere(2, cfg.liquid.mu / cfg.liquid.rho, d.radius)
    lattice = predicted_mode2_error(cfg, d.radius)
    return [Check(f"sphere mode-2 oscillation R/dx={d.radius / cfg.domain.dx:.3g}: period against Lamb's",
                  oscillation_period(t, sig), ref, 0.10, "s",
                  series={"t": t, "m (z^2 - r^2/2)": sig},
                  details={"lamb_period": ref, "fit_period": fit["period"], "fit_decay_rate": fit["decay_rate"],
                           "lamb_decay_rate": lamb_rate, "lattice_predicted_period_error": lattice})]


def amplitude_study(r_over_dx: float = 10, end_time: float = 3e-3, amplitudes=(0.025, 0.05, 0.1, 0.2),
                    variants: dict | None = None, radius: float = 3e-4) -> list[dict]:
    """Mode-2 period error against the starting amplitude (m/s at the surface) for each
    variant (name -> overrides): the crossings' and the fit's error, the fitted decay rate
    and the inner liquid's final mean D^2_min. Shows where the period deficit is the
    lattice's elasticity (D^2_min << 1: the arrangement keeps its neighbours) and where the
    arrangement yields and the period comes back towards Rayleigh's (docs/verification.md, lattice.py).
    A run that goes unstable gives nan."""
    variants = variants or {"default": {}}
    rows = []
    for name, over in variants.items():
        for a in amplitudes:
            row = {"variant": name, "amplitude": a}
            try:
                cfg, t, d, d2 = _mode_signal(r_over_dx, end_time, radius, a, 2, dict(over))
            except SimulationUnstable:
                rows.append(row | dict.fromkeys(("crossings", "fit", "decay_rate", "d2", "strain"), math.nan))
                continue
            ref = rayleigh_period(2, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, radius)
            fit = damped_sine_fit(t, d)
            rows.append(row | {"crossings": oscillation_period(t, d) / ref - 1, "fit": fit["period"] / ref - 1,
                               "decay_rate": fit["decay_rate"], "d2": d2,
                               # surface displacement over R of the potential flow started at speed a
                               "strain": a * ref / (2 * math.pi * radius)})
    return rows


def viscous_decay(r_over_dx: float = 10, end_time: float = 5e-3, mu: float = 0.01, radius: float = 3e-4,
                  amplitude: float = 0.1, mode: int = 2, **over) -> list[Check]:
    """Viscous decay of a mode-n oscillation with each viscous pair term, against the
    irrotational (Lamb) rate 2 n (n - 1) nu / R^2 of docs/theory.md.

    Eq. 4's Laplacian term dissipates mu |grad u|^2, half of the 2 mu e:e of an
    irrotational flow; the ``"full"`` term dissipates 2 mu e:e. The two runs share the
    numerical damping, so their difference in rate is predicted to be half the Lamb rate."""
    rates, series = {}, {}
    for form in ("laplacian", "full"):
        cfg, t, d, _ = _mode_signal(r_over_dx, end_time, radius, amplitude, mode,
                               {"liquid.mu": mu, "numerics.viscosity": f'"{form}"', **over})
        rates[form] = decay_rate(t, d)
        series["t"] = t
        series[f"moment ({form})"] = d
    lamb = 2 * mode * (mode - 1) * (mu / cfg.liquid.rho) / radius**2
    tag = f"mode-{mode} decay R/dx={r_over_dx:.3g}, mu_l={mu:g} Pa s"
    return [Check(f"{tag}, viscosity=full: decay rate (numerical damping included)", rates["full"], lamb, 0.20,
                  "1/s", series=series),
            Check(f"{tag}, viscosity=laplacian: decay rate (numerical damping included)", rates["laplacian"],
                  lamb, 0.20, "1/s", series=series,
                  expected="eq. 4's Laplacian term dissipates at about half Lamb's rate; the row below checks "
                           "that (docs/theory.md, viscous dissipation)"),
            Check(f"{tag}: rate(full) - rate(laplacian), predicted half the Lamb rate",
                  rates["full"] - rates["laplacian"], lamb / 2, 0.15, "1/s", series=series)]


def _shape_case(case: str, end_time: float, overrides: list[str], every: float | None = None, extra=None):
    """Run ``case`` sampling every ``every`` (default end_time/25): t, roundness, area change,
    gas depth / h, outermost-particle roundness, radial gas depth / h, then ``extra(sim)``."""
    cfg = load_config(case, overrides)
    sim = Simulation(cfg)
    s = sim.state
    liq = s.phase == LIQUID
    area0 = float((s.m[liq] / s.rho[liq]).sum())
    dx = cfg.domain.dx

    def sample(sm):
        st = sm.state
        lq = st.phase == LIQUID
        area = float((st.m[lq] / st.rho[lq]).sum())
        return (sm.t, dg.roundness(st.x, st.phase, st.m, dx, rho=st.rho), area / area0 - 1,
                dg.gas_depths(st.x, st.phase, st.m, dx, rho=st.rho).max(initial=0.0) / sm.h,
                dg.roundness(st.x, st.phase, st.m, dx, method="particles"),
                dg.gas_penetration(st.x, st.phase, st.m, dx, rho=st.rho) / sm.h) + (
                   (extra(sm),) if extra else ())

    rows = np.array(advance_sampling(sim, end_time, every or end_time / 25, sample))
    return sim, rows, area0


SQUARE_CASES = {"hyperbolic": "square-droplet", "quintic": "square-droplet-quintic"}


def square_drop(kernel: str = "hyperbolic", end_time: float = 5e-3, dx: float | None = None, **over) -> list[Check]:
    """The paper's square drop (Fig. 3; Fig. 4 with the quintic kernel and its case's h);
    ``over``: further config overrides, e.g. ``**{"domain.lattice": '"square"'}``."""
    case = SQUARE_CASES.get(kernel, "square-droplet")
    sets = [f'numerics.kernel="{kernel}"'] + ([f"domain.dx={dx!r}"] if dx else [])
    sim, rows, area0 = _shape_case(case, end_time, sets + [f"{k}={v}" for k, v in over.items()])
    return _shape_checks(f"square drop ({kernel})", sim, rows, area0, math.sqrt(area0 / math.pi))


# The viscous coalescence: mu_l = 0.1 Pa s puts the merged drop's mode-2 decay time
# R_m^2 / (4 nu) (docs/theory.md, R_m = sqrt(2) R = 0.42 mm) at 0.45 ms, a tenth of the run;
# with water's 1 mPa s it is 45 ms, and the merged drop still rings at 5 ms.
VISCOUS_MU = 0.1


def coalescence(end_time: float = 5e-3, dx: float | None = None, mu: float | None = None, **over) -> list[Check]:
    """Fig. 5: two touching drops merge into one of radius sqrt(2) R; ``mu`` overrides
    the liquid viscosity (the viscous variant, whose mode 2 decays within the run);
    ``over``: further config overrides."""
    sets = ([f"domain.dx={dx!r}"] if dx else []) + ([f"liquid.mu={mu!r}"] if mu else [])
    sim, rows, area0 = _shape_case("droplet-coalescence", end_time, sets + [f"{k}={v}" for k, v in over.items()])
    name = "coalescence" + (f" (mu_l = {mu:g} Pa s)" if mu else "")
    # water's merged drop still rings at 5 ms (mode-2 decay time 45 ms): its check is that it
    # is not yet round; the viscous one's decays within the run, so it must be round
    return _shape_checks(name, sim, rows, area0, math.sqrt(2) * sim.cfg.droplets[0].radius, ringing=not mu)


def merged_drop_ringing(end_time: float = 2e-2, dx: float | None = None, t_fit: float = 2e-3,
                        every: float = 1e-4, **over) -> list[Check]:
    """The merged drop of Fig. 5 as physics has it: two water drops of radius R merge into
    one of R_m = sqrt(2) R (area), which rings in its mode 2 and decays by viscosity (water:
    decay time R_m^2 / (4 nu) ~ 45 ms, so it cannot be round at 5 ms). Over ``end_time``:
    the liquid area, no gas deeper than h inside the liquid at any output, and the ringing
    of the moment I_xx - I_yy (a damped sine fitted from ``t_fit`` on): its period against
    Rayleigh's mode 2 for R_m and its decay rate against Lamb's 2 n (n - 1) nu / R_m^2
    (n = 2, the same theory as :func:`viscous_decay`)."""
    sets = ([f"domain.dx={dx!r}"] if dx else []) + [f"{k}={v}" for k, v in over.items()]

    def moment(sm):
        return dg.mode_moment(sm.state.x, sm.state.phase, sm.state.m, 2)

    sim, rows, _ = _shape_case("droplet-coalescence", end_time, sets, every, moment)
    cfg = sim.cfg
    t, rnd, darea, pen, _, _, moment = rows.T
    R_m = math.sqrt(2.0) * cfg.droplets[0].radius
    T_ref = rayleigh_period(2, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, R_m)
    lamb = 2 * 2 * (2 - 1) * (cfg.liquid.mu / cfg.liquid.rho) / R_m**2
    sel = t >= t_fit
    fit = damped_sine_fit(t[sel], moment[sel])
    series = {"t": t, "Ixx-Iyy": moment, "roundness": rnd, "area_change": darea, "penetration_h": pen}
    name = f"merged drop ringing to {end_time * 1e3:g} ms" + variant_suffix(cfg, kernel=False)
    if cfg.numerics.viscosity != "laplacian":
        name += f", viscosity={cfg.numerics.viscosity}"
    details = {"lattice_predicted_period_error": predicted_mode2_error(cfg, R_m), "fit": fit,
               "roundness_at_5ms": float(np.interp(5e-3, t, rnd)), "roundness_at_end": float(rnd[-1]),
               "paper": "round after a slight oscillation (its Fig. 5, at 5 ms)"}
    return [
        Check(f"{name}: liquid area change", float(np.abs(darea).max()), 0.0, 0.02, "", kind="max", series=series),
        Check(f"{name}: deepest gas particle inside liquid / h (any output)", float(pen.max()), 0.0, 1.0, "",
              kind="max", series=series),
        Check(f"{name}: mode-2 period against Rayleigh for R_m", fit["period"], T_ref, 0.10, "s", series=series,
              details=details),
        Check(f"{name}: mode-2 decay rate against Lamb for R_m", fit["decay_rate"], lamb, 0.20, "1/s",
              series=series, details=details,
              expected="the scheme's own damping of mode 2 (about 100 1/s at R/dx = 15) dominates water's "
                       "(docs/verification.md)"),
    ]


def merged_sphere_ringing(end_time: float = 5e-3, t_fit: float = 1e-3, every: float = 5e-5, **over) -> list[Check]:
    """``droplet-coalescence-axisymmetric``: two touching water spheres of radius R merge
    head-on into one of R_m = 2^(1/3) R (volume), which rings in its axisymmetric mode 2.
    Over ``end_time``: the liquid volume 2 pi sum m / rho, no gas deeper than h inside the
    liquid at any sample (the meridian plane mirrored about the axis), and the ringing of
    the moment sum m ((z - z_c)^2 - r^2 / 2) about the liquid's centroid: its damped-sine
    fit from ``t_fit`` on against Lamb's mode-2 period for R_m (within 10 %); the fit's
    decay rate and Lamb's 5 nu / R_m^2 go in ``details`` (the scheme's own damping
    dominates water's, as for the planar merged drop)."""
    cfg = load_config("droplet-coalescence-axisymmetric", [f"{k}={v}" for k, v in over.items()])
    sim = Simulation(cfg)
    dx, h = cfg.domain.dx, sim.h

    def sample(sm):
        st = sm.state
        liq = st.phase == LIQUID
        zc = float((st.m[liq] * st.x[liq, 1]).sum() / st.m[liq].sum())
        xm, ph, am = dg.meridian_plane(st.x, st.phase, st.m)
        depth = dg.gas_depths(xm, ph, am, dx, rho=np.concatenate([st.rho, st.rho]), h_factor=cfg.domain.h_factor)
        return (sm.t, float((st.m[liq] / st.rho[liq]).sum()), depth.max(initial=0.0) / h,
                dg.sphere_moment(st.x, st.phase, st.m, zc), st.n)

    t, vol, pen, moment, n = np.array(advance_sampling(sim, end_time, every, sample)).T
    R_m = 2.0 ** (1.0 / 3.0) * cfg.droplets[0].radius
    T_ref = lamb_period_sphere(2, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, R_m)
    sel = t >= t_fit
    fit = damped_sine_fit(t[sel], moment[sel])
    series = {"t": t, "m (z^2 - r^2/2)": moment, "volume_change": vol / vol[0] - 1, "penetration_h": pen,
              "particles": n}
    details = {"fit": fit, "lamb_period": T_ref, "crossings_period": oscillation_period(t[sel], moment[sel]),
               "lamb_decay_rate": lamb_decay_rate_sphere(2, cfg.liquid.mu / cfg.liquid.rho, R_m),
               "refinements": sim.refinements, "particles": [int(n[0]), int(n[-1])]}
    name = f"merged sphere to {end_time * 1e3:g} ms"
    return [
        Check(f"{name}: liquid volume change", float(np.abs(vol / vol[0] - 1).max()), 0.0, 0.02, "", kind="max",
              series=series),
        Check(f"{name}: deepest gas particle inside liquid / h (any sample)", float(pen.max()), 0.0, 1.0, "",
              kind="max", series=series),
        Check(f"{name}: mode-2 period against Lamb's for R_m", fit["period"], T_ref, 0.10, "s", series=series,
              details=details),
    ]


def _shape_checks(name, sim, rows, area0, r_expected, ringing=False):
    t, rnd, darea, pen, rnd_particles, pen_radial = rows.T
    s = sim.state
    r_final = dg.interface_radii(s.x, s.phase, s.m, sim.cfg.domain.dx, rho=s.rho)
    # the gas criterion on the enclosed-region depth (diagnostics.gas_depths): a gas
    # particle counts as inside where the liquid's colour contour encloses it; the radial
    # measure along rays from the centroid (gas_penetration) beside it, for comparison:
    # it also counts the gas beside a tip or in an open dimple of a non-round body
    series = {"t": t, "roundness": rnd, "roundness (outermost particle)": rnd_particles,
              "area_change": darea, "penetration_h": pen, "penetration_h (radial)": pen_radial}
    name += variant_suffix(sim.cfg, kernel=False)
    return [
        (Check(f"{name}: max/min interface radius at end, above 1.1 (mode 2 still ringing)", float(rnd[-1]),
               1.0, 1.1, "", kind="min", series=series) if ringing else
         Check(f"{name}: max/min interface radius at end", float(rnd[-1]), 1.0, 0.10, "", series=series)),
        Check(f"{name}: liquid area change", float(abs(darea[-1])), 0.0, 0.02, "", kind="max", series=series),
        Check(f"{name}: deepest gas particle inside liquid / h (any output)", float(pen.max()), 0.0, 1.0, "",
              kind="max", series=series, details={"radial_measure_h": float(pen_radial.max())},
              expected="the gradient correction lets gas about 1.07 h into the merged drop (docs/verification.md); "
                       "an option, not the default" if ringing and sim.cfg.numerics.gradient_correction else ""),
        Check(f"{name}: mean interface radius vs expected", float(np.nanmean(r_final)), r_expected, 0.05, "m"),
    ]


def thermocapillary_layers(h_over_dx: float = 10, end_time: float = 4e-4, delta_T: float = 20.0,
                           every: float | None = None, **over) -> list[Check]:
    """The Marangoni stress against the parallel thermocapillary flow of two layers
    (:func:`evapsph.theory.solutions.thermocapillary_layers`), the case
    ``thermocapillary-layers``: a liquid pool of depth H under a gas layer as deep, in a
    closed box four times as wide, with the temperature T0 + delta_T (x/L - 1/2) held in space
    (set in every particle before each step; no heat transfer). The layers' equal viscosities
    (1 Pa s) make the pressure gradients of the two return flows equal, so that the flat
    interface is the steady one; Re = 1e-4 (Stokes flow); the viscous time H^2 rho/mu is
    62 us, and the flow is steady from about 0.2 ms. Measured at ``end_time`` on the rows of
    the middle fifth of the box, where the ends' corner flows have decayed: the interface's
    speed (the mean of the liquid's top row and the gas's first, against the theory's mean
    there) and the largest deviation of the profile from the parabolas, over the theory's
    interface speed u_s."""
    from evapsph.theory.solutions import thermocapillary_layers as theory

    base = load_config("thermocapillary-layers")
    H = 0.5 * base.domain.height
    dx = H / h_over_dx
    sets = [f"domain.dx={dx!r}"] + [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("thermocapillary-layers", sets)
    liq, gas = cfg.liquid, cfg.gas
    width = cfg.domain.width
    tau = liq.sigma_T * delta_T / width
    cfg = load_config(cfg, [f"domain.temperature_gradient=[{delta_T / width!r}, 0.0]"])
    sim = Simulation(cfg)
    n_rows = round(cfg.domain.height / dx)

    def hold_temperature():  # the field in space, not carried by the particles (no heat transfer)
        sim.state.T[:] = liq.T0 + delta_T * (sim.state.x[:, 0] / width - 0.5)

    def profile(s):
        x, v = s.state.x, s.state.v
        sel = (s.state.phase != BOUNDARY) & (np.abs(x[:, 0] - width / 2) < 0.1 * width)
        rows = np.clip(np.floor(x[sel, 1] / dx).astype(int), 0, n_rows - 1)
        n = np.maximum(np.bincount(rows, minlength=n_rows), 1)
        return (s.t, np.bincount(rows, x[sel, 1], minlength=n_rows) / n,
                np.bincount(rows, v[sel, 0], minlength=n_rows) / n)

    every = every or end_time / 20
    samples = [profile(sim)]
    while sim.t < end_time * (1 - 1e-12):
        hold_temperature()
        sim.step(min(len(samples) * every, end_time) - sim.t)
        if sim.t >= len(samples) * every * (1 - 1e-12):
            sim.check()
            samples.append(profile(sim))
    _, y, u = samples[-1]
    u_th = theory(y - H, H, H, liq.mu, gas.mu, tau)
    u_s = float(theory(0.0, H, H, liq.mu, gas.mu, tau))
    top = round(h_over_dx) - 1  # the liquid's top row; the gas's first is above it
    name = f"thermocapillary layers H/dx={h_over_dx:g}{variant_suffix(cfg)}"
    # the profile in the middle fifth (the report's panel: u against y, the theory as a line)
    series = {"y [mm]": 1e3 * y, "u [mm/s]": 1e3 * u, "u [mm/s] exact": 1e3 * u_th}
    details = {"u_s": u_s, "tau": tau, "H": H, "y": y, "u": u, "u_theory": u_th,
               "t": np.array([r[0] for r in samples]),
               "u_interface": np.array([0.5 * (r[2][top] + r[2][top + 1]) for r in samples])}
    coarse = h_over_dx < 10
    return [Check(f"{name}: interface speed", float(0.5 * (u[top] + u[top + 1])),
                  float(0.5 * (u_th[top] + u_th[top + 1])), 0.3 if coarse else 0.1, "m/s",
                  details=details, series=series),
            Check(f"{name}: largest deviation of u from the parabolas / u_s", float(np.max(np.abs(u - u_th)) / max(abs(u_s), 1e-300)),
                  0.0, 0.4 if coarse else 0.15, "", kind="max", details=details, series=series)]
