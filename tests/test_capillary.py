"""The capillary acceptance checks of the engine issue (short versions of
``evapsph validate``). The thresholds are the issue's; the checks that the current
model does not meet yet are marked as strict expected failures, with the figures
measured when they were written, so that they flip to errors when the physics is fixed.
"""
import pytest

from evapsph.verification import capillary as V

NOT_MET = pytest.mark.xfail(strict=True, reason="capillary targets not met yet (see docs/verification.md)")


def _assert(check):
    assert check.passed, f"{check.name}: measured {check.measured:.4g}, reference {check.reference:.4g}, " \
                         f"error {check.error:.3g} > {check.tolerance}"


@pytest.mark.slow
def test_static_drop_laplace_jump_coarse():
    """R/dx = 7.5: jump within 10 % of sigma/R. Measured at 2 ms: +8.3 % (the paper's
    plain cross-phase pressure with the c_bar-gradient CSF and eps2 = 0.3: -17 %)."""
    jump, _ = V.static_drop(7.5, 2e-3)
    _assert(jump)


@pytest.mark.slow
def test_static_drop_fine():
    """R/dx = 15: jump within 5 %, max speed below 5 % of sqrt(sigma/(rho R)).
    Measured at 2 ms: +2.7 % and 0.012 (plain: -18 % and 5.7, an unstable gas band)."""
    jump, speed = V.static_drop(15, 2e-3)
    _assert(jump)
    _assert(speed)


@pytest.mark.slow
def test_static_drop_plain_cross_pressure_is_unbalanced():
    """The paper's reading (plain cross-phase pressure, CSF on the c_bar gradient,
    eps2 = 0.3) keeps the Laplace jump well short of sigma/R: the imbalance the default
    removes (-17 % measured; -8.8 % with eps2 = 0)."""
    jump, _ = V.static_drop(7.5, 2e-3, **{"numerics.cross_phase_pressure": '"plain"',
                                          "numerics.csf_gradient": '"smoothed"',
                                          "numerics.artificial_stress_eps2": 0.3})
    assert jump.measured < 0.9 * jump.reference


# --- the default tier's fast twins (R/dx = 7.5, a 1 mm box, 1-2 ms): the same physics as the
# slow checks above, coarser and shorter, with bounds set by what these runs measure

def test_fast_twin_static_drop_laplace_jump_and_speed():
    """Fast twin of test_static_drop_laplace_jump_coarse and test_static_drop_fine: R/dx = 7.5
    in a 1 mm box to 1 ms, the jump within 10 % of sigma/R (measured +6.0 %) and the largest
    speed at the end below 0.5 sqrt(sigma/(rho R)) (measured 0.23: the coarse drop still
    settles; 0.012 at R/dx = 15 by 2 ms). A CSF of the wrong sign or strength moves the jump
    by its whole size."""
    jump, speed = V.static_drop(7.5, 1e-3, box=1e-3)
    _assert(jump)
    assert speed.measured < 0.5, speed.measured


def test_fast_twin_plain_cross_pressure_is_unbalanced():
    """Fast twin of test_static_drop_plain_cross_pressure_is_unbalanced: the paper's reading
    in the same coarse drop keeps the jump short of sigma/R (measured -17.8 %)."""
    jump, _ = V.static_drop(7.5, 1e-3, box=1e-3, **{"numerics.cross_phase_pressure": '"plain"',
                                                      "numerics.csf_gradient": '"smoothed"',
                                                      "numerics.artificial_stress_eps2": 0.3})
    assert jump.measured < 0.9 * jump.reference


def test_fast_twin_unlimited_capillary_cross_pressure():
    """Fast twin of test_static_drop_unlimited_capillary_cross_pressure: the coarse drop with
    cross_phase_pressure = "capillary", jump within 10 % (measured +8.9 %), speed below 0.6
    (measured 0.45)."""
    jump, speed = V.static_drop(7.5, 1e-3, box=1e-3, **{"numerics.cross_phase_pressure": '"capillary"'})
    _assert(jump)
    assert speed.measured < 0.6, speed.measured


