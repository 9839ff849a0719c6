"""Verification of heat and mass transfer against analytic solutions (docs/theory.md).

One-dimensional problems are strips of particles with symmetry (mirror) walls on the
left and right and Dirichlet walls at the bottom and top, in the frozen mode (nothing
moves): the contact of two media (harmonic conductivity), a diffusion step, the
Stefan tube. Then the frozen drop in the Dirichlet box against the 2D quasi-steady
law, and the moving drop with heat transfer against the wet-bulb limit and the 2D-law
lifetimes. Each function returns :class:`evapsph.verification.Check` objects; the test
suite calls them with short settings, ``evapsph validate`` with the long ones.
"""
from __future__ import annotations

import math
import time

import numpy as np

from evapsph.theory import solutions as th
from evapsph.config import load_config
from evapsph.engine.geometry import build_particles, mirror_map
from evapsph.engine.schedule import Schedule
from evapsph.engine.solver import Simulation, SimulationUnstable
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.theory.outflow import case_wet_bulb
from evapsph.theory.sound_speeds import background_pressure
from evapsph.verification.checks import Check

#: the paper's physics exactly: the model is verified at K = 1 (the clock is verified in
#: tests/test_clock.py and by `evapsph clock-study`)
EXACT = "evaporation.acceleration=1"


def strip(nx: int, n_liquid: int, n_gas: int, dx: float, *, heat: bool, mass: bool, T_l: float = 353.0,
          T_g: float = 373.0, Y_low: float = 0.0, liquid: bool = True, extra: list[str] | None = None) -> Simulation:
    """A frozen 1D strip: ``n_liquid`` rows of liquid (or of gas at Y = ``Y_low`` if not
    ``liquid``) below ``n_gas`` rows of gas; mirror walls left/right, Dirichlet walls below
    (the lower medium's far state) and above (the gas's)."""
    width, height = nx * dx, (n_liquid + n_gas) * dx
    sets = [f"domain.dx={dx!r}", f"domain.width={width!r}", f"domain.height={height!r}",
            'domain.lattice="square"',  # rows of dx and the mirror walls need the square lattice
            "evaporation.enabled=true", "evaporation.frozen=true", "evaporation.merge_split=false",
            f"evaporation.heat_transfer={'true' if heat else 'false'}",
            f"evaporation.mass_transfer={'true' if mass else 'false'}",
            f"liquid.T0={T_l!r}", f"gas.T0={T_g!r}", "run.name=\"strip\""] + (extra or [])
    cfg = load_config({"run": {}}, sets)
    parts, layout = build_particles(cfg)
    y0 = n_liquid * dx
    low = parts.x[:, 1] < y0
    if liquid:
        sel = low & (parts.phase == GAS)
        parts.phase[sel] = LIQUID
        parts.rho[sel] = cfg.liquid.rho
        parts.m[sel] = cfg.liquid.rho * dx * dx
        parts.M[sel] = 0.0
        parts.p[sel] = background_pressure(cfg)
    parts.T[low] = T_l
    parts.Y[low] = Y_low if not liquid else 0.0
    parts.M[low & (parts.phase != LIQUID)] = parts.m[low & (parts.phase != LIQUID)] * Y_low
    sim = Simulation(cfg, parts, layout)
    sim.mirror = mirror_map(parts.x, parts.phase, width, height, dx, "x")
    sim.y0 = y0
    return sim


def _column_profile(sim, field):
    """Row-averaged profile of a field (fluid only): (y, value)."""
    s = sim.state
    f = s.phase != BOUNDARY
    y = np.round(s.x[f, 1] / sim.cfg.domain.dx, 6)
    rows = np.unique(y)
    vals = np.array([field[f][y == r].mean() for r in rows])
    return rows * sim.cfg.domain.dx, vals


