"""RKL2 super-steps of the sub-cycled transport (engine/supersteps.py)."""
import numpy as np
import pytest

from evapsph.config import load_config
from evapsph.engine.solver import Simulation
from evapsph.engine.state import LIQUID
from evapsph.engine.supersteps import rkl1_span, rkl1_stages, rkl1_weights, rkl2_span, rkl2_stages, rkl2_weights


def _amplification(W, z):
    """R_s(z) of the stages for dY/dt = lambda Y, z = lambda tau: R_j = 1 + z sum_k W[j, k] R_k."""
    R = [np.ones_like(z)]
    for j in range(1, W.shape[0]):
        R.append(1.0 + z * sum(W[j, k] * R[k] for k in range(j)))
    return R[-1]


@pytest.mark.parametrize("s", [2, 3, 5, 7, 12])
def test_rkl2_is_second_order_and_stable_over_its_span(s):
    W = rkl2_weights(s)
    assert W[s].sum() == pytest.approx(1.0, abs=1e-14)  # consistent
    for z in (-1e-2, -2e-2):  # second order: the error of R_s against exp(z) falls as z^3
        err = abs(_amplification(W, np.array(z)) - np.exp(z))
        assert err < abs(z) ** 3, (s, z, err)
    # stable wherever forward Euler over (s^2 + s - 2)/4 of its own steps would be: z in [-2 span, 0]
    z = np.linspace(-2.0 * rkl2_span(s), 0.0, 4001)
    assert np.abs(_amplification(W, z)).max() <= 1.0 + 1e-12
    # and the test can fail: 25 % past the span it is not
    z = np.linspace(-2.5 * rkl2_span(s), 0.0, 4001)
    assert np.abs(_amplification(W, z)).max() > 1.0


@pytest.mark.parametrize("s", [2, 3, 5, 8])
def test_rkl1_is_first_order_and_stable_over_its_span(s):
    W = rkl1_weights(s)
    assert W[s].sum() == pytest.approx(1.0, abs=1e-14)
    for z in (-1e-2, -2e-2):  # first order: the error falls as z^2, not z^3
        err = abs(_amplification(W, np.array(z)) - np.exp(z))
        assert 0.1 * z * z < err < z * z, (s, z, err)
    z = np.linspace(-2.0 * rkl1_span(s), 0.0, 4001)
    assert np.abs(_amplification(W, z)).max() <= 1.0 + 1e-12
    z = np.linspace(-2.5 * rkl1_span(s), 0.0, 4001)
    assert np.abs(_amplification(W, z)).max() > 1.0


@pytest.mark.parametrize("need", [1.0, 2.0, 4.4, 6.0, 12.0, 100.0])
def test_the_fewest_stages_that_span_the_step(need):
    s = rkl2_stages(need)
    assert rkl2_span(s) >= need and (s == 2 or rkl2_span(s - 1) < need)
    s = rkl1_stages(need)
    assert rkl1_span(s) >= need and (s == 2 or rkl1_span(s - 1) < need)


def test_rkl2_diffuses_a_sine_at_second_order():
    """1D heat equation with periodic ends, one super-step of 7 stages over 12 explicit
    steps: the mode's decay matches exp(-k^2 t) to second order (halving tau quarters the
    error), while forward Euler's error only halves."""
    N = 64
    x = np.arange(N) / N
    u0 = np.sin(2 * np.pi * x)

    def L(u):
        return (np.roll(u, 1) - 2 * u + np.roll(u, -1)) * N * N

    lam = -4 * N * N * np.sin(np.pi / N) ** 2  # the discrete operator's eigenvalue for this mode
    def rkl2(tau, s):
        W = rkl2_weights(s)
        Ls = []
        for j in range(s):
            Ls.append(L(u0 + tau * sum(W[j, k] * Ls[k] for k in range(j))))
        return u0 + tau * sum(W[s, k] * Ls[k] for k in range(s))

    dt_e = 0.5 / (N * N)  # forward Euler's limit on this grid
    errs = []
    for tau in (0.4 * 12 * dt_e, 0.2 * 12 * dt_e):
        errs.append(np.abs(rkl2(tau, 7) - np.exp(lam * tau) * u0).max())
    assert errs[1] < errs[0] / 3.5, errs
    # over the whole span, where 12 Euler sub-steps would be needed, it stays bounded
    assert np.abs(rkl2(12 * dt_e, 7)).max() <= 1.0


def _drop(stepping, *sets):
    """K = 300 from the start. The gas holds Y = 0.2 to begin with: against dry gas the
    start's vapour burst, times K, threw the corner gas particle out of the box at 36 ms
    (unnoticed before the step's check came in; the budgets held)."""
    return Simulation(load_config("single-evaporation", [
        "domain.dx=8e-5", "evaporation.acceleration=300", "evaporation.acceleration_ramp=0", "gas.Y0=0.2",
        f"evaporation.transport_stepping={stepping}", *sets]))