def test_fast_twin_mode2_period():
    """Fast twin of test_mode2_oscillation_period: R/dx = 7.5 with h = 1.5 dx over 2 ms (1.3
    periods) in a 1 mm box: the period within 10 % of Rayleigh's 1.56 ms (measured -0.5 %)."""
    (period,) = V.oscillating_drop(7.5, 2e-3, box=1e-3, **{"domain.h_factor": 1.5})
    _assert(period)


def test_fast_twin_mode4_period():
    """Fast twin of test_mode4_oscillation_period_default_h: mode 4 of the square drop's
    R = 0.3385 mm at R/dx = 8.5 over 1.2 ms (two periods): within 10 % of Rayleigh's
    0.592 ms (measured +8.4 %; +0.6 % at R/dx = 17)."""
    (period,) = V.oscillating_drop(8.4625, 1.2e-3, 3.385e-4, mode=4, box=1e-3)
    _assert(period)


def test_fast_twin_square_drop_rounds():
    """Fast twin of test_square_drop_rounds: the square drop at dx = 0.08 mm to 2 ms: max/min
    interface radius <= 1.1 (measured 1.070), area within 2 % (0.08 %), no gas deeper than h
    inside (0)."""
    for c in V.square_drop("hyperbolic", 2e-3, dx=8e-5)[:3]:
        _assert(c)


def test_fast_twin_square_drop_quintic_rounds():
    """Fast twin of test_square_drop_quintic_rounds: the quintic spline at dx = 0.08 mm to
    2 ms: area within 2 % (measured 0.16 %), no gas inside (0), and rounding: max/min below
    1.2 from the square's 1.41 (measured 1.130; 1.028 at the paper's dx by 5 ms)."""
    shape, area, gas = V.square_drop("quintic", 2e-3, dx=8e-5)[:3]
    _assert(area)
    _assert(gas)
    assert shape.measured < 1.2, shape.measured


@pytest.mark.slow
def test_mode2_oscillation_period():
    """R/dx = 15 with h = 1.5 dx: period within 10 % of the 2D Rayleigh value (1.56 ms).
    Measured over 2.5 ms: -3.1 %."""
    (period,) = V.oscillating_drop(15, 2.5e-3, **{"domain.h_factor": 1.5})
    _assert(period)


@pytest.mark.slow
def test_mode4_oscillation_period_default_h():
    """Mode 4 at the default h = 1.3 dx, R = 0.3385 mm (the square drop's) at R/dx = 17:
    period within 2 % of the 2D Rayleigh value 0.592 ms over 1.5 ms (measured +0.6 %;
    +9 % at R/dx = 8.5). Unlike mode 2, it converges with R/dx at this h."""
    (period,) = V.oscillating_drop(16.925, 1.5e-3, 3.385e-4, mode=4)
    _assert(period)
    assert abs(period.error) < 0.02, period.error


@pytest.mark.slow
def test_mode2_period_deficit_at_the_default_h_is_the_lattices():
    """The known deficit, kept by decision: with the default h = 1.3 dx on the default
    square lattice the period is short by a margin that does not shrink with R/dx
    (-10.7 / -10.5 / -10.0 % at R/dx = 10 / 15 / 20 over 3.2 ms; -12 % over 2.5 ms at 15),
    outside the issue's 10 %. It is the elasticity of the square particle lattice under the
    pressure (tests/test_lattice.py): at R/dx = 10 over 3 ms the period sits within 2 points
    of the liquid lattice's prediction (measured -10.8 %, predicted -10.7 %). On the
    hexagonal lattice the same drop is -4.3 % at R/dx = 15 (5 ms, the report), and with the
    corrected pair gradient (numerics.gradient_correction, tests/test_gradient_correction.py)
    -2.0 %."""
    from evapsph.theory.lattice import predicted_mode2_error
    from evapsph.config import load_config

    (period,) = V.oscillating_drop(10, 3e-3)
    measured = period.measured / period.reference - 1
    predicted = predicted_mode2_error(load_config("oscillating-droplet"), 3e-4)
    assert measured == pytest.approx(predicted, abs=0.02), (measured, predicted)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the mode-2 deficit at the default h = 1.3 dx (-10.8 % at R/dx = 10, the square "
                                       "lattice's elasticity) is accepted and documented (docs/verification.md)")