def contact_temperature(dx: float = 1e-5, t_end: float = 2.8e-3) -> list[Check]:
    """Liquid at 353 K against gas at 373 K: contact temperature and erf profiles."""
    sim = strip(8, 30, 150, dx, heat=True, mass=False)
    cfg = sim.cfg
    liq, gas = cfg.liquid, cfg.gas
    sim.advance(t_end)
    e_l, e_g = th.effusivity(liq.k, liq.rho, liq.cp), th.effusivity(gas.k, gas.rho, gas.cp)
    T_c = th.contact_temperature(liq.T0, e_l, gas.T0, e_g)
    y, T = _column_profile(sim, sim.state.T)
    s = y - sim.y0
    exact = np.where(s < 0, th.contact_profile(s, sim.t, liq.T0, T_c, liq.k / (liq.rho * liq.cp)),
                     th.contact_profile(s, sim.t, gas.T0, T_c, gas.k / (gas.rho * gas.cp)))
    first = int(np.argmax(s > 0)) - 1  # the liquid row next to the interface
    return [
        Check("contact temperature (first liquid row)", float(T[first]), T_c, 0.2, "K", kind="absolute",
              series={"y_mm": s * 1e3, "T": T, "T exact": exact}),
        Check("contact: max |T - erf solution|", float(np.abs(T - exact).max()), 0.0, 0.5, "K", kind="max"),
    ]


def diffusion_step(dx: float = 4e-5, t_end: float = 5e-3, Y_low: float = 0.02) -> list[Check]:
    """A step of vapour in stagnant gas: the profile and the mass crossing the midplane."""
    n = 50
    sim = strip(8, n, n, dx, heat=False, mass=True, liquid=False, Y_low=Y_low)
    s = sim.state
    upper = (s.phase == GAS) & (s.x[:, 1] > sim.y0)
    sim.advance(t_end)
    D, rho = sim.cfg.gas.D, sim.cfg.gas.rho
    y, Y = _column_profile(sim, s.Y)
    exact = th.diffusion_step(y - sim.y0, sim.t, Y_low, 0.0, D)
    crossed = float(s.M[upper].sum()) / (8 * dx)
    crossed_exact = rho * Y_low * math.sqrt(D * sim.t / math.pi)
    return [
        Check("diffusion step: vapour mass crossing the midplane", crossed, crossed_exact, 0.05, "kg/m^2",
              series={"y_mm": (y - sim.y0) * 1e3, "Y": Y, "Y exact": exact}),
        Check("diffusion step: max |Y - erf solution| / jump", float(np.abs(Y - exact).max() / Y_low), 0.0, 0.05,
              kind="max"),
    ]


def stefan_tube(dx: float = 4e-5, n_gas: int = 40, t_end: float = 0.1) -> list[Check]:
    """Steady evaporation through a column of stagnant gas onto a Dirichlet Y = 0 lid."""
    sim = strip(8, 5, n_gas, dx, heat=False, mass=True)
    sim.advance(t_end)
    s = sim.state
    flux = float(-sim.mdot[s.phase == LIQUID].sum()) / (8 * dx)
    gas = sim.cfg.gas
    ref = th.stefan_tube_flux(n_gas * dx, gas.rho, gas.D, float(sim.saturation(sim.cfg.liquid.T0)), gas.Y0)
    return [Check(f"Stefan tube L = {n_gas} dx: steady vapour flux", flux, ref, 0.05, "kg/(m^2 s)")]


def frozen_drop(dx: float = 4e-5, t_end: float = 0.05, overrides=(), tolerance: float = 0.05) -> Check:
    """A frozen drop at fixed T in the Dirichlet box: steady rate against the 2D law;
    ``overrides``: further config overrides ("section.key=value")."""
    cfg = load_config("single-evaporation", [EXACT, "evaporation.frozen=true", "evaporation.heat_transfer=false",
                                             f"domain.dx={dx!r}", *overrides])
    sim = Simulation(cfg)
    s = sim.state
    liq = s.phase == LIQUID
    R = math.sqrt(liq.sum() * sim.layout.cell_area / math.pi)  # radius of the liquid's lattice area
    gas = cfg.gas
    Y_s = float(sim.saturation(cfg.liquid.T0))
    R_inf = th.conformal_radius_square(cfg.domain.width)
    ref = th.rate_2d(R, R_inf, gas.rho, gas.D, Y_s, gas.Y0)
    sim.advance(t_end)
    rate = float(-sim.mdot[liq].sum())
    absorbed = float(sim.mdot[s.phase == BOUNDARY].sum())
    return Check(f"frozen drop dx={dx * 1e3:g} mm: steady rate vs 2D law", rate, ref, tolerance, "kg/(m s)",
                 details={"absorbed_rate": absorbed, "R_eq": R, "steps": sim.step_count, "Y_s": Y_s})


