"""How a run ends when something goes wrong: the check of every step, the bounds on the
particle count and the neighbour rows, and the "failed" status of an error nobody foresaw."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.cli import main
from evapsph.engine import solver as solver_mod
from evapsph.engine.neighbours import NeighbourList
from evapsph.io.output import read_checkpoint

FAST = ["domain.dx=8e-5", "output.figures=false", "output.vtk=false", "run.output_interval=2e-5",
        "run.checkpoint_interval=0"]


def _inject_at(monkeypatch, step, action):
    """Run ``action(sim)`` inside the drift of step ``step`` (after the kick, before the
    step's check, merging and refinement)."""
    real = solver_mod.Simulation._drift

    def drift(self, dt):
        real(self, dt)
        if self.step_count + 1 == step:
            action(self)

    monkeypatch.setattr(solver_mod.Simulation, "_drift", drift)


def test_an_unforeseen_error_ends_the_run_failed_and_keeps_what_it_wrote(tmp_path, monkeypatch):
    def boom(sim):
        raise ZeroDivisionError("injected")

    _inject_at(monkeypatch, 30, boom)
    out = tmp_path / "run"
    every_step = FAST[:-1] + ["run.checkpoint_interval=1e-9"]  # a checkpoint after every step
    with pytest.raises(evapsph.RunFailed, match=r"step 29 .*ZeroDivisionError: injected.*frames up to.*"
                                                r"the last checkpoint at t = "):
        evapsph.run("static-droplet", out, overrides=every_step, end_time=1e-3)
    data = evapsph.load(out)
    assert data.status == "failed" and data.n_frames >= 2
    status = (out / "status.txt").read_text()
    assert "ZeroDivisionError: injected" in status
    assert "Traceback" in (out / "run.log").read_text()  # the traceback is kept for the developer
    # the last checkpoint, of the step before, is kept: the run resumes from it
    snap, _ = read_checkpoint(out)
    assert snap["scalars"]["step_count"] == 29
    monkeypatch.undo()
    assert evapsph.run(None, out, resume=True, end_time=4e-4).status == "complete"


def test_the_cli_reports_a_failed_run_in_one_line_with_exit_3(tmp_path, monkeypatch, capsys):
    def boom(sim):
        raise KeyError("injected")

    _inject_at(monkeypatch, 5, boom)
    args = ["run", "static-droplet", "--out", str(tmp_path / "run"), "--end-time", "1e-3", "--quiet"]
    for s in FAST:
        args += ["--set", s]
    assert main(args) == 3
    err = capsys.readouterr().err.strip()
    assert err.startswith("evapsph: failed: step 4") and "KeyError" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("field, problem", [("T", "a non-finite value"), ("m", "a mass that is not positive")])
def test_a_bad_value_stops_the_run_in_the_step_it_appears(tmp_path, monkeypatch, field, problem):
    """A NaN (or a particle's mass gone to zero) injected in step 12 stops the run in step
    12, before the Shepard filter, merging or splitting could copy it; no frame, history row
    or checkpoint holds it."""
    cfg = ["evaporation.merge_split=true", "numerics.shepard_every=1"] + FAST

    def poison(sim):
        gas = np.flatnonzero(sim.state.phase == 0)
        getattr(sim.state, field)[gas[7]] = math.nan if field == "T" else 0.0

    calls = []
    real_merge = solver_mod.Simulation.merge_split
    monkeypatch.setattr(solver_mod.Simulation, "merge_split", lambda self: calls.append(self.step_count)
                        or real_merge(self))
    _inject_at(monkeypatch, 12, poison)
    out = tmp_path / "run"
    with pytest.raises(evapsph.SimulationUnstable, match=rf"step 12 .*gas particle \d+ has {problem}"):
        evapsph.run("single-evaporation", out, overrides=cfg, end_time=1e-3)
    assert max(calls) == 11  # merging never saw step 12's state
    data = evapsph.load(out)
    assert data.status == "unstable"
    for k in range(data.n_frames):
        f = data.frame(k)
        assert np.isfinite(f["T"]).all() and (f["m"][f["phase"] != 2] > 0).all()
    for column in ("t", "liquid_mass", "d2", "liquid_T_mean", "liquid_T_max", "mass_error"):
        assert np.isfinite(data.history[column]).all(), column
    if (out / "checkpoint.h5").exists():
        assert np.isfinite(read_checkpoint(out)[0]["state/T"]).all()


def test_a_checkpoint_of_a_bad_state_is_never_written(tmp_path, monkeypatch):
    """A signal that arrives when the state has gone bad (here a NaN put in after the step's
    check) ends the run unstable, and the last good checkpoint stays."""
    from evapsph.driver import runner

    out = tmp_path / "run"
    evapsph.run("static-droplet", out, overrides=FAST, end_time=1e-4)
    good = read_checkpoint(out)[0]["scalars"]["t"]

    def signalled(self):  # resumed, the state goes bad and a SIGTERM asks for a checkpoint
        self.sim.state.v[3, 0] = math.nan
        raise runner.Stop("SIGTERM")

    monkeypatch.setattr(runner._Loop, "run", signalled)
    with pytest.raises(evapsph.SimulationUnstable, match="SIGTERM received; no checkpoint written.*step 100 .*a non-finite value"):
        evapsph.run(None, out, resume=True, end_time=2e-4)
    assert evapsph.load(out).status == "unstable"
    snap, _ = read_checkpoint(out)
    assert snap["scalars"]["t"] == good and np.isfinite(snap["state/v"]).all()


def test_a_runaway_ring_refinement_stops_at_the_particle_bound(tmp_path, monkeypatch):
    """Ring refinement made to split every ring it may (split above an areal mass of 0.5,
    no crowding check) doubles the rings step after step; the run stops when the count
    would pass numerics.max_particle_growth times the initial one."""
    from evapsph.physics import ring_refinement

    real = ring_refinement.plan

    def runaway(fl, rows, rho_ref, area, split_above, merge_below, half, dmin2, axis):
        return real(fl, rows, rho_ref, area, 0.5, 0.0, half, 0.0, axis)

    monkeypatch.setattr(ring_refinement, "plan", runaway)
    cfg = evapsph.load_config("static-droplet-axisymmetric", ["domain.dx=8e-5", "numerics.max_particle_growth=2"])
    sim = evapsph.Simulation(cfg)
    n0 = sim.state.n
    with pytest.raises(evapsph.SimulationUnstable, match=rf"past {2 * n0} .*max_particle_growth = 2"):
        for _ in range(6):
            sim.step()
    assert n0 < sim.state.n <= 2 * n0


def test_neighbour_rows_are_bounded():
    """Particles crowded onto one spot stop the run instead of growing the pair list."""
    rng = np.random.default_rng(1)
    x = 1e-3 + 1e-7 * rng.random((2000, 2))
    nl = NeighbourList(np.zeros(2), np.full(2, 2e-3), 1.3e-4, 0, 5e-5, 1.0, 5e-5)
    with pytest.raises(evapsph.SimulationUnstable, match="neighbours within the list radius"):
        nl.rebuild(x)
    nl.rebuild(np.stack(np.meshgrid(np.arange(20) * 5e-5, np.arange(20) * 5e-5), -1).reshape(-1, 2))  # a lattice


def test_zero_mass_rings_are_no_merge_pair():
    """Two massless liquid rings side by side (a drop's last rings, evaporated away) used to
    raise ZeroDivisionError in the merge's mean radius."""
    from evapsph.engine.records import Fields, Rows
    from evapsph.physics.ring_refinement import plan

    x = np.array([[1e-5, 0.0], [1.4e-5, 0.0]])
    m = np.zeros(2)
    phase = np.ones(2, np.int8)
    start, end = np.array([0, 1]), np.array([1, 2])
    nbr = np.array([1, 0], np.int32)
    w = np.ones(2)
    rows = Rows(start, end, nbr, w, w)
    rho_ref = np.array([1.2, 1000.0, 1000.0])

    def fields():
        return Fields(x, np.zeros_like(x), np.ones(2), m, m, m, phase, m, m, m, x[:, 0].copy())

    splits, sites, merges = plan(fields(), rows, rho_ref, 2.5e-9, 1.8, 0.4, 2.5e-6, 1e-12, True)
    assert splits.size == 0 and merges.shape[0] == 0
    m[:] = 1e-3 * 1000.0 * 2.5e-9 * x[:, 0]  # light, but not massless: they merge
    assert plan(fields(), rows, rho_ref, 2.5e-9, 1.8, 0.4, 2.5e-6, 1e-12, True)[2].shape[0] == 1


def test_the_wet_bulb_is_found_far_below_200_K():
    """At a Lewis number of 0.015 (fast diffusion) the wet bulb of a volatile liquid lies far
    below the gas temperature; its root used to be sought only above 200 K (a traceback
    in every run's d^2 figure)."""
    from evapsph.theory import solutions as th

    def Y_s(T):  # Clausius-Clapeyron, h_v M / R_u = 1000 K, T_b = 400 K, M_v = M_a
        return min(math.exp(-1000.0 * (1.0 / T - 1.0 / 400.0)), 1.0)

    T_s, Ys = th.wet_bulb(344.24, 1000.0, 2.26e6, 0.015, Y_s)
    assert T_s < 200.0 and Ys == Y_s(T_s)
    residual = math.log1p(1000.0 * (344.24 - T_s) / 2.26e6) - math.log1p(th.spalding(Ys, 0.0)) / 0.015
    assert abs(residual) < 1e-9
    with pytest.raises(ValueError, match="saturated"):
        th.wet_bulb(344.24, 1000.0, 2.26e6, 0.015, Y_s, Y_inf=0.99)


def test_a_run_at_a_small_lewis_number_draws_its_figures(tmp_path):
    """The paper's drop with D = 2e-3 m^2/s (Le = 0.011): the run's figures are drawn."""
    data = evapsph.run("single-evaporation", tmp_path / "run", overrides=[
        "domain.dx=8e-5", "gas.D=2e-3", "evaporation.acceleration=1", "output.vtk=false"], max_steps=3)
    assert (tmp_path / "run" / "figures" / "d2.png").stat().st_size > 0 and data.status == "stopped"


def test_at_K_1_the_clock_warns_only_of_the_stefan_mach_number():
    """Without a clock (K = 1) there is nothing to lower: a drop that lives few capillary
    times is physics, and a Stefan flow too fast for the gas's sound speed names the sound
    speed that would do."""
    from evapsph.engine import clock

    fast = clock.assess(evapsph.load_config("single-evaporation", ["evaporation.acceleration=1", "gas.D=6e-3"]))
    assert fast.lifetime_ratio < clock.LIFETIME_BOUND and fast.stefan_mach > clock.MACH_BOUND
    need = fast.stefan_mach / clock.MACH_BOUND * fast.sound_speed_gas
    assert fast.warning == (f"the Stefan flow's Mach number u_s/c_g = {fast.stefan_mach:.3g} exceeds 0.1: raise "
                            f"numerics.sound_speed_gas to at least {need:.3g} m/s")
    c = float(f"{need * 1.01:.3g}")
    assert clock.assess(evapsph.load_config("single-evaporation", [
        "evaporation.acceleration=1", "gas.D=6e-3", f"numerics.sound_speed_gas={c}"])).warning is None


def test_a_figure_that_fails_leaves_the_run_complete_and_says_so(tmp_path, monkeypatch, capsys):
    import evapsph.io.plotting as plotting

    def broken(out):
        raise ValueError("injected")

    monkeypatch.setattr(plotting, "run_figures", broken)
    data = evapsph.run("static-droplet", tmp_path / "r", overrides=["domain.dx=8e-5", "output.vtk=false"],
                       max_steps=3)
    assert data.status == "stopped"
    err = capsys.readouterr().err
    assert "the figures failed (ValueError: injected); redraw them with `evapsph plot" in err
    assert "Traceback" in (tmp_path / "r" / "run.log").read_text()


def test_a_run_unstable_before_its_first_row_draws_no_reference(tmp_path):
    """Only the t = 0 row: the 1D reference has no time to run to (it used to raise
    "first_step must be positive" from scipy after the run)."""
    from evapsph.io.plotting import run_reference

    from test_sound_speeds import AUTO, STRONG

    # the strong drop started at once in a closed far field: unstable within 1 us at dx = 0.04 mm
    with pytest.raises(evapsph.SimulationUnstable, match=r"\(t = 1e-06 s\)"):
        evapsph.run("single-evaporation", tmp_path / "r", overrides=STRONG + AUTO + [
            "domain.dx=4e-5", "output.vtk=false", "output.history_interval=1e-6", "evaporation.surface_ramp=0",
            "domain.far_field_open=false"], end_time=2e-4)
    data = evapsph.load(tmp_path / "r")
    assert list(data.history["t"]) == [0.0]
    assert run_reference(data) is None and (tmp_path / "r" / "figures" / "d2.png").exists()