def test_mode2_period_within_ten_percent_at_the_default_h():
    """The issue's 10 % at the default h: not met (measured -10.8 %, R/dx = 10, 3 ms). Were the
    scheme to meet it, this strict xfail flips and docs/verification.md's deficit goes."""
    (period,) = V.oscillating_drop(10, 3e-3)
    _assert(period)


@pytest.mark.slow
def test_square_drop_rounds():
    """Paper resolution, 5 ms: round (max/min interface radius <= 1.1), area within 2 %,
    no gas deeper than h inside the liquid at any output time. Measured: 1.030, 0.05 %, 0.
    (The outermost-particle measure read 1.114 on the previous build; it scatters by dx/R,
    1.095-1.148 on a lattice-cut circle of this size. Linear theory: the mode-4
    oscillation, period 0.59 ms, decays in R^2/(24 nu) = 4.8 ms.)"""
    for c in V.square_drop("hyperbolic", 5e-3)[:3]:
        _assert(c)


@pytest.mark.slow
def test_square_drop_quintic_rounds():
    """Fig. 4, the quintic spline at its case's h = 1.0 dx: measured 1.028 at 5 ms, area
    0.05 %, deepest gas 0.14 h (0.17 h by the radial measure; at h = 1.3 dx a liquid particle
    stood 4 h out of the surface)."""
    for c in V.square_drop("quintic", 5e-3)[:3]:
        _assert(c)


@pytest.fixture(scope="module")
def ringing():
    """The water coalescence over 20 ms (the merged drop's mode 2 and its decay), shared by
    the merged_drop group."""
    return V.merged_drop_ringing(2e-2)


@pytest.mark.slow
@pytest.mark.xdist_group("merged_drop")
def test_merged_drop_keeps_area_and_phases(ringing):
    """Fig. 5 over 20 ms: area within 2 %, no gas deeper than h inside the liquid at any
    output time (measured 0.47 %, 0.11 h)."""
    for c in ringing[:2]:
        _assert(c)


@pytest.mark.slow
@pytest.mark.xdist_group("merged_drop")
def test_merged_drop_rings_at_rayleighs_period(ringing):
    """The merged drop (R_m = sqrt(2) 0.3 mm) rings in mode 2, as water's must (decay time
    R_m^2 / (4 nu) = 45 ms; it cannot be round at 5 ms, where the paper says "round after a
    slight oscillation"): the fitted period within 10 % of Rayleigh's 2.63 ms (measured
    2.79 ms, +6.3 %: the amplitude's lengthening outweighs the lattice's -12 %)."""
    c = ringing[2]
    _assert(c)
    assert c.details["roundness_at_5ms"] > 1.1  # still ringing at 5 ms, as the theory says


@pytest.mark.slow
@NOT_MET
@pytest.mark.xdist_group("merged_drop")
def test_merged_drop_decays_at_lambs_rate(ringing):
    """The ringing's decay rate against Lamb's 2 n (n - 1) nu / R_m^2 = 22.2 1/s, within
    20 % (the bound of the oscillating-drop decay check): measured 62.9 1/s (2.8 x) with the
    default viscous term, 81.8 1/s with `viscosity = "full"`. The scheme's own damping of a
    mode-2 drop (about 100 1/s at R/dx = 15, docs/verification.md) dominates water's."""
    _assert(ringing[3])


@pytest.mark.slow
def test_viscous_coalescence_rounds():
    """The same case with mu_l = 0.1 Pa s (mode-2 decay time 0.45 ms): round at 5 ms,
    area within 2 %, no gas deeper than h; measured 1.047, 0.23 %, 0.055 h."""
    for c in V.coalescence(5e-3, mu=V.VISCOUS_MU)[:3]:
        _assert(c)


def test_fast_twin_coalescence_keeps_area_and_phases():
    """Fast twin of test_merged_drop_keeps_area_and_phases and test_merged_drop_rings_at_rayleighs_period:
    the two water drops at dx = 0.08 mm to 2 ms merge with the area within 2 % (measured
    0.56 %) and no gas inside (0), and the merged drop is far from round (max/min 1.64,
    above 1.1: it rings, as water's must; its period needs the slow run's 20 ms)."""
    shape, area, gas = V.coalescence(2e-3, dx=8e-5)[:3]
    _assert(area)
    _assert(gas)
    assert shape.measured > 1.1, shape.measured