def frozen_sphere(dx: float = 4e-5, far_field: float = 10.0, t_end: float = 0.15, overrides=(),
                  tolerance: float = 0.03) -> Check:
    """The frozen drop as a sphere (axisymmetric) inside a Dirichlet far field at R_inf =
    ``far_field`` R: its steady rate against 4 pi rho_g D ln(1+B) / (1/R - 1/R_inf), with R
    the radius of the sphere of the liquid's lattice volume. Measured with R_inf = 10 R at
    0.15 s: +1.51 / +1.27 / +1.25 % at dx = 0.06 / 0.04 / 0.03 mm (docs/validation/report.md),
    not yet steady there (at 0.04 mm the walls absorb 3.2 % less than the drop gives)."""
    R0 = 3e-4
    R_inf = far_field * R0
    cfg = load_config("frozen-evaporation-axisymmetric", [
        EXACT, f"domain.dx={dx!r}", f"domain.width={R_inf!r}", f"domain.height={2 * R_inf!r}",
        f"domain.far_field_radius={R_inf!r}", f"droplets.0.y={R_inf!r}", *overrides])
    sim = Simulation(cfg)
    s = sim.state
    liq = s.phase == LIQUID
    volume = 2.0 * math.pi * float((s.m[liq] / s.rho[liq]).sum())  # ring volumes 2 pi A r
    R = (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)
    gas = cfg.gas
    Y_s = float(sim.saturation(cfg.liquid.T0))
    ref = th.rate_sphere(R, R_inf, gas.rho, gas.D, Y_s, gas.Y0)
    sim.advance(t_end)
    rate = 2.0 * math.pi * float(-sim.mdot[liq].sum())
    absorbed = 2.0 * math.pi * float(sim.mdot[s.phase == BOUNDARY].sum())
    return Check(f"frozen sphere dx={dx * 1e3:g} mm, R_inf = {far_field:g} R: steady rate vs the exact sphere",
                 rate, ref, tolerance, "kg/s",
                 details={"absorbed_rate": absorbed, "R_eq": R, "steps": sim.step_count, "particles": s.n, "Y_s": Y_s,
                          "budget": sim.vapour_error(),
                          "closure_flow": sim.matched.Q if sim.matched is not None else math.nan})


#: liquid temperatures of the frozen drops near boiling and the surface Y_s of water there
#: (Clausius-Clapeyron, T_b = 373 K): 0.45, 0.68, 0.89
NEAR_BOILING_T = (358.0, 366.0, 371.0)


def near_boiling(geometry: str, T0: float, R_over_dx: float = 8.0, t_end: float = 0.08) -> Check:
    """The frozen paper drop held at T0 near its boiling point (strong evaporation: Y_s up
    to 0.9, B up to 8), planar in its box against the 2D law, or as a sphere in a far field
    of 5 R against 4 pi rho_g D ln(1+B) / (1/R - 1/R_inf); within 1 % at R/dx = 8. At 80 ms
    the rate is steady (the sphere at Y_s = 0.89: +0.76 % at 40 ms, +0.75 % at 60 and 80 ms),
    and the frozen sphere's surface rings still hold mass: at Y_s = 0.89 the first of them
    is gone at 0.11 s (frozen particles neither move nor merge)."""
    dx = 3e-4 / R_over_dx
    sets = [f"liquid.T0={T0!r}"]
    c = (frozen_sphere(dx, 5.0, t_end, sets, tolerance=0.01) if geometry == "axisymmetric"
         else frozen_drop(dx, t_end, sets, tolerance=0.01))
    c.name = f"{'sphere' if geometry == 'axisymmetric' else 'planar drop'} at Y_s = {c.details['Y_s']:.2f}: " + \
        c.name.split(": ", 1)[1]
    return c