def test_the_superstep_takes_fewer_passes_keeps_every_budget_and_matches_the_substeps():
    """K = 300 at dx = 0.08 mm: K dt is ~9 explicit steps; RKL2 takes 6 passes where the
    Euler sub-cycling takes 9. Mass, vapour, energy and momentum budgets to 1e-12 with
    merging and splitting (made early by merging below 0.98 m_ref), and at 60 ms
    the two schemes agree on the liquid's mass and mean T far inside what the clock's
    equivalence bound allows (docs/user-guide.md): measured 0.092 % of the evaporated mass
    and 0.0014 K (tolerances 1 % and 0.02 K, a tenth of the clock's 0.2 K)."""
    a, b = _drop("euler", "evaporation.merge_ratio=0.98"), _drop("rkl2", "evaporation.merge_ratio=0.98")
    for sim in (a, b):
        for _ in range(50):
            sim.step()
    need = b.dt / b.dt_transport  # K dt over the explicit limit (dt is transport time)
    assert need > 8 and b.substeps == rkl2_stages(need) < a.substeps == int(np.ceil(need))
    for sim in (a, b):
        sim.advance(0.06)
    assert a.t == b.t == 0.06 and b.step_count > 150
    la, lb = (s.state.phase == LIQUID for s in (a, b))
    ma, mb = a.state.m[la].sum(), b.state.m[lb].sum()
    m0 = a.liquid_mass0
    assert (m0 - ma) / m0 > 1e-3  # it did evaporate
    assert abs(ma - mb) / (m0 - ma) < 1e-2
    assert abs(a.state.T[la].mean() - b.state.T[lb].mean()) < 0.02
    while b.merges < 3:
        b.step()
        assert b.step_count < 5000
    assert abs(b.mass_error()) < 1e-12
    assert abs(b.vapour_error()) < 1e-12
    assert abs(b.energy_total() / b.energy0 - 1) < 1e-12
    assert np.hypot(*b.momentum_error()) < 1e-12 * (b.state.m * np.abs(b.state.v).sum(1)).sum()


def test_rkl2_is_bit_identical_to_euler_where_it_would_not_save_a_pass():
    """Below 4 explicit steps a flow step the super-step would take as many passes: the
    sub-steps are kept, so both settings give the same arrays."""
    sets = ["evaporation.acceleration=60"]
    a, b = _drop("euler", *sets), _drop("rkl2", *sets)
    for _ in range(40):
        a.step()
        b.step()
    assert 1 < a.substeps < 4
    for k in ("T", "Y", "m", "x", "v"):
        np.testing.assert_array_equal(getattr(a.state, k), getattr(b.state, k), err_msg=k)


def test_rkl1_takes_fewer_passes_still_and_keeps_every_budget():
    """The same drop with RKL1: ~9 explicit limits a step in 4 passes (RKL2: 6, Euler: 9),
    the budgets to 1e-12, and the liquid within the same bounds of the Euler sub-steps at
    60 ms as RKL2 (1 % of the evaporated mass, 0.02 K; measured 2.7e-4 % and 1.9e-5 K, closer
    than RKL2's 0.092 % and 0.0014 K: both first order, like the sub-steps)."""
    a, c = _drop("euler"), _drop("rkl1")
    for sim in (a, c):
        for _ in range(50):
            sim.step()
    need = c.dt / c.dt_transport
    assert c.substeps == rkl1_stages(need) < rkl2_stages(need) < a.substeps
    for sim in (a, c):
        sim.advance(0.06)
    la, lc = (s.state.phase == LIQUID for s in (a, c))
    m0 = a.liquid_mass0
    ma, mc = a.state.m[la].sum(), c.state.m[lc].sum()
    assert abs(ma - mc) / (m0 - ma) < 1e-2
    assert abs(a.state.T[la].mean() - c.state.T[lc].mean()) < 0.02
    assert abs(c.mass_error()) < 1e-12 and abs(c.vapour_error()) < 1e-12
    assert abs(c.energy_total() / c.energy0 - 1) < 1e-12


def test_the_run_log_says_how_the_transport_is_stepped(tmp_path):
    import evapsph

    sets = ["domain.dx=8e-5", "evaporation.acceleration=300", "output.figures=false", "output.vtk=false",
            "run.max_steps=2"]
    for stepping, words in (("rkl2", "RKL2 super-steps of 6 passes"), ("euler", "9 Euler sub-steps")):
        evapsph.run("single-evaporation", tmp_path / stepping,
                    overrides=sets + [f"evaporation.transport_stepping={stepping}"])
        line = (tmp_path / stepping / "run.log").read_text()
        assert "8.85 limits a flow step" in line and words in line, line


def test_a_restored_superstepping_run_repeats_the_uninterrupted_one_bit_for_bit():
    """Snapshot after 30 RKL2 steps, restore into a fresh Simulation, 30 more: the same
    arrays as 60 steps straight (the super-step keeps no state between steps)."""
    a = _drop("rkl2")
    for _ in range(60):
        a.step()
    b = _drop("rkl2")
    for _ in range(30):
        b.step()
    snap = b.snapshot()
    c = _drop("rkl2")
    c.restore(snap)
    for _ in range(30):
        c.step()
    assert c.substeps == a.substeps > 1
    for k in ("x", "v", "rho", "m", "T", "Y", "M"):
        np.testing.assert_array_equal(getattr(c.state, k), getattr(a.state, k), err_msg=k)
    assert c.t == a.t and c.energy_total() == a.energy_total()