def test_fast_twin_viscous_coalescence_rounds():
    """Fast twin of test_viscous_coalescence_rounds: mu_l = 0.1 Pa s at dx = 0.08 mm, round by
    2 ms (max/min 1.037), area within 2 % (0.18 %), no gas inside (0)."""
    for c in V.coalescence(2e-3, dx=8e-5, mu=V.VISCOUS_MU)[:3]:
        _assert(c)


def test_rayleigh_period_formula():
    """Rayleigh (docs/theory.md): T_2 = 1.56 ms, T_3 = 0.78 ms for R = 0.3 mm."""
    assert abs(V.rayleigh_period(2, 0.0728, 1000, 1.2, 3e-4) - 1.56e-3) < 0.01e-3
    assert abs(V.rayleigh_period(3, 0.0728, 1000, 1.2, 3e-4) - 0.78e-3) < 0.01e-3


def test_damped_sine_fit_recovers_period_decay_and_offset():
    """A decaying (and a growing) sine with an offset over 3.3 periods: the fit gives the
    period to 1e-4, the rate to 1 % and the offset; the crossings less the record's mean are
    biased by the decay (the flaw the report's figures carry at the 1-point level)."""
    import numpy as np
    t = np.linspace(0, 5e-3, 400)
    T = 1.5e-3
    for lam in (150.0, -80.0):
        s = 0.02 + np.exp(-lam * t) * np.sin(2 * np.pi * t / T)
        fit = V.damped_sine_fit(t, s)
        assert abs(fit["period"] / T - 1) < 1e-4
        assert fit["decay_rate"] == pytest.approx(lam, rel=0.01)
        assert fit["offset"] == pytest.approx(0.02, abs=1e-4)
    s = np.exp(-150.0 * t) * np.sin(2 * np.pi * t / T)
    assert abs(V.oscillation_period(t, s) / T - 1) > 2e-3  # measured 0.30 %


def test_period_from_zero_crossings():
    import numpy as np
    t = np.linspace(0, 5.2e-3, 800)  # four whole periods
    assert abs(V.oscillation_period(t, 0.3 + np.cos(2 * np.pi * t / 1.3e-3)) / 1.3e-3 - 1) < 1e-3


@pytest.mark.slow
def test_static_drop_unlimited_capillary_cross_pressure():
    """cross_phase_pressure = "capillary" (the shift without the lower limit): R/dx = 15,
    2 ms, Laplace jump within 5 % and spurious speed below 0.05 (measured +3.8 %, 0.019)."""
    jump, speed = V.static_drop(15, 2e-3, **{"numerics.cross_phase_pressure": '"capillary"'})
    _assert(jump)
    _assert(speed)


def _drop_at_rest_with_uniform_curvature(**over):
    """A lattice drop R = 0.3 mm (R/dx = 15) at rest: liquid at p_g + sigma/R, gas at p_g,
    equal particle volumes, and the curvature of every band particle set to 1/R."""
    import numpy as np

    from evapsph.config import load_config
    from evapsph.engine.geometry import build_particles
    from evapsph.engine.solver import Simulation

    R, dx = 3e-4, 2e-5
    sets = [f"{k}={v}" for k, v in over.items()]
    cfg = load_config("static-droplet", sets)
    p, layout = build_particles(cfg)
    fluid = p.phase != 2
    p.rho[fluid] = np.where(p.phase[fluid] == 1, cfg.liquid.rho, cfg.gas.rho)
    p.m[fluid] = p.rho[fluid] * dx * dx
    p.p[fluid] = cfg.numerics.p_ref + np.where(p.phase[fluid] == 1, cfg.liquid.sigma / R, 0.0)
    sim = Simulation(cfg, p, layout)
    sim.compute_rates()
    band = np.hypot(*sim.unit_normal.T) > 0
    sim.kappa[:] = np.where(band, 1.0 / R, 0.0)
    sim.compute_forces()
    s = sim.state
    force = s.m[:, None] * (sim.acc + sim.acc_st)
    csf = s.m[:, None] * sim.acc_st
    liquid = band & (s.phase == 1)
    gas = band & (s.phase == 0)
    scale = np.hypot(*csf[liquid].T).max()
    return (np.hypot(*force[liquid].T).max() / scale, np.hypot(*force[gas].T).max() / scale)