def moving_drop(dx: float = 4e-5, t_end: float = 5e-3, samples: int = 25,
                overrides=()) -> tuple[list[Check], dict]:
    """The single-evaporation case with heat transfer, moving: d^2 falls, T_l falls
    toward (and stays above) the wet bulb, and the lifetime extrapolated from the rate
    lies between the 2D-law lifetimes at the extreme surface temperatures; ``overrides``:
    further config overrides ("section.key=value")."""
    cfg = load_config("single-evaporation", [EXACT, f"domain.dx={dx!r}", *overrides])
    sim = Simulation(cfg)
    from evapsph.analysis.diagnostics import history_row

    rows = [history_row(sim)]
    for k in range(1, samples + 1):
        sim.advance(t_end * k / samples)
        sim.check()
        rows.append(history_row(sim))
    hist = {c: np.array([r[c] for r in rows]) for c in rows[0]}
    liq, gas = cfg.liquid, cfg.gas
    R_inf = th.conformal_radius_square(cfg.domain.width)
    R = np.sqrt(hist["d2"]) / 2
    G = R * R * (np.log(R_inf / R) + 0.5)
    late = hist["t"] >= 0.6 * t_end
    slope = -np.polyfit(hist["t"][late], G[late], 1)[0]
    lifetime = float(hist["t"][-1] + G[-1] / slope)
    # the extreme surface temperatures of the run: over the interface particles and the samples
    T_hi, T_lo = np.nanmax(hist["interface_T_max"][1:]), np.nanmin(hist["interface_T_min"][1:])
    sat = sim.saturation
    bounds = [th.lifetime_2d(R[0], R_inf, liq.rho, gas.rho, gas.D, float(sat(T)), gas.Y0) for T in (T_hi, T_lo)]
    T_wb, _ = case_wet_bulb(cfg)
    dT = np.diff(hist["liquid_T_mean"])
    checks = [
        Check("moving drop: d^2 decreases (d2_end/d2_0)", float(hist["d2"][-1] / hist["d2"][0]), 1.0, 1.0 - 1e-9,
              kind="max"),
        Check("moving drop: liquid T falls every sample (max rise, K)", float(max(dT.max(), 0.0)), 0.0, 1e-9,
              "K", kind="max"),
        Check("moving drop: min liquid T above the wet bulb (T_wb - T_min, K)",
              float(T_wb - hist["liquid_T_min"].min()), 0.0, 0.0, "K", kind="max"),
        Check("moving drop: extrapolated lifetime within the 2D-law bounds", lifetime, 0.5 * sum(bounds),
              0.5 * abs(bounds[1] - bounds[0]), "s", kind="absolute",
              details={"bounds": bounds, "T_wb": T_wb}),
        Check("moving drop: mass budget (relative)", float(np.abs(hist["mass_error"]).max()), 0.0, 1e-12, kind="max"),
    ]
    checks[0].series = {"t": hist["t"], "d2 / d0^2": hist["d2"] / hist["d2"][0],
                        "liquid T mean [K]": hist["liquid_T_mean"]}
    return checks, hist


#: The strong drop: planar and isothermal, R = 0.2 mm with Y_s = 0.667
#: at its surface (M_v = M_a, h_v M / R_u = 1000 K, T_b = 400 K, T = 344.24 K), a gas ten
#: times lighter than the liquid (rho_l = 10, rho_g = 1 kg/m^3) with D = 2e-3 m^2/s, in a far
#: field of 4 R, K = 1, sound speeds "auto". Its vapour's diffusion time R^2 / D = 20 us is
#: an eighth of its life (160 us).
STRONG_DROP = ("domain.width=2.4e-3", "domain.height=2.4e-3", "domain.dx=2e-5", "domain.far_field_radius=8e-4",
               "droplets.0.x=1.2e-3", "droplets.0.y=1.2e-3", "droplets.0.radius=2e-4",
               "liquid.rho=10", "gas.rho=1", "gas.D=2e-3", "liquid.T0=344.24", "gas.T0=344.24",
               "liquid.molar_mass=0.029", f"liquid.latent_heat={1000 * 8.314 / 0.029!r}", "liquid.boiling_point=400",
               "evaporation.heat_transfer=false", EXACT,
               'numerics.sound_speed_liquid="auto"', 'numerics.sound_speed_gas="auto"')


