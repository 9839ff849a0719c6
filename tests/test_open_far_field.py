"""The open far field (physics/open_far_field.py), the surface start-up (theory/start_up.py)
and the strong drop they carry through its life (verification.evaporation.strong_drop)."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.theory.sound_speeds import sound_speeds
from evapsph.theory.start_up import surface_ramp
from evapsph.analysis.transient_drop import transient_drop
from evapsph.physics.open_far_field import exchange_pair, leaving
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.verification import evaporation as ve

#: the strong drop at R/dx = 5 (dx = 0.04 mm): 1450 fluid particles, its far field closed
#: unless a test opens it (OPEN; open is the default)
COARSE = [*ve.STRONG_DROP, "domain.dx=4e-5", "domain.far_field_open=false"]
OPEN = "domain.far_field_open=true"


def test_the_exchange_gives_over_its_density_and_takes_under_it_the_same_on_both_sides():
    F = -3.7e19  # the Laplacian's pair factor is negative
    out = exchange_pair(2.6e-5 * 80.0, 4.1e-10, 4.0e-10, F, 1.07, 1.0)
    inn = exchange_pair(2.6e-5 * 80.0, 4.1e-10, 4.0e-10, F, 0.93, 1.0)
    assert out < 0.0 < inn and out == pytest.approx(-inn, rel=1e-12)
    assert exchange_pair(1.0, 4.1e-10, 4.0e-10, F, 1.0, 1.0) == 0.0


def test_only_gas_past_half_a_spacing_beyond_the_far_field_leaves():
    x = np.array([[1.0e-3 + r, 1.0e-3] for r in (4.0e-4, 4.09e-4, 4.11e-4, 4.2e-4)])
    phase = np.array([GAS, GAS, GAS, LIQUID])
    assert leaving(x, phase, (1.0e-3, 1.0e-3), 4.0e-4, 2.0e-5).tolist() == [False, False, True, False]


def _run(sets, t_end):
    """The coarse strong drop advanced to t_end (the step's own checks only: the density
    check of a run's output times is ``check()``)."""
    sim = evapsph.Simulation(evapsph.load_config("single-evaporation", COARSE + sets))
    sim.advance(t_end)
    return sim


@pytest.fixture(scope="module")
def open_run():
    return _run([OPEN], 6e-5)


def test_the_budgets_hold_through_the_outlet_the_exchange_and_the_refinement(open_run):
    sim = open_run
    assert sim.outlet > 50 and sim.refinements > 10  # all three mechanisms acted
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    s = sim.state
    scale = float(np.abs(s.m[s.phase != BOUNDARY, None] * s.v[s.phase != BOUNDARY]).sum())
    assert np.abs(sim.momentum_error()).max() < 1e-12 * scale


def test_the_open_far_field_keeps_the_gas_at_its_density_where_the_closed_one_compresses_it(open_run):
    """At 60 us a closed far field whose walls take the fluid's pressure holds the gas that the
    vapour displaced: 42 % over its reference density (measured); the open one lets it out:
    4.9 %. With the default walls at p_r the closed far field lets a gas particle through
    and out of the domain (53 us)."""
    with pytest.raises(evapsph.SimulationUnstable, match="left the domain"):
        _run([], 6e-5)
    closed = _run(['numerics.wall_pressure="fluid"'], 6e-5)

    def excess(sim):
        s = sim.state
        return float(np.abs(s.rho[s.phase == GAS] / sim.props.rho_ref[GAS] - 1.0).max())

    assert excess(open_run) < 0.1 and excess(closed) > 0.3


def test_a_restored_open_far_field_run_continues_bit_for_bit():
    """The checkpoint's snapshot holds what the open far field adds (its tallies and the
    changed particle count): restored, the run goes on as the one that never stopped."""
    cfg = evapsph.load_config("single-evaporation", COARSE + [OPEN])
    a = evapsph.Simulation(cfg)
    a.advance(3e-5)
    snap = a.snapshot()
    a.advance(4e-5)
    b = evapsph.Simulation(cfg)
    b.restore(snap)
    b.advance(4e-5)
    assert a.outlet > 0 and a.state.n != evapsph.Simulation(cfg).state.n
    for k in ("x", "v", "rho", "m", "T", "Y", "M", "phase"):
        assert np.array_equal(getattr(a.state, k), getattr(b.state, k)), k
    assert (a.absorbed_mass, a.absorbed_vapour, a.outlet) == (b.absorbed_mass, b.absorbed_vapour, b.outlet)


# --- the surface start-up --------------------------------------------------------------------
def test_no_built_in_case_starts_its_surface_up():
    """The paper's drops fill their first gas layer by diffusion slower than Mach 0.1 needs."""
    for name in evapsph.builtin_cases():
        assert surface_ramp(evapsph.load_config(name)).time == 0.0, name


def test_the_strong_drop_starts_up_over_the_time_its_first_layer_needs_at_mach_0_1():
    cfg = evapsph.load_config("single-evaporation", list(ve.STRONG_DROP))
    Y_s = float(evapsph.Simulation(cfg).saturation(cfg.liquid.T0))
    delta = 2e-5 * Y_s / (1 - Y_s)
    ramp = surface_ramp(cfg)
    assert ramp.time == pytest.approx(delta / (0.1 * sound_speeds(cfg).gas), rel=1e-12)
    assert ramp.time == pytest.approx(5.0e-6, rel=0.01)
    # a clock at full K from t = 0 runs the fill K times faster: the paper's drop then starts up
    paper = evapsph.load_config("single-evaporation", ["evaporation.acceleration_ramp=0"])
    assert surface_ramp(paper).time > 0.0 == surface_ramp(evapsph.load_config("single-evaporation")).time


def test_the_particles_and_the_reference_ramp_the_surface_alike():
    """Half way through the start-up both hold Y_0 + (Y_s - Y_0) / 2 at the surface."""
    cfg = evapsph.load_config("single-evaporation", COARSE)
    sim = evapsph.Simulation(cfg)
    t_r = sim.surface_ramp
    Y_s = float(sim.saturation(cfg.liquid.T0))
    while sim.t < 0.5 * t_r:
        sim.step()
    sim.compute_transfer()
    liq = sim.state.Y[sim.state.phase == LIQUID]
    assert np.allclose(liq, Y_s * sim.t / t_r, rtol=1e-12)
    ref = transient_drop(cfg, t_end=t_r, times=np.array([0.0, 0.5 * t_r, t_r]))
    assert ref["interface_Y_mean"][1] == pytest.approx(0.5 * Y_s, rel=1e-9)
    assert ref["interface_Y_mean"][2] == pytest.approx(Y_s, rel=1e-9)


def test_the_start_up_is_what_carries_the_strong_drop_past_its_first_microsecond():
    """In the closed far field the strong drop started at once (surface_ramp = 0) stops in its
    first microsecond; started up, it runs on (to 53 us, above). In the open far field it
    survives the start without the ramp, but at R/dx = 5 it then stops at 119 us (a liquid
    particle 117 % over its density) where the started-up run reaches its end (below)."""
    with pytest.raises(evapsph.SimulationUnstable, match="over 50 % off its reference"):
        _run(["evaporation.surface_ramp=0"], 1e-6).check()
    _run([], 1e-6).check()


def test_fast_twin_the_strong_drop_against_its_reference():
    """Fast twin of the validate group "Strong evaporation against the 1D reference": at R/dx =
    5 the strong drop runs, with the default open far field and p_r, to where its reference
    reaches d^2/d0^2 = 0.1 (131 us) without a stop, budgets at round-off. Measured: 0.122 of
    d0^2 behind the reference at the end, a gas particle 9.3 % over its density; with
    ``p_ref = "auto"`` 0.028 and 25 %, the compression of docs/model.md. Both rows are
    marked expected (the issue's bound is 0.02 at R/dx = 10); the bounds here are the
    measurements', so a regression shows."""
    c, density = ve.strong_drop_checks(5.0)
    assert abs(c.details["mass_budget"]) < 1e-12 and abs(c.details["vapour_budget"]) < 1e-12
    assert c.details["d2_end"] < 0.25
    assert 0.0 < c.details["signed"] and c.measured < 0.13
    assert not c.passed and c.expected
    assert 0.05 < density.measured < 0.12 and not density.passed and density.expected
    auto, compressed = ve.strong_drop_checks(5.0, ['numerics.p_ref="auto"'])
    assert auto.measured < 0.035 and 0.2 < compressed.measured < 0.3


def _unfiltered_drift(name, sets, t):
    """The gas's relative departure from what the Shepard filter would give it, 19 steps
    after a filter (the default interval's longest stretch), from time t on: (median, max)."""
    sim = evapsph.Simulation(evapsph.load_config(name, sets))
    sim.advance(t)
    while sim.step_count % 20:
        sim.step()
    for _ in range(19):
        sim.step()
    sim.refresh_neighbours()
    s = sim.state
    filtered = sim.shepard_density(np.empty_like(s.rho))
    gas = s.phase == GAS
    rel = np.abs(filtered[gas] / s.rho[gas] - 1.0)
    return float(np.median(rel)), float(rel.max())


def test_between_filters_the_strong_drops_gas_drifts_from_its_filtered_density():
    """What the Shepard interval acts on: 19 steps after a filter the strong drop's gas
    (R/dx = 5, 40 us) stands a median 0.086 % and at most 0.61 % off its filtered density,
    the paper's drop's (10 ms) 0.0064 % and 0.22 % (measured)."""
    strong = _unfiltered_drift("single-evaporation", COARSE[:-1] + [OPEN], 4e-5)
    paper = _unfiltered_drift("single-evaporation", [], 0.01)
    assert strong[0] > 5.0 * paper[0]
    assert strong[1] > 2.0 * paper[1] and strong[1] > 0.004


def test_the_shepard_filter_every_step_holds_the_strong_drops_gas_and_carries_its_sphere():
    """The Shepard interval (``numerics.shepard_every``, docs/model.md "Strong evaporation"):
    between filters the gas's continuity density departs from its filtered value (the test
    above). Filtered every step, the strong drop at R/dx = 5 is 0.056 behind its reference
    (0.122 every 20 steps) and its gas at most 2.7 % over its density (9.3 %), measured; the
    sphere of the same cell (ratio 10, Y_s = 0.667, R/dx = 5, its auto sound speeds 110 and
    150 m/s) runs to its reference's d^2/d0^2 = 0.1 (64 us), 0.143 behind, where every 20
    steps it stops unstable (a liquid particle 59 % under its density at 9.6 us; with the
    capillary speed's 61 m/s for the liquid, a ring out of the box at 46 us)."""
    c, density = ve.strong_drop_checks(5.0, ["numerics.shepard_every=1"])
    assert abs(c.details["mass_budget"]) < 1e-12 and abs(c.details["vapour_budget"]) < 1e-12
    assert 0.0 < c.details["signed"] and c.measured < 0.065
    assert density.measured < 0.035
    sphere = ve.strong_drop(5.0, overrides=ve.strong_cell("axisymmetric") + ["numerics.shepard_every=1"])
    assert abs(sphere.details["mass_budget"]) < 1e-12 and abs(sphere.details["vapour_budget"]) < 1e-12
    assert 0.0 < sphere.details["signed"] < 0.2
    with pytest.raises(evapsph.SimulationUnstable, match="density of particle"):
        ve.strong_drop(5.0, overrides=ve.strong_cell("axisymmetric"))


def test_the_background_pressure_keeps_the_gas_on_the_receding_surface():
    """The mechanism behind the auto p_r: an evaporating liquid particle keeps its place and
    gives up volume, and only the volume-weighted pressure imbalance, proportional to p_r,
    pushes the gas into that room. Without it (p_r = 0) a gap opens and the strong drop
    nearly stops evaporating. At R/dx = 5 and 40 us, d^2/d0^2 (measured): p_r = 0: 0.729,
    0.138 behind the reference's 0.591; the auto 2000 Pa: 0.596, 0.005 behind."""
    cfg = evapsph.load_config("single-evaporation", COARSE)
    ref = transient_drop(cfg, t_end=4e-5, times=np.array([0.0, 4e-5]))
    ref_d2 = ref["d2"][-1] / ref["d2"][0]
    behind = {}
    for p_ref in ("0", '"auto"'):
        sim = _run([OPEN, f"numerics.p_ref={p_ref}"], 4e-5)
        behind[p_ref] = float(sim.state.m[sim.state.phase == LIQUID].sum()) / sim.liquid_mass0 - ref_d2
    assert 0.0 < behind['"auto"'] < 0.015
    assert behind["0"] > 0.12


def test_the_open_far_field_of_a_sphere_keeps_its_budgets():
    """Axisymmetric: the matched sphere (particles to 4 R) with its far field open, 10 ms:
    mass and vapour to round-off, axial momentum to round-off (the radial one is not
    conserved in the ring form, open or closed), and the outlet took rings."""
    cfg = evapsph.load_config("single-evaporation-axisymmetric-matched",
                              [OPEN, "evaporation.acceleration_ramp=0.002"])
    sim = evapsph.Simulation(cfg)
    sim.advance(0.01)
    sim.check()
    s = sim.state
    f = s.phase != BOUNDARY
    assert sim.outlet > 0
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    assert abs(sim.momentum_error()[1]) < 1e-12 * float(np.abs(s.m[f] * s.v[f, 1]).sum())


def test_the_strong_drop_runs_on_its_physical_properties_alone():
    """The issue's new user: physical properties, a far field and K = 1, every numerical key
    at its default (sound speeds "auto", the far field open): the run goes on where the
    closed far field stops (a gas particle through its walls at 53 us, R/dx = 5)."""
    cfg = evapsph.load_config("single-evaporation", [*ve.STRONG_DROP, "domain.dx=4e-5"])
    assert cfg.domain.far_field_open and cfg.numerics.sound_speed_gas == "auto" and cfg.numerics.p_ref == 150.0
    sim = evapsph.Simulation(cfg)
    sim.advance(6e-5)
    sim.check()
    s = sim.state
    assert float(np.abs(s.rho[s.phase == GAS] / cfg.gas.rho - 1.0).max()) < 0.1
    assert s.m[s.phase == LIQUID].sum() / sim.liquid_mass0 < 0.6
    closed = evapsph.Simulation(evapsph.load_config("single-evaporation", [*ve.STRONG_DROP, "domain.dx=4e-5",
                                                                         "domain.far_field_open=false"]))
    with pytest.raises(evapsph.SimulationUnstable, match="left the domain"):
        closed.advance(6e-5)