def test_balanced_pair_pressure_and_csf_cancel_particle_by_particle():
    """docs/theory.md: with a uniform curvature the balanced pair pressure and the
    raw-colour CSF cancel on every band particle, liquid and gas: the residual is the
    rho_g/rho_l = 0.12 % of the density-scaled CSF (measured 0.12 % of the largest CSF
    force), while the paper's reading leaves 36 % (liquid) and 65 % (gas) of it."""
    liquid, gas = _drop_at_rest_with_uniform_curvature()
    assert liquid < 3e-3 and gas < 3e-3, (liquid, gas)
    liquid_p, gas_p = _drop_at_rest_with_uniform_curvature(**{"numerics.cross_phase_pressure": '"plain"',
                                                              "numerics.csf_gradient": '"smoothed"'})
    assert liquid_p > 0.1 and gas_p > 0.1, (liquid_p, gas_p)


def test_a_known_deficit_reads_expected_and_still_counts_as_not_passed():
    from evapsph.verification.checks import Check

    assert Check("a", 1.05, 1.0, 0.1).result == "pass"
    assert Check("b", 1.5, 1.0, 0.1).result == "**FAIL**"
    known = Check("c", 1.5, 1.0, 0.1, expected="the lattice's modulus (docs/verification.md)")
    assert not known.passed and known.result == "expected: the lattice's modulus (docs/verification.md)"
    assert Check("d", 1.58, 1.0, 1.1, kind="min").passed and not Check("e", 1.05, 1.0, 1.1, kind="min").passed


def test_validate_reports_each_group_as_it_runs():
    from evapsph.verification.checks import Check
    from evapsph.verification.report import run_groups

    lines = []
    done = run_groups([("one", lambda: [Check("x", 1.0, 1.0, 0.1)]), ("two", lambda: [])], lines.append)
    assert [t for t, _ in done] == ["one", "two"]
    assert lines[0] == "[1/2] one ..." and lines[1].startswith("[1/2] one: 1/1 pass;") and "left" in lines[1]
    assert lines[3].startswith("[2/2] two: 0/0 pass;")


def test_validate_resume_takes_a_stored_group_only_under_the_same_code_and_quick(tmp_path):
    from evapsph.verification.checks import Check
    from evapsph.verification.report import GroupStore, run_groups

    ran = []

    def group(name, value):
        return (name, lambda: ran.append(name) or [Check(name, value, 1.0, 0.1)])

    run_groups([group("Static drop", 1.0), group("Frozen drops near boiling", 1.5)], None,
               GroupStore(tmp_path, quick=False, fresh=True))
    assert ran == ["Static drop", "Frozen drops near boiling"]
    ran.clear()
    store = GroupStore(tmp_path, quick=False)
    lines = []
    done = run_groups([group("Static drop", 9.0), group("Frozen drops near boiling", 9.0), group("New", 1.0)],
                      lines.append, store)
    assert ran == ["New"] and store.reused == 2
    assert [c.measured for _, cs in done for c in cs] == [1.0, 1.5, 1.0]  # the stored, not the new thunks'
    assert "stored by an earlier sitting" in lines[0]
    ran.clear()
    run_groups([group("Static drop", 2.0)], None, GroupStore(tmp_path, quick=True))  # other --quick: runs
    other = GroupStore(tmp_path, quick=False)
    other.digest = "another source"
    run_groups([group("Static drop", 2.0)], None, other)  # other code: runs
    fresh = GroupStore(tmp_path, quick=False, fresh=True)
    run_groups([group("Static drop", 3.0)], None, fresh)  # a fresh sitting runs and replaces it
    assert ran == ["Static drop"] * 3 and fresh.reused == 0
    assert GroupStore(tmp_path, quick=False).get("Static drop")[0].measured == 3.0
    (tmp_path / "new.pkl").write_bytes(b"cut sh")  # a file a killed sitting left half-written
    assert GroupStore(tmp_path, quick=False).get("New") is None