def strong_cell(geometry: str = "planar", Y_s: float = 0.667, ratio: float = 10.0) -> list[str]:
    """The overrides of one cell of the strong-evaporation matrix: the strong drop
    (:data:`STRONG_DROP`, rho_g = 1 kg/m^3) with rho_l = ``ratio`` rho_g and both phases at
    the temperature where its Clausius-Clapeyron law (M_v = M_a, h_v M / R_u = 1000 K,
    T_b = 400 K) gives ``Y_s``: 1/T = 1/T_b - ln(Y_s) / 1000 K; as a sphere in the
    axisymmetric geometry (on the axis, the far field's 4 R all round)."""
    T = 1.0 / (1.0 / 400.0 - math.log(Y_s) / 1000.0)
    sets = [f"liquid.rho={ratio!r}", f"liquid.T0={T!r}", f"gas.T0={T!r}"]
    if geometry == "axisymmetric":
        R_inf = 8e-4
        sets += ['domain.geometry="axisymmetric"', f"domain.width={R_inf!r}", f"domain.height={2 * R_inf!r}",
                 "droplets.0.x=0.0", f"droplets.0.y={R_inf!r}"]
    return sets


def _reference_life(cfg, d2_end: float, t_probe: float = 1e-3, samples: int = 2001, widen: float = 4.0) -> float:
    """When the 1D reference of ``cfg`` reaches d^2/d0^2 = ``d2_end``: its history on
    ``samples`` times over a window from ``t_probe``, widened ``widen`` times until it gets
    there, interpolated (d^2 falls monotonically)."""
    from evapsph.analysis.transient_drop import transient_drop

    while True:
        probe = transient_drop(cfg, t_end=t_probe, times=np.linspace(0.0, t_probe, samples))
        rel = probe["d2"] / probe["d2"][0]
        if rel[-1] <= d2_end:
            return float(np.interp(-d2_end, -rel, probe["t"]))
        t_probe *= widen


def _deepest_enclosed_gas(sim, cfg) -> float:
    """The deepest gas particle that the liquid's colour contour encloses, in h
    (:func:`evapsph.analysis.diagnostics.gas_depths`; a sphere's half plane mirrored across
    the axis): 0 for a drop in one piece, about 1 h and more where gas has got into it."""
    from evapsph.analysis.diagnostics import gas_depths

    s = sim.state
    x, phase, m, rho = s.x, s.phase, s.m, s.rho
    if sim.axis:
        x = np.concatenate([x, x * np.array([-1.0, 1.0])])
        phase, m, rho = (np.concatenate([a, a]) for a in (phase, m, rho))
    depth = gas_depths(x, phase, m, cfg.domain.dx, rho=rho, h_factor=cfg.domain.h_factor)
    return float(depth.max(initial=0.0)) / (cfg.domain.h_factor * cfg.domain.dx)


def _strong_life(cfg, d2_end: float, samples: int, depth: bool = False) -> dict:
    """Run ``cfg`` beside its 1D reference (:mod:`evapsph.analysis.transient_drop`, the same
    surface start-up) at ``samples`` times up to where the reference reaches d^2/d0^2 =
    ``d2_end``. An instability stop ends the run where it happened: the rows so far and
    its message are kept (``stopped``). ``depth``: the deepest enclosed gas at each sample
    (:func:`_deepest_enclosed_gas`, ``depths``)."""
    from evapsph.analysis.diagnostics import history_row
    from evapsph.analysis.transient_drop import transient_drop

    t_end = _reference_life(cfg, d2_end)
    times = np.linspace(0.0, t_end, samples + 1)
    ref = transient_drop(cfg, t_end=t_end, times=times)
    t0 = time.perf_counter()
    sim = Simulation(cfg)
    rows = [history_row(sim)]
    excess, stopped = 0.0, None  # the gas's largest density excess from a quarter of the life on
    depths = [0.0]
    for t in times[1:]:
        try:
            sim.advance(float(t))
            sim.check()
        except SimulationUnstable as err:
            stopped = str(err)
            break
        rows.append(history_row(sim))
        if depth:
            depths.append(_deepest_enclosed_gas(sim, cfg))
        if t >= 0.25 * t_end:
            gas = sim.state.phase == GAS
            excess = max(excess, float(np.abs(sim.state.rho[gas] / cfg.gas.rho - 1.0).max()))
    d2 = np.array([r["d2"] for r in rows])
    d2 /= d2[0]
    ref_d2 = ref["d2"] / ref["d2"][0]
    return {"times": times, "t_end": t_end, "d2": d2, "ref_d2": ref_d2, "diff": d2 - ref_d2[:len(d2)],
            "rows": rows, "ref": ref, "sim": sim, "excess": excess, "stopped": stopped,
            "wall_s": time.perf_counter() - t0, "depths": np.array(depths)}


