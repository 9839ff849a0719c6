"""Heat and mass transfer against analytic solutions, and the budgets."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.theory import solutions as th
from evapsph.verification import evaporation as ve
from evapsph.physics.saturation import Saturation
from evapsph.engine.state import BOUNDARY, GAS, LIQUID

#: the paper's physics exactly: the model is verified at K = 1 (the clock is verified in
#: tests/test_clock.py and by `evapsph clock-study`)
EXACT = "evaporation.acceleration=1"

WATER = Saturation(2.3e6, 0.018, 0.029, 373.0)


def test_saturation_mass_fraction():
    assert WATER(353.0) == pytest.approx(0.3544, abs=5e-4)
    assert WATER(321.0) == pytest.approx(0.0747, abs=5e-4)
    assert WATER(373.0) == pytest.approx(0.95)  # capped at the boiling point
    assert WATER(300.0) < WATER(321.0) < WATER(353.0)


def test_reference_numbers():
    assert th.d2_law_lifetime(6e-4, 1000, 1.2, 2e-5, 0.3545) == pytest.approx(4.2835, abs=1e-4)
    assert th.d2_law_lifetime(6e-4, 1000, 1.2, 2e-5, 0.075) == pytest.approx(24.0503, abs=1e-4)
    T_s, Y_s = th.wet_bulb(373.0, 1000.0, 2.3e6, 0.046 / (1.2 * 1000 * 2e-5), WATER)
    assert T_s == pytest.approx(312.6, abs=0.05) and Y_s == pytest.approx(0.0485, abs=2e-4)
    assert th.stefan_phi(0.3545) == pytest.approx(0.23319, abs=1e-5)
    assert th.stefan_phi(0.075) == pytest.approx(0.04352, abs=1e-5)
    e_l, e_g = th.effusivity(0.6, 1000, 4180), th.effusivity(0.046, 1.2, 1000)
    assert th.contact_temperature(353, e_l, 373, e_g) == pytest.approx(353.09, abs=0.005)
    # the 2D law's R(t) reaches zero at its lifetime
    R_inf = th.conformal_radius_square(2.4e-3)
    life = th.lifetime_2d(3e-4, R_inf, 1000, 1.2, 2e-5, 0.3545)
    assert th.radius_2d(0.999 * life, 3e-4, R_inf, 1000, 1.2, 2e-5, 0.3545) < 0.1 * 3e-4


def test_square_conformal_radius_against_finite_differences():
    """Inner conformal radius of the square: exp(h(0)), h harmonic with h = ln r on the
    boundary, solved by 5-point finite differences on [-1, 1]^2 (side 2)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl

    vals = []
    for n in (64, 128):
        x = np.linspace(-1, 1, n + 1)
        N = n - 1
        lap1 = sp.diags([np.ones(N - 1), -2 * np.ones(N), np.ones(N - 1)], [-1, 0, 1])
        A = sp.kronsum(lap1, lap1).tocsr()
        X, Y = np.meshgrid(x, x, indexing="ij")
        b = np.log(np.hypot(X, Y) + 1e-300)
        rhs = np.zeros((N, N))
        rhs[0, :] -= b[0, 1:-1]
        rhs[-1, :] -= b[-1, 1:-1]
        rhs[:, 0] -= b[1:-1, 0]
        rhs[:, -1] -= b[1:-1, -1]
        h = spl.spsolve(A, rhs.ravel()).reshape(N, N)
        vals.append(math.exp(h[N // 2, N // 2]) / 2)
    extrapolated = vals[1] + (vals[1] - vals[0]) / 3  # second order
    assert extrapolated == pytest.approx(th.SQUARE_CONFORMAL, rel=2e-3)
    assert abs(th.SQUARE_CONFORMAL - 0.59017) > 0.04  # not the exterior capacity


def test_contact_temperature_of_two_media():
    c_T, c_prof = ve.contact_temperature()
    assert abs(c_T.measured - 353.09) < 0.2, c_T
    assert c_prof.passed, c_prof


def test_diffusion_step():
    for c in ve.diffusion_step():
        assert c.passed, c


def test_stefan_tube_flux():
    (c,) = ve.stefan_tube()
    assert c.passed, c


def test_frozen_drop_rate_converges_to_the_2d_law():
    coarse = ve.frozen_drop(6e-5)
    paper = ve.frozen_drop(4e-5)
    assert paper.passed, paper          # within 5 % at the paper's resolution
    assert paper.error < coarse.error   # and closer at finer resolution
    # the walls absorb what the drop loses (steady state)
    assert paper.details["absorbed_rate"] == pytest.approx(paper.measured, rel=0.01)


@pytest.mark.parametrize("case", ["single-evaporation", "frozen-evaporation-axisymmetric"])
def test_frozen_particles_keep_their_volume(case):
    """Frozen, each particle's density follows its mass (V = m / rho stays put). The Shepard
    filter had gone on every 20 steps in the frozen mode too, moving volume from the
    surface's drained liquid particles to the interior: the frozen sphere at Y_s = 0.68
    then fell from +1.2 % to -2.8 % of the exact rate by 0.15 s (R/dx = 5) and to -17.7 %
    by 0.3 s (R/dx = 8), while a liquid 100 times denser, which drains nothing, held +1.2 %.
    Nor does a drained particle merge or a ring refine: nothing moves (merged, the sphere at
    Y_s = 0.89 fell from +0.8 % to -2.6 % by 80 ms). Here the merge threshold is set just
    below the start's mass, so that merging would begin at once."""
    cfg = evapsph.load_config(case, [EXACT, "evaporation.frozen=true", "evaporation.heat_transfer=false",
                                     "domain.dx=1e-4", "liquid.T0=366", "evaporation.merge_ratio=0.999",
                                     "numerics.initial_pressure=\"reference\""])  # m = m_ref at the start
    sim = evapsph.Simulation(cfg)
    s = sim.state
    fluid = s.phase != 2
    V0 = s.m[fluid] / s.rho[fluid]
    m0, x0, n0 = s.m[fluid].copy(), s.x.copy(), s.n
    for _ in range(45):
        sim.step()
    assert (s.m[fluid] < 0.999 * m0).any()  # the liquid drained past the merge threshold
    assert s.n == n0 and np.array_equal(s.x, x0) and sim.merges == 0 and sim.refinements == 0
    assert np.abs(s.m[fluid] / s.rho[fluid] / V0 - 1).max() < 1e-12


def _run_budget(steps, overrides=()):
    cfg = evapsph.load_config("single-evaporation", [EXACT, *overrides])
    sim = evapsph.Simulation(cfg)
    return sim


@pytest.mark.slow
def test_budgets_to_round_off_over_thousands_of_steps():
    sim = _run_budget(0)
    n0 = sim.state.n
    counts = (sim.state.count(LIQUID), sim.state.count(GAS))
    worst = [0.0, 0.0, 0.0]
    for _ in range(30):
        sim.advance(sim.t + 1e9, max_steps=100)
        e = abs(sim.energy_total() / sim.energy0 - 1)
        worst = [max(worst[0], abs(sim.mass_error())), max(worst[1], abs(sim.vapour_error())), max(worst[2], e)]
    assert sim.step_count == 3000
    assert sim.evaporated_mass > 0 and sim.absorbed_mass > 0
    assert max(worst) < 1e-12, worst
    # the transferred mass carries its momentum: fluid momentum + wall and CSF impulse conserved
    assert np.abs(sim.momentum_error()).max() < 1e-12 * float((sim.state.m * np.abs(sim.state.v).max()).sum())
    assert sim.state.n == n0 and (sim.state.count(LIQUID), sim.state.count(GAS)) == counts
    # pairwise antisymmetry: the transfer and conduction rates sum to zero over all particles
    assert abs(sim.mdot.sum()) < 1e-12 * np.abs(sim.mdot).sum()
    assert abs(sim.qdot.sum()) < 1e-12 * np.abs(sim.qdot).sum()


def test_merging_and_splitting_in_the_step_conserve_everything():
    sim = _run_budget(0)
    s = sim.state
    liq = np.flatnonzero(s.phase == LIQUID)
    centre = np.array([1.2e-3, 1.2e-3])
    outer = liq[np.argsort(-np.hypot(*(s.x[liq] - centre).T))[:6]]
    s.m[outer] *= 0.45          # light interface particles, as after long evaporation
    s.rho[outer] *= 0.45        # same volume
    sim.liquid_mass0 = float(s.m[s.phase == LIQUID].sum())
    sim.mass0 = float(s.m[s.phase != BOUNDARY].sum())
    sim.energy0 = sim.energy_total()
    n_liq = s.count(LIQUID)
    mom0 = sim.fluid_momentum() + 0.0
    sim.advance(1.0, max_steps=50)
    assert sim.merges == 6
    assert s.count(LIQUID) == n_liq - 6 and s.n == sim.neighbours.n
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert np.all(s.m[s.phase == LIQUID] >= 0.5 * sim.m_ref[0])
    assert np.abs(sim.momentum_error()).max() < 1e-12 * max(np.abs(mom0).max(), 1e-12) + 1e-15


@pytest.mark.parametrize("K, ratio_max", [(1.0, 1e-6), (100.0, 0.1)])
def test_the_mass_source_of_continuity_keeps_each_particles_volume(K, ratio_max):
    """Eq. (3)'s source rho mdot/m: a particle's density follows the mass it gains or loses,
    so its volume m/rho is the flow's alone. The drop at rest without surface tension and at
    the uniform reference pressure (no flow in the first step): after one step every particle
    whose mass changed keeps its volume, to 2e-16 against a mass change of 0.36 % in the single
    pass (K = 1; ratio of the relative changes 3e-10), and to 6 % of its 27 % mass change in
    K = 100's three sub-steps (the source is integrated step by step, the mass ratio exactly).
    Without the source the volume would change by the whole mass change (ratio 1)."""
    cfg = evapsph.load_config("single-evaporation", [f"evaporation.acceleration={K!r}", "domain.dx=8e-5",
                                                     "evaporation.merge_split=false", "evaporation.acceleration_ramp=0",
                                                     "evaporation.surface_ramp=0", "numerics.surface_tension=false",
                                                     'numerics.initial_pressure="reference"'])
    sim = evapsph.Simulation(cfg)
    s = sim.state
    m0, V0 = s.m.copy(), s.m / s.rho
    sim.step()
    changed = (s.phase != BOUNDARY) & (s.m != m0)
    assert changed.sum() > 50
    dm = np.abs(s.m / m0 - 1)[changed]
    dV = np.abs(s.m / s.rho / V0 - 1)[changed]
    assert (dV / dm).max() < ratio_max, (dV / dm).max()


def test_frozen_needs_something_to_evolve():
    with pytest.raises(evapsph.ConfigError, match="nothing"):
        evapsph.load_config("single-evaporation", [EXACT, "evaporation.frozen=true", "evaporation.heat_transfer=false",
                                                   "evaporation.mass_transfer=false"])


@pytest.mark.slow
def test_moving_drop_evaporates_between_the_2d_law_bounds():
    """Moving drop, heat transfer on (R/dx = 5, 30 ms): d^2 falls, T_l falls toward the wet
    bulb, and the lifetime extrapolated from the late rate lies between the 2D-law
    lifetimes at the highest and lowest surface temperatures of the run."""
    checks, hist = ve.moving_drop(6e-5, 0.03, samples=30)
    for c in checks:
        assert c.passed, (c.name, c.measured, c.reference, c.details)
    assert hist["liquid_T_mean"][-1] < 353.0 - 1.0


def _assert_resolutions_agree(dxs, end: float) -> None:
    """The single drop at each dx, frozen transport with heat, to ``end``: the evaporated
    masses within 5 % of their mean, the mass budget to 1e-12."""
    lost = []
    for dx in dxs:
        cfg = evapsph.load_config("single-evaporation", [EXACT, "evaporation.frozen=true", f"domain.dx={dx!r}"])
        sim = evapsph.Simulation(cfg)
        sim.advance(end)
        lost.append(sim.evaporated_mass)
        assert abs(sim.mass_error()) < 1e-12
    lost = np.array(lost)
    assert (lost.max() - lost.min()) / lost.mean() < 0.05, lost


@pytest.mark.slow
def test_resolution_study_evaporated_mass_agrees():
    """The four resolutions of Figs. 7-8 (frozen transport, heat on, 5 ms): the evaporated
    masses agree within 5 % (the liquid-mass curves then agree to ~1e-5)."""
    _assert_resolutions_agree((5e-5, 4e-5, 3e-5, 2e-5), 5e-3)


def _per_drop_evaporation(dx: str, end: float) -> dict:
    """The interacting drops at C = 2 and 4 and the single drop (frozen transport): each
    run's evaporated mass per drop, every budget checked to 1e-12."""
    per_drop = {}
    for label, sets in (("C=2", ["drop_row.spacing_ratio=2"]), ("C=4", ["drop_row.spacing_ratio=4"]),
                        ("single", ["drop_row.count=1", "drop_row.spacing_ratio=4"])):
        cfg = evapsph.load_config("interacting-evaporation", [EXACT, "evaporation.frozen=true", f"domain.dx={dx}"] + sets)
        sim = evapsph.Simulation(cfg)
        sim.advance(end)
        assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
        per_drop[label] = sim.evaporated_mass / len(cfg.droplets)
    return per_drop


@pytest.mark.slow
def test_interacting_drops_trend_and_budget():
    """Neighbours shield each other: per-drop evaporation grows with C toward the single
    drop's (frozen transport, dx = 0.05 mm, 20 ms), and every run's budget closes."""
    per_drop = _per_drop_evaporation("5e-05", 0.02)
    assert per_drop["C=2"] < per_drop["C=4"] < per_drop["single"], per_drop


def test_fast_twin_budgets_to_round_off():
    """Fast twin of test_budgets_to_round_off_over_thousands_of_steps: the moving drop at
    dx = 0.08 mm, 1000 steps at K = 1: mass, vapour and energy (latent heat included) to
    1e-12 (measured 7e-16), momentum with the transferred mass's, pairwise antisymmetry."""
    cfg = evapsph.load_config("single-evaporation", [EXACT, "domain.dx=8e-5"])
    sim = evapsph.Simulation(cfg)
    worst = [0.0, 0.0, 0.0]
    for _ in range(10):
        sim.advance(sim.t + 1e9, max_steps=100)
        e = abs(sim.energy_total() / sim.energy0 - 1)
        worst = [max(worst[0], abs(sim.mass_error())), max(worst[1], abs(sim.vapour_error())), max(worst[2], e)]
    assert sim.step_count == 1000 and sim.evaporated_mass > 0
    assert max(worst) < 1e-12, worst
    assert np.abs(sim.momentum_error()).max() < 1e-12 * float((sim.state.m * np.abs(sim.state.v).max()).sum())
    assert abs(sim.mdot.sum()) < 1e-12 * np.abs(sim.mdot).sum()
    assert abs(sim.qdot.sum()) < 1e-12 * np.abs(sim.qdot).sum()


def test_fast_twin_moving_drop_evaporates_between_the_2d_law_bounds():
    """Fast twin of test_moving_drop_evaporates_between_the_2d_law_bounds: the moving drop at
    dx = 0.08 mm (R/dx = 3.75) with the evaporation clock K = 50 (ramped over 20 ms) to 20 ms:
    d^2 falls, T_l falls every sample toward the wet bulb (353 -> 350.9 K), the extrapolated
    lifetime between the 2D-law lifetimes at the extreme surface temperatures (9.34 s), the
    mass budget to 1e-12."""
    checks, hist = ve.moving_drop(8e-5, 0.02, samples=10, overrides=["evaporation.acceleration=50"])
    for c in checks:
        assert c.passed, (c.name, c.measured, c.reference, c.details)
    assert hist["liquid_T_mean"][-1] < 353.0 - 1.0


def test_fast_twin_resolution_study_evaporated_mass_agrees():
    """Fast twin of test_resolution_study_evaporated_mass_agrees: dx = 0.08 and 0.06 mm,
    frozen transport with heat, 2 ms: evaporated masses within 5 % (measured 1.0 %)."""
    _assert_resolutions_agree((8e-5, 6e-5), 2e-3)


def test_fast_twin_interacting_drops_trend_and_budget():
    """Fast twin of test_interacting_drops_trend_and_budget: dx = 0.08 mm, 10 ms, frozen
    transport: per-drop evaporation at C = 2 < C = 4 < the single drop (measured 4.53, 5.21,
    5.25e-7 kg/m), every budget to 1e-12."""
    per_drop = _per_drop_evaporation("8e-05", 0.01)
    assert per_drop["C=2"] < per_drop["C=4"] < per_drop["single"], per_drop


def test_laplacian_normalisation_on_a_lattice():
    """The Cleary Laplacian 2 sum_j V_j (f_i - f_j) F_ij of f = x^2 + y^2 (exact: 4) reads
    2.6 % low at h/dx = 1.3 without the eta regularisation (docs/theory.md) and 3.6 % low
    with it; with the moment normalisation c_i of the kernel refresh it is exact to
    round-off on the lattice."""
    from evapsph.physics.kernels import KERNEL_IDS, normalisation, support_radius
    from evapsph.engine.neighbours import NeighbourList

    dx, h = 1.0, 1.3
    kid = KERNEL_IDS["hyperbolic"]
    ii, jj = np.meshgrid(np.arange(21), np.arange(21), indexing="ij")
    x = np.column_stack([ii.ravel(), jj.ravel()]).astype(float) * dx
    V = np.full(x.shape[0], dx * dx)
    eta2 = (0.1 * h) ** 2
    corr = np.ones(x.shape[0])
    nl = NeighbourList(x.min(axis=0) - 3, x.max(axis=0) + 3, support_radius(kid, h), kid, h,
                       normalisation(kid, h, 2), dx)
    nl.update(x, V, np.zeros_like(V), False, np.zeros_like(V), eta2, corr)
    i = 10 * 21 + 10  # the centre
    f = (x ** 2).sum(axis=1)
    js = nl.nbr[nl.start[i]:nl.end[i]]
    g = nl.g[nl.start[i]:nl.end[i]]
    r2 = ((x[i] - x[js]) ** 2).sum(axis=1)
    F = g * r2 / (r2 + eta2)
    unregularised = 2 * np.sum(V[js] * (f[i] - f[js]) * g)
    plain = 2 * np.sum(V[js] * (f[i] - f[js]) * F)
    assert unregularised / 4 - 1 == pytest.approx(-0.026, abs=0.002)  # the reference figure (docs/theory.md)
    assert plain / 4 - 1 == pytest.approx(-0.036, abs=0.002)          # with eta^2 = 0.01 h^2 in F
    assert corr[i] * plain == pytest.approx(4.0, rel=1e-12)


def test_evaporation_checks_take_config_overrides():
    """verification.evaporation's runs take overrides (as the capillary ones take **over):
    a far-field vapour fraction of 0.1 lowers the frozen drop's 2D-law reference, on the
    same geometry (two steps of the run; no steady state needed)."""
    base = ve.frozen_drop(6e-5, t_end=1e-6)
    wet = ve.frozen_drop(6e-5, t_end=1e-6, overrides=["gas.Y0=0.1"])
    assert wet.details["R_eq"] == base.details["R_eq"]
    assert wet.reference < 0.9 * base.reference, (wet.reference, base.reference)


@pytest.mark.parametrize("geometry", ["planar", "axisymmetric"])
def test_fast_twin_frozen_drops_near_boiling(geometry):
    """Fast twin of test_frozen_drops_near_boiling_within_one_percent: Y_s = 0.89 (B = 8)
    at R/dx = 5, 50 ms, within 1.5 % of the exact quasi-steady rate (measured +0.97 %
    planar, +0.74 % sphere; at the low Y_s of the paper's drop the same resolution reads
    +1.2 %: no loss toward boiling)."""
    check = ve.near_boiling(geometry, 371.0, R_over_dx=5.0, t_end=0.05)
    assert check.details["Y_s"] > 0.88
    assert abs(check.error) < 0.015, check


@pytest.mark.slow
@pytest.mark.parametrize("geometry", ["planar", "axisymmetric"])
@pytest.mark.parametrize("T0", [366.0, 371.0])
def test_frozen_drops_near_boiling_within_one_percent(geometry, T0):
    """The frozen drop near boiling (Y_s = 0.68, 0.89) at R/dx = 8, 80 ms: within 1 % of
    the exact quasi-steady rate (measured at 80 ms: planar +0.76 / +0.65 %, sphere +0.98 /
    +0.75 %)."""
    check = ve.near_boiling(geometry, T0)
    assert abs(check.error) < 0.01, check
