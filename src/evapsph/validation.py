"""Verification against solutions nobody tuned (validation.md), and the report.

Each check is a function that runs the solver and returns a :class:`Check` with the
measured figures, the reference value and the pass criterion of the capillary issue.
``evapsph validate`` runs the long versions and writes ``validation/report.md`` with
plots; the test suite runs the same functions with shorter settings.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import diagnostics as dg
from .config import Domain, load_config
from .output import atomic_write_text, save_figure
from .solver import Simulation, SimulationUnstable
from .state import LIQUID


@dataclass
class Check:
    name: str
    measured: float
    reference: float
    tolerance: float
    unit: str = ""
    kind: str = "relative"  # relative error, "absolute" |measured - reference|, or "max" (measured <= tolerance)
    details: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)

    @property
    def error(self) -> float:
        if self.kind == "relative":
            return abs(self.measured - self.reference) / abs(self.reference)
        if self.kind == "absolute":
            return abs(self.measured - self.reference)
        return self.measured

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)


def _variant(cfg, kernel: bool = True, h: bool = True) -> str:
    """Name suffix for a run off the default kernel (if ``kernel``), the default h of the
    hyperbolic kernel (if ``h``; a name that states h passes False), lattice or pair gradient."""
    tag = f", {cfg.numerics.kernel} kernel" if kernel and cfg.numerics.kernel != "hyperbolic" else ""
    if h and cfg.numerics.kernel == "hyperbolic" and cfg.domain.h_factor != Domain.model_fields["h_factor"].default:
        tag += f", h={cfg.domain.h_factor:g} dx"
    tag += f", {cfg.domain.lattice} lattice" if cfg.domain.lattice != "square" else ""
    return tag + (", gradient-corrected" if cfg.numerics.gradient_correction else "")


def _advance_sampling(sim: Simulation, end: float, every: float, sample) -> list:
    out = [sample(sim)]
    k = 1
    while sim.t < end * (1 - 1e-12):
        sim.advance(min(k * every, end))
        sim.check()
        out.append(sample(sim))
        k += 1
    return out


# ----------------------------------------------------------------------------------
# capillarity


def static_drop(r_over_dx: float = 15, end_time: float = 5e-3, radius: float = 3e-4, **over) -> list[Check]:
    """A drop at rest: Laplace jump sigma/R and spurious currents (validation.md)."""
    dx = radius / r_over_dx
    box = 2 * round(0.8e-3 / dx) * dx
    sets = [f"domain.dx={dx!r}", f"domain.width={box!r}", f"domain.height={box!r}",
            f"droplets.0.x={box / 2!r}", f"droplets.0.y={box / 2!r}", f"droplets.0.radius={radius!r}"]
    sets += [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("static-droplet", sets)
    sim = Simulation(cfg)
    sigma, rho_l = cfg.liquid.sigma, cfg.liquid.rho
    centre = (box / 2, box / 2)

    def sample(s):
        st = s.state
        return (s.t, dg.pressure_jump(st.x, st.phase, st.p, centre, radius, 2 * s.support),
                float(np.hypot(*st.v[st.phase != 2].T).max()))

    rows = np.array(_advance_sampling(sim, end_time, end_time / 50, sample))
    t, jump, vmax = rows.T
    late = t >= 0.5 * end_time
    dp = float(jump[late].mean())
    u_cap = math.sqrt(sigma / (rho_l * radius))
    series = {"t": t, "jump": jump, "vmax": vmax}
    return [
        Check(f"static drop R/dx={r_over_dx:g}{_variant(cfg)}: Laplace jump", dp, sigma / radius,
              0.10 if r_over_dx < 15 else 0.05, "Pa", details={"R/dx": r_over_dx}, series=series),
        Check(f"static drop R/dx={r_over_dx:g}{_variant(cfg)}: max speed at end / sqrt(sigma/(rho R))", float(vmax[-1] / u_cap),
              0.0, 0.05, "", kind="max", details={"u_cap": u_cap}, series=series),
    ]


def rayleigh_period(n: int, sigma: float, rho_l: float, rho_g: float, radius: float) -> float:
    """2D drop oscillation: omega_n^2 = n (n^2 - 1) sigma / ((rho_l + rho_g) R^3)."""
    return 2 * math.pi / math.sqrt(n * (n * n - 1) * sigma / ((rho_l + rho_g) * radius**3))


def _sign_changes(s: np.ndarray) -> np.ndarray:
    """Indices k with s[k] and s[k + 1] of opposite sign."""
    return np.flatnonzero(np.diff(np.sign(s)) != 0)


def oscillation_period(t: np.ndarray, signal: np.ndarray) -> float:
    """Mean period from the upward and downward zero crossings of a (mean-removed) signal."""
    s = signal - signal.mean()
    idx = _sign_changes(s)
    crossings = t[idx] - s[idx] * (t[idx + 1] - t[idx]) / (s[idx + 1] - s[idx])
    if crossings.size < 3:
        return float("nan")
    return float(2 * np.mean(np.diff(crossings)))


def damped_sine_fit(t: np.ndarray, signal: np.ndarray) -> dict:
    """Least-squares fit of c + A exp(-lambda t) sin(omega t + phi) to the whole record;
    returns the period 2 pi / omega, the decay rate lambda (negative: growing), the offset c
    and the amplitude A. Unlike :func:`oscillation_period` it is not biased by a decaying
    amplitude over a record that is not a whole number of periods. The crossings give the
    starting guess; nan if there are fewer than three or the fit does not converge."""
    from scipy.optimize import curve_fit

    t = np.asarray(t, dtype=float)
    s = np.asarray(signal, dtype=float)
    T0 = oscillation_period(t, s)
    nan = {"period": float("nan"), "decay_rate": float("nan"), "offset": float("nan"), "amplitude": float("nan")}
    if not np.isfinite(T0):
        return nan
    scale = float(np.abs(s - s.mean()).max()) or 1.0

    def model(tt, c, a, lam, w, ph):
        return c + a * np.exp(-lam * tt) * np.sin(w * tt + ph)

    w0 = 2 * np.pi / T0
    best = None
    for ph in (0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi):  # the phase is the one guess the crossings do not give
        try:
            p, _ = curve_fit(model, t - t[0], s / scale, p0=[0.0, 1.0, 0.0, w0, ph], maxfev=20000)
        except RuntimeError:
            continue
        res = float(np.sum((model(t - t[0], *p) - s / scale) ** 2))
        if best is None or res < best[0]:
            best = (res, p)
    if best is None:
        return nan
    c, a, lam, w, _ = best[1]
    return {"period": float(2 * np.pi / abs(w)), "decay_rate": float(lam), "offset": float(c * scale),
            "amplitude": float(abs(a) * scale)}


def decay_rate(t: np.ndarray, signal: np.ndarray) -> float:
    """Exponential decay rate (1/s) of a signal oscillating about zero (a mode moment about
    a round drop): least-squares slope of the log of its extreme |values| between successive
    zero crossings. The mean is not removed: over a decaying record it is not the level the
    signal oscillates about, and removing it makes alternate crests high and low."""
    s = np.asarray(signal)
    idx = _sign_changes(s)
    peaks = [(t[a + 1 + np.argmax(np.abs(s[a + 1:b + 1]))], np.abs(s[a + 1:b + 1]).max())
             for a, b in zip(idx[:-1], idx[1:])]
    if len(peaks) < 3:
        return float("nan")
    tp, ap = np.array(peaks).T
    return float(-np.polyfit(tp, np.log(ap), 1)[0])


def _mode_signal(r_over_dx, end_time, radius, amplitude, mode, over, angle=0.0):
    """Run a drop started with the potential flow of surface mode ``mode`` with a crest at
    ``angle`` degrees; returns the resolved config and the sampled (t, m r^n cos(n (theta -
    angle)) moment, and the mean non-affine displacement D^2_min (dx^2) at the end of the
    liquid that starts 3 dx or more inside the surface (diagnostics.nonaffine_displacement)."""
    dx = radius / r_over_dx
    box = 2 * round(0.8e-3 / dx) * dx
    sets = [f"domain.dx={dx!r}", f"domain.width={box!r}", f"domain.height={box!r}",
            f"droplets.0.x={box / 2!r}", f"droplets.0.y={box / 2!r}", f"droplets.0.radius={radius!r}",
            f"droplets.0.amplitude={amplitude!r}", f"droplets.0.mode={mode}",
            f"droplets.0.mode_angle={angle!r}"]
    sets += [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("oscillating-droplet", sets)
    sim = Simulation(cfg)
    x0 = sim.state.x.copy()
    inner = (sim.state.phase == LIQUID) & (np.hypot(x0[:, 0] - box / 2, x0[:, 1] - box / 2) < radius - 3 * dx)
    rows = np.array(_advance_sampling(sim, end_time, end_time / 200, lambda s: (
        s.t, dg.mode_moment(s.state.x, s.state.phase, s.state.m, mode, angle))))
    d2 = float(np.nanmean(dg.nonaffine_displacement(x0, sim.state.x, inner, dx)))
    return cfg, rows[:, 0], rows[:, 1], d2


def oscillating_drop(r_over_dx: float = 15, end_time: float = 5e-3, radius: float = 3e-4,
                     amplitude: float = 0.1, mode: int = 2, angle: float = 0.0, **over) -> list[Check]:
    """A drop started with the potential flow of surface mode ``mode`` (amplitude in m/s
    at the surface, a crest at ``angle`` degrees from the lattice's x axis): its period from
    the zero crossings of the moment sum m r^n cos(n (theta - angle)) against the 2D
    Rayleigh value."""
    cfg, t, d, d2 = _mode_signal(r_over_dx, end_time, radius, amplitude, mode, over, angle)
    T = oscillation_period(t, d)
    ref = rayleigh_period(mode, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, radius)
    key = "Ixx-Iyy" if mode == 2 else f"mode-{mode} moment"
    name = f"mode-{mode} oscillation R/dx={r_over_dx:.3g}, h={cfg.domain.h_factor:g} dx{_variant(cfg, h=False)}"
    if angle:
        name += f", crest at {angle:g} deg"
    fit = damped_sine_fit(t, d)
    return [Check(name + ": period", T, ref, 0.10, "s", series={"t": t, key: d},
                  details={"fit_period": fit["period"], "fit_decay_rate": fit["decay_rate"], "nonaffine_d2": d2})]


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
    irrotational (Lamb) rate 2 n (n - 1) nu / R^2 of validation.md.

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
                  lamb, 0.20, "1/s", series=series),
            Check(f"{tag}: rate(full) - rate(laplacian), predicted half the Lamb rate",
                  rates["full"] - rates["laplacian"], lamb / 2, 0.15, "1/s", series=series)]


def _shape_case(case: str, end_time: float, overrides: list[str]):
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
                dg.gas_penetration(st.x, st.phase, st.m, dx, rho=st.rho) / sm.h)

    rows = np.array(_advance_sampling(sim, end_time, end_time / 25, sample))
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
# R_m^2 / (4 nu) (validation.md, R_m = sqrt(2) R = 0.42 mm) at 0.45 ms, a tenth of the run;
# with water's 1 mPa s it is 45 ms, and the merged drop still rings at 5 ms.
VISCOUS_MU = 0.1


def coalescence(end_time: float = 5e-3, dx: float | None = None, mu: float | None = None, **over) -> list[Check]:
    """Fig. 5: two touching drops merge into one of radius sqrt(2) R; ``mu`` overrides
    the liquid viscosity (the viscous variant, whose mode 2 decays within the run);
    ``over``: further config overrides."""
    sets = ([f"domain.dx={dx!r}"] if dx else []) + ([f"liquid.mu={mu!r}"] if mu else [])
    sim, rows, area0 = _shape_case("droplet-coalescence", end_time, sets + [f"{k}={v}" for k, v in over.items()])
    name = "coalescence" + (f" (mu_l = {mu:g} Pa s)" if mu else "")
    return _shape_checks(name, sim, rows, area0, math.sqrt(2) * sim.cfg.droplets[0].radius)


def _shape_checks(name, sim, rows, area0, r_expected):
    t, rnd, darea, pen, rnd_particles, pen_radial = rows.T
    s = sim.state
    r_final = dg.interface_radii(s.x, s.phase, s.m, sim.cfg.domain.dx, rho=s.rho)
    # the gas criterion on the enclosed-region depth (diagnostics.gas_depths): a gas
    # particle counts as inside where the liquid's colour contour encloses it; the radial
    # measure along rays from the centroid (gas_penetration) beside it, for comparison:
    # it also counts the gas beside a tip or in an open dimple of a non-round body
    series = {"t": t, "roundness": rnd, "roundness (outermost particle)": rnd_particles,
              "area_change": darea, "penetration_h": pen, "penetration_h (radial)": pen_radial}
    name += _variant(sim.cfg, kernel=False)
    return [
        Check(f"{name}: max/min interface radius at end", float(rnd[-1]), 1.0, 0.10, "", series=series),
        Check(f"{name}: liquid area change", float(abs(darea[-1])), 0.0, 0.02, "", kind="max", series=series),
        Check(f"{name}: deepest gas particle inside liquid / h (any output)", float(pen.max()), 0.0, 1.0, "",
              kind="max", series=series, details={"radial_measure_h": float(pen_radial.max())}),
        Check(f"{name}: mean interface radius vs expected", float(np.nanmean(r_final)), r_expected, 0.05, "m"),
    ]


# ----------------------------------------------------------------------------------
# report


def _guard(name, fn, *args) -> list[Check]:
    """Run a check; an instability becomes a failed check that carries the message."""
    try:
        return fn(*args)
    except SimulationUnstable as err:
        return [Check(f"{name}: ran to the end", float("inf"), 0.0, 0.0, "", kind="max",
                      details={"message": str(err)})]


def validate(out: Path, quick: bool = False) -> Path:
    """Run the verification cases and write ``out/report.md`` with plots."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    end = 2e-3 if quick else 5e-3
    groups = []
    t0 = time.perf_counter()
    hexagonal = {"domain.lattice": '"hexagonal"'}
    corrected = {"numerics.gradient_correction": "true"}
    # the middle of the window where both of the square lattice's moduli are positive
    # (lattice.py: the diagonal one turns negative near h = 1.37 dx): an option, not the default
    h135 = {"domain.h_factor": 1.35}
    groups.append(("Static drop", _guard("static drop R/dx=7.5", static_drop, 7.5, end)
                   + _guard("static drop R/dx=15", static_drop, 15, end)
                   + _guard("static drop R/dx=15 (hexagonal)", lambda: static_drop(15, end, **hexagonal))
                   + _guard("static drop R/dx=15 (gradient-corrected)", lambda: static_drop(15, end, **corrected))
                   + _guard("static drop R/dx=7.5, h=1.35 dx", lambda: static_drop(7.5, end, **h135))
                   + _guard("static drop R/dx=15, h=1.35 dx", lambda: static_drop(15, end, **h135))))
    t_osc = 3.2e-3 if quick else 5e-3
    groups.append(("Drop oscillations", _guard("mode-2 oscillation R/dx=15", oscillating_drop, 15, t_osc)
                   # a larger h makes the square lattice's modulus small (docs/verification.md): also at h = 1.5 dx
                   + _guard("mode-2 oscillation R/dx=15, h=1.5 dx",
                            lambda: oscillating_drop(15, t_osc, **{"domain.h_factor": 1.5}))
                   + _guard("mode-2 oscillation R/dx=15, h=1.35 dx", lambda: oscillating_drop(15, t_osc, **h135))
                   # the deficit is the square lattice's elasticity (lattice.py, docs/verification.md)
                   + _guard("mode-2 oscillation R/dx=15 (hexagonal)", lambda: oscillating_drop(15, t_osc, **hexagonal))
                   # the corrected pair gradient has no lattice modulus (gradient_correction.py)
                   + _guard("mode-2 oscillation R/dx=15 (gradient-corrected)",
                            lambda: oscillating_drop(15, t_osc, **corrected))
                   + _guard("mode-2 oscillation R/dx=15, cubic kernel",
                            lambda: oscillating_drop(15, t_osc, **{"numerics.kernel": '"cubic"'}))
                   # mode 4 at the default h, R = 0.3385 mm (the square drop's): R/dx = 17
                   + _guard("mode-4 oscillation R/dx=17",
                            lambda: oscillating_drop(16.925, 3e-3, 3.385e-4, mode=4))))
    groups.append(("Viscous decay of drop oscillations", _guard("mode-2 viscous decay", viscous_decay, 10, t_osc)))
    groups.append(("Square drop (Figs. 3, 4)", _guard("square drop (hyperbolic)", square_drop, "hyperbolic", end)
                   + _guard("square drop (quintic)", square_drop, "quintic", end)
                   + _guard("square drop (gradient-corrected)", lambda: square_drop("hyperbolic", end, **corrected))
                   + _guard("square drop, h=1.35 dx", lambda: square_drop("hyperbolic", end, **h135))))
    groups.append(("Coalescence (Fig. 5)", _guard("coalescence", coalescence, end)
                   + _guard("coalescence, viscous", lambda: coalescence(end, mu=VISCOUS_MU))
                   + _guard("coalescence (gradient-corrected)", lambda: coalescence(end, **corrected))
                   + _guard("coalescence, h=1.35 dx", lambda: coalescence(end, **h135))))
    groups += _evaporation_groups(quick)
    elapsed = time.perf_counter() - t0
    lines = ["# evapsph validation report", "",
             f"Generated by `evapsph validate{' --quick' if quick else ''}` in {elapsed:.0f} s. "
             "Reference values from validation.md; every number below was measured by this run. "
             "Interface radii are the colour-contour radii of `diagnostics.interface_radii` "
             "(the outermost-particle measure is plotted beside them); the deepest gas particle is "
             "the depth of the gas that the liquid's colour contour encloses (`diagnostics.gas_depths`), "
             "with the radial measure along rays from the centroid (`diagnostics.gas_penetration`) "
             "beside it.", ""]
    for title, checks in groups:
        lines += [f"## {title}", "", "| check | measured | reference | error | tolerance | result |",
                  "|---|---|---|---|---|---|"]
        for c in checks:
            lines.append(f"| {c.name} | {c.measured:.5g} {c.unit} | {c.reference:.5g} | {c.error:.3g} | "
                         f"{c.tolerance:g} | {'pass' if c.passed else '**FAIL**'} |")
        for c in checks:
            if "message" in c.details:
                lines.append(f"- {c.name.split(':')[0]} stopped: {c.details['message']}")
            if "fit_period" in c.details:
                fp = c.details["fit_period"]
                lines.append(f"- {c.name.split(':')[0]}: damped-sine fit (`damped_sine_fit`) period {fp:.5g} s, "
                             f"{100 * (fp / c.reference - 1):+.2f} % against {100 * (c.measured / c.reference - 1):+.2f} % "
                             f"from the crossings; decay rate {c.details['fit_decay_rate']:.0f} 1/s (negative: growing); "
                             f"inner liquid's mean D^2_min at the end {c.details['nonaffine_d2']:.2g} dx^2")
            if "radial_measure_h" in c.details:
                lines.append(f"- {c.name.split(':')[0]}: deepest gas by the radial measure "
                             f"{c.details['radial_measure_h']:.3g} h")
        lines.append("")
        png = _plot_group(out, title, checks)
        if png:
            lines += [f"![{title}]({png.name})", ""]
    lines += _lattice_table()
    lines += _amplitude_table(quick)
    path = out / "report.md"
    atomic_write_text(path, "\n".join(lines))
    return path


def _lattice_table() -> list[str]:
    """G/p of the initial lattices under the pair pressure (evapsph.lattice), and the
    mode-2 period the liquid's share of it predicts for R = 0.3 mm at p_r + sigma/R."""
    from .lattice import mode2_period_ratio, shear_modulus

    cfg = load_config("oscillating-droplet")
    R, sigma = 3e-4, cfg.liquid.sigma
    p = cfg.numerics.p_ref + sigma / R
    lines = ["## Lattice elasticity under the pair pressure", "",
             "Shear modulus G/p of the initial particle lattice under a uniform pressure "
             "(`evapsph.lattice.shear_modulus`), and the mode-2 period error that the liquid's "
             f"share predicts, (1 + 2 G R / (3 sigma))^(-1/2) - 1, for R = 0.3 mm at p = {p:.0f} Pa. "
             "A negative modulus is an unstable arrangement, for which the prediction does not hold.", "",
             "| kernel, h/dx | lattice, strain direction | G/p | predicted mode-2 period error |",
             "|---|---|---|---|"]
    for kernel, hf in (("hyperbolic", 1.3), ("hyperbolic", 1.4), ("hyperbolic", 1.5), ("cubic", 1.3),
                       ("quintic", 1.0)):
        for kind, angle in (("square", 0.0), ("square", 45.0), ("hexagonal", 0.0)):
            g = shear_modulus(kind, kernel, hf, angle)
            where = f"{kind}, {angle:g} deg" if kind == "square" else f"{kind}, any"
            pred = f"{100 * (mode2_period_ratio(g * p, R, sigma) - 1):+.1f} %" if g > 0 else "-"
            lines.append(f"| {kernel}, {hf:g} | {where} | {g:+.3f} | {pred} |")
    return lines + [""]


def _amplitude_table(quick: bool) -> list[str]:
    """The mode-2 period against the starting amplitude (amplitude_study) as a table."""
    from .lattice import predicted_mode2_error

    predicted = predicted_mode2_error(load_config("oscillating-droplet"), 3e-4)
    amps = (0.025, 0.2) if quick else (0.025, 0.05, 0.1, 0.2)
    variants = {"default": {}, "liquid.mu = 0": {"liquid.mu": 0.0}}
    if not quick:
        variants["gradient-corrected"] = {"numerics.gradient_correction": "true"}
    t0 = time.perf_counter()
    rows = amplitude_study(10, 3e-3, amps, variants)
    lines = ["## Mode-2 period against amplitude", "",
             f"R/dx = 10, 3 ms, started with the potential flow of mode 2 at the given surface speed "
             f"(`validation.amplitude_study`, {time.perf_counter() - t0:.0f} s). The square lattice's elasticity "
             f"predicts {100 * predicted:+.1f} % while the arrangement keeps its "
             "neighbours; D^2_min is Falk & Langer's non-affine displacement of the liquid 3 dx or more inside "
             "the surface at the end (`diagnostics.nonaffine_displacement`), about 0.1 dx^2 and more where it "
             "has rearranged.", "",
             "| variant | amplitude [m/s] | surface strain | period error (crossings) | period error (fit) "
             "| fitted decay rate [1/s] | D^2_min [dx^2] |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['amplitude']:g} | {r['strain']:.3f} | {100 * r['crossings']:+.2f} % "
                     f"| {100 * r['fit']:+.2f} % | {r['decay_rate']:.0f} | {r['d2']:.2g} |")
    return lines + [""]


def _evaporation_groups(quick: bool) -> list:
    from . import validation_evaporation as ve

    transport = (_guard("contact", ve.contact_temperature) + _guard("diffusion step", ve.diffusion_step)
                 + _guard("Stefan tube", ve.stefan_tube))
    if not quick:
        transport += _guard("Stefan tube (L = 80 dx)", ve.stefan_tube, 4e-5, 80, 0.4)
    dxs = (6e-5, 4e-5, 3e-5) if quick else (6e-5, 4e-5, 3e-5, 2e-5)
    frozen = [c for dx in dxs for c in _guard(f"frozen drop dx={dx}", lambda d=dx: [ve.frozen_drop(d)])]
    if frozen:
        frozen[-1].series = {"dx [mm]": np.array(dxs[:len(frozen)]) * 1e3,
                             "signed rate error vs 2D law [%]": np.array(
                                 [100 * (c.measured / c.reference - 1) for c in frozen])}
    moving = _guard("moving drop", lambda: ve.moving_drop(6e-5 if quick else 4e-5, 0.03, samples=30)[0])
    return [("Heat and species transport (validation.md)", transport),
            ("Frozen drop against the 2D quasi-steady law", frozen),
            ("Moving drop with heat transfer", moving)]


def _plot_group(out: Path, title: str, checks: list[Check]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    seen = []
    for c in checks:
        if c.series and not any(c.series is s for s in seen):
            seen.append(c.series)
    if not seen:
        return None
    if "t" not in seen[0]:  # profiles: one panel per check, every curve against the first key
        fig, axes = plt.subplots(1, len(seen), figsize=(4.6 * len(seen), 3.4), squeeze=False)
        for ax, series, c in zip(axes[0], seen, [c for c in checks if c.series]):
            xk = next(iter(series))
            for k, v in series.items():
                if k != xk:
                    ax.plot(series[xk], v, "o" if "exact" not in k else "-", ms=2.5, label=k)
            ax.set_xlabel(xk)
            ax.set_title(c.name.split(":")[0], fontsize=8)
            ax.legend(fontsize=7)
    else:
        keys = list(dict.fromkeys(k for series in seen for k in series if k != "t"))
        fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 3.4), squeeze=False)
        for series, c in zip(seen, [c for c in checks if c.series][:: max(1, len(checks) // len(seen))]):
            for ax, k in zip(axes[0], keys):
                if k in series:
                    ax.plot(series["t"] * 1e3, series[k], label=c.name.split(":")[0])
                    ax.set_xlabel("t [ms]")
                    ax.set_ylabel(k)
        axes[0][0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    path = out / (title.split(" (")[0].lower().replace(" ", "_").replace("-", "") + ".png")
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path