def strong_drop(R_over_dx: float = 10.0, d2_end: float = 0.1, samples: int = 20, tolerance: float = 0.02,
                overrides=()) -> Check:
    """The strong drop (:data:`STRONG_DROP`, with the open far field) against its 1D reference
    (:mod:`evapsph.analysis.transient_drop`, the same surface start-up) over its life: the
    largest deviation of d^2/d0^2 from the reference over ``samples`` times up to where the
    reference reaches ``d2_end``. Measured at the default p_r = 150 Pa: 0.122, 0.071, 0.071 and
    0.061 at R/dx = 5, 7.5, 10 and 15, the SPH drop behind; with ``numerics.p_ref = "auto"``
    (2000 Pa) 0.028, 0.015, 0.011 and 0.012, most of it by the gas's compression
    (:func:`strong_drop_checks`; docs/model.md, "Strong evaporation")."""
    dx = 2e-4 / R_over_dx
    cfg = load_config("single-evaporation", [*STRONG_DROP, f"domain.dx={dx!r}", "domain.far_field_open=true",
                                             *overrides])
    life = _strong_life(cfg, d2_end, samples)
    if life["stopped"]:
        raise SimulationUnstable(life["stopped"])
    sim, times, d2, ref_d2, diff = life["sim"], life["times"], life["d2"], life["ref_d2"], life["diff"]
    k = int(np.argmax(np.abs(diff)))
    c = Check(f"strong drop R/dx = {R_over_dx:g}: largest deviation of d^2/d0^2 from the 1D reference, "
              f"to d^2/d0^2 = {d2_end:g}",
              float(abs(diff[k])), 0.0, tolerance, kind="max",
              details={"at_t": float(times[k]), "signed": float(diff[k]), "t_end": life["t_end"],
                       "steps": sim.step_count, "particles": sim.state.n, "outlet": sim.outlet,
                       "refinements": sim.refinements, "mass_budget": sim.mass_error(),
                       "vapour_budget": sim.vapour_error(), "d2_end": float(d2[-1]),
                       "gas_density_excess": life["excess"]})
    c.expected = ("the particles' gas lags the receding surface and the 1D reference's inflowing air "
                  "(docs/model.md, 'Strong evaporation'); a known deficit")
    # a profile panel per resolution: the SPH points beside the reference's line
    c.series = {"t [us]": times * 1e6, "SPH d^2/d0^2": d2, "1D reference d^2/d0^2, exact": ref_d2}
    return c


#: The options that carry strong evaporation (docs/model.md, "Strong evaporation"): the
#: liquid's volume leaves with its evaporated mass, the Shepard filter every 5 steps, an
#: artificial viscosity of 0.5 within each phase, the plain cross-phase pressure (the
#: balanced one's rest does not survive the filter at a low density ratio) and particle
#: shifting (beta = 0.1, both fluids: it closes the gap the gas leaves before the surface).
STRONG_OPTIONS = ('evaporation.phase_change_volume="removed"', "numerics.shepard_every=5",
                  "numerics.artificial_viscosity=0.5", 'numerics.cross_phase_pressure="plain"',
                  "numerics.shifting=0.1")
#: The isothermal strong-evaporation matrix: the surface's Y_s, and rho_l / rho_g with
#: rho_g = 1 kg/m^3 (:func:`strong_cell`).
MATRIX_Y_S = (0.1, 0.35, 0.667, 0.9)
MATRIX_RATIOS = (10.0, 100.0, 833.0)


def matrix_cell(geometry: str, Y_s: float, ratio: float, R_over_dx: float = 10.0, d2_end: float = 0.1,
                samples: int = 20, tolerance: float = 0.02) -> list[Check]:
    """One cell of the strong-evaporation matrix (:func:`strong_cell` with
    :data:`STRONG_OPTIONS`) against its 1D reference over its life: the largest deviation of
    d^2/d0^2 from the reference at ``samples`` times up to the reference's ``d2_end``, and
    whether the drop stays in one piece: the deepest gas its liquid encloses at any sample
    (:func:`_deepest_enclosed_gas`, bound 1 h as for the capillary cases). A run that stops
    unstable fails both (infinite) and keeps its points to the stop for the figure. The
    vapour's diffusion time R0^2 / D against the reference's life is in the details
    (``diffusion_share``): whatever D is, a quasi-steady drop's is
    ln(1 + B) rho_g / rho_l times a factor of its geometry (2 for a sphere in an unbounded
    gas; 1.26 for the planar drop in its far field of 4 R to d^2/d0^2 = 0.1)."""
    dx = 2e-4 / R_over_dx
    cfg = load_config("single-evaporation", [*STRONG_DROP, f"domain.dx={dx!r}", "domain.far_field_open=true",
                                             *strong_cell(geometry, Y_s, ratio), *STRONG_OPTIONS])
    life = _strong_life(cfg, d2_end, samples, depth=True)
    sim, times, d2, diff = life["sim"], life["times"], life["d2"], life["diff"]
    k = int(np.argmax(np.abs(diff)))
    shape = "sphere" if geometry == "axisymmetric" else "planar"
    c = Check(f"{shape} Y_s = {Y_s:g}, rho_l/rho_g = {ratio:g}, R/dx = {R_over_dx:g}: largest deviation of "
              f"d^2/d0^2 from the 1D reference, to d^2/d0^2 = {d2_end:g}",
              float("inf") if life["stopped"] else float(abs(diff[k])), 0.0, tolerance, kind="max",
              details={"at_t": float(times[k]), "signed": float(diff[k]), "t_end": life["t_end"],
                       "steps": sim.step_count, "particles": sim.state.n, "wall_s": life["wall_s"],
                       "mass_budget": sim.mass_error(), "vapour_budget": sim.vapour_error(),
                       "diffusion_share": (cfg.droplets[0].radius ** 2 / cfg.gas.D) / life["t_end"],
                       "gas_density_excess": life["excess"],
                       "grid": (f"{shape}, rho_l/rho_g = {ratio:g}", f"Y_s = {Y_s:g}")})
    if life["stopped"]:
        c.details["message"] = life["stopped"]
    points = np.full(len(times), np.nan)  # the SPH points to the stop, if it stopped
    points[:len(d2)] = d2
    c.series = {"t / life": times / life["t_end"], "SPH d^2/d0^2": points,
                "1D reference d^2/d0^2, exact": life["ref_d2"]}
    depths = life["depths"]
    j = int(np.argmax(depths))
    whole = Check(f"{c.name.split(':')[0]}: deepest gas particle inside the liquid / h (any sample)",
                  float("inf") if life["stopped"] else float(depths[j]), 0.0, 1.0, "", kind="max",
                  details={"at_t": float(times[j]), "samples_with_gas_inside": int((depths > 0).sum())})
    return [c, whole]


def _as_run(sim: Simulation, cfg, until) -> str | None:
    """Step ``sim`` as ``evapsph run`` does (:class:`evapsph.engine.schedule.Schedule`: each
    step lands on the next history or frame time, checked at each history time) and call
    ``until(sim)`` at each history time until it returns true; a drop that goes unstable
    ends it with the message (returned). A strong-evaporation run is sensitive to where its
    steps land, so this is the case as a user runs it."""
    schedule = Schedule.of(cfg)
    try:
        while schedule.running(sim.t):
            sim.step(schedule.target() - sim.t)
            if schedule.history_due(sim.t):
                sim.check()
                if until(sim):
                    return None
            schedule.frame_due(sim.t)
    except SimulationUnstable as err:
        return str(err)
    return None


def fuel_cell(R_over_dx: float = 10.0, d2_end: float = 0.1) -> list[Check]:
    """The non-isothermal cell of the strong-evaporation matrix: the built-in case
    ``heptane-drop-pressurised`` (an n-heptane sphere heating from 300 K in nitrogen at 741 K
    and 1 MPa, rho_l/rho_g about 150, its Y_s rising past 0.9, B past 10) at R0/dx =
    ``R_over_dx``, stepped as ``evapsph run`` steps it, against its 1D reference at each
    history time until the drop's d^2/d0^2 (or the reference's) falls to ``d2_end``: the
    largest deviation of d^2/d0^2 (bound 0.02) and of the interface's mean temperature
    (the liquid particles with a gas neighbour, against the reference's T_s; bound 1 K)
    from a tenth of the reference's life on (before it the particles' surface band lags the
    reference's surface, which jumps at t = 0)."""
    from evapsph.analysis.diagnostics import history_row
    from evapsph.analysis.transient_drop import transient_drop

    cfg = load_config("heptane-drop-pressurised", [f"domain.dx={3.5e-4 / R_over_dx!r}"])
    life = _reference_life(cfg, d2_end, t_probe=4.0, samples=4001, widen=2.0)  # 1.33 s at R/dx = 7
    t0 = time.perf_counter()
    sim = Simulation(cfg)
    rows = [history_row(sim)]

    def until(sim):
        rows.append(history_row(sim))
        return rows[-1]["d2"] / rows[0]["d2"] <= d2_end or sim.t >= life * (1 - 1e-9)

    stopped = _as_run(sim, cfg, until)
    wall = time.perf_counter() - t0
    t = np.array([r["t"] for r in rows])
    ref = transient_drop(cfg, t_end=float(t[-1]), times=t)
    d2 = np.array([r["d2"] for r in rows]) / rows[0]["d2"]
    ref_d2 = ref["d2"] / ref["d2"][0]
    diff = d2 - ref_d2
    k = int(np.argmax(np.abs(diff)))
    T = np.array([r["interface_T_mean"] for r in rows])
    dT = T - ref["interface_T_mean"]
    late = t >= 0.1 * life
    j = int(np.flatnonzero(late)[np.argmax(np.abs(dT[late]))]) if late.any() else 0
    name = f"heptane sphere at 1 MPa, R/dx = {R_over_dx:g}"
    details = {"at_t": float(t[k]), "signed": float(diff[k]), "t_end": life, "steps": sim.step_count,
               "particles": sim.state.n, "wall_s": wall, "mass_budget": sim.mass_error(),
               "vapour_budget": sim.vapour_error(), "ended_at": float(t[-1]), "d2_end": float(d2[-1])}
    if stopped:
        details["message"] = stopped
    c = Check(f"{name}: largest deviation of d^2/d0^2 from the 1D reference, to d^2/d0^2 = {d2_end:g}",
              float("inf") if stopped else float(abs(diff[k])), 0.0, 0.02, kind="max", details=details)
    c.series = {"t [s]": t, "SPH d^2/d0^2": d2, "1D reference d^2/d0^2, exact": ref_d2}
    h = Check(f"{name}: largest deviation of the interface's mean temperature from the reference's T_s, "
              "from a tenth of the life on", float("inf") if stopped else float(abs(dT[j])), 0.0, 1.0, "K",
              kind="max", details={"at_t": float(t[j]), "signed": float(dT[j])})
    h.series = {"t [s]": t, "SPH interface T mean [K]": T, "1D reference T_s [K], exact": ref["interface_T_mean"]}
    return [c, h]


def strong_drop_checks(R_over_dx: float = 10.0, overrides=()) -> list[Check]:
    """The strong drop's deviation from its reference (:func:`strong_drop`) and, beside it,
    its weak compressibility: the gas's largest density excess from a quarter of the life on,
    against the 3 % a weakly compressible gas should keep. The vapour-laden gas next to the
    drop compresses, more so at a higher background pressure, and the transfer's rho D rises
    with it: at ``p_ref = "auto"`` that is most of the d^2 agreement (with rho D at the
    reference density the deviation at R/dx = 10 is 0.051, not 0.011; measured, docs/model.md,
    "Strong evaporation")."""
    c = strong_drop(R_over_dx, overrides=overrides)
    d = Check(f"strong drop R/dx = {R_over_dx:g}: the gas's largest density excess from a quarter of its life on",
              c.details["gas_density_excess"], 0.0, 0.03, kind="max",
              expected="the vapour-laden gas next to the drop compresses, the more the higher p_r "
                       "(docs/model.md, 'Strong evaporation'); a known deficit")
    return [c, d]
