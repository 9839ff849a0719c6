"""The evaporation clock ``[evaporation] acceleration = K``."""
import signal
import subprocess
import sys

import numpy as np
import pytest

import evapsph
from evapsph.engine import clock
from evapsph.studies.clock_study import D2_BOUND, T_BOUND, deviations
from evapsph.config import ACCELERATION_MAX, ConfigError, load_config
from evapsph.engine.solver import Simulation
from evapsph.engine.state import LIQUID
from evapsph.physics.saturation import Saturation

from test_long_runs import HANG, _evapsph, _same_run, _wait_for

COARSE = ["domain.dx=8e-5"]
NO_RAMP = "evaporation.acceleration_ramp=0"


def _sim(K, *sets):
    return Simulation(load_config("single-evaporation", COARSE + [f"evaporation.acceleration={K!r}", *sets]))


def test_frozen_transport_at_K_is_the_K1_state_at_the_same_physical_time():
    """No flow: transport time K t is exactly the K = 1 state (to round-off of K (dt/K))."""
    frozen = ["evaporation.frozen=true"]
    a, b = _sim(1.0, *frozen), _sim(4.0, *frozen)
    a.advance(2e-3)
    b.advance(2e-3)
    assert a.t == b.t == 2e-3
    assert b.step_count == a.step_count  # the same physical steps, each a quarter of the flow time
    assert b.flow_time == pytest.approx(a.t / 4, rel=1e-15)
    for k in ("T", "Y", "m", "M", "rho"):
        x, y = getattr(a.state, k), getattr(b.state, k)
        np.testing.assert_allclose(y, x, rtol=1e-11, atol=0, err_msg=k)
    assert np.abs(a.state.T - 353.0).max() > 0.1  # it did evolve


def test_K_multiplies_the_transport_per_flow_step():
    """Moving drop: after one step, the liquid's mass loss at K is K times that at K = 1
    over the same flow step (the rates themselves are the same physical rates)."""
    a, b = _sim(1.0), _sim(10.0, NO_RAMP)
    m0 = a.state.m[a.state.phase == LIQUID].sum()
    a.step()
    b.step()
    assert b.dt == pytest.approx(10 * a.dt, rel=1e-14)  # the same flow step, ten times the transport time
    la = m0 - a.state.m[a.state.phase == LIQUID].sum()
    lb = m0 - b.state.m[b.state.phase == LIQUID].sum()
    assert la > 0
    assert lb == pytest.approx(10 * la, rel=1e-9)
    np.testing.assert_array_equal(a.mdot, b.mdot)  # history shows physical rates


@pytest.mark.parametrize("K", [1.0, 20.0])
def test_the_flow_runs_on_flow_time_whatever_the_clock(K):
    """The clock speeds up the transport only: a drop launched at 5 cm/s moves by U times the
    flow time (t / K), not the transport time t. Measured over 200 steps at dx = 0.08 mm:
    0.990 (K = 1) and 0.995 (K = 20) of U t_flow (the gas's drag takes the rest); a clock
    applied to the flow too would give K x that."""
    from evapsph.analysis.diagnostics import liquid_centroid

    sim = _sim(K, NO_RAMP, "droplets.0.velocity=[0.05, 0.0]")
    s = sim.state
    c0 = liquid_centroid(s.x, s.phase, s.m)
    for _ in range(200):
        sim.step()
    moved = liquid_centroid(s.x, s.phase, s.m)[0] - c0[0]
    assert sim.t == pytest.approx(K * sim.flow_time, rel=1e-12)
    assert moved / (0.05 * sim.flow_time) == pytest.approx(1.0, abs=0.02)


def test_subcycling_past_the_conduction_limit_keeps_every_budget():
    """K = 60 at dx = 0.08 mm: K dt is past the conduction limit, the transport runs in
    sub-steps; mass, vapour and energy to 1e-12 with merging and splitting (made early
    by merging below 0.98 m_ref)."""
    sim = _sim(60.0, "evaporation.merge_ratio=0.98")
    while sim.merges < 3 and sim.step_count < 3000:
        sim.step()
    assert sim.substeps >= 2
    assert sim.merges >= 3, sim.merges
    assert abs(sim.mass_error()) < 1e-12
    assert abs(sim.vapour_error()) < 1e-12
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert np.hypot(*sim.momentum_error()) < 1e-12 * max(1e-30, (sim.state.m * np.abs(sim.state.v).sum(1)).sum())


def test_history_times_are_physical_and_flow_time_is_t_over_K(tmp_path):
    K = 20.0
    data = evapsph.run("single-evaporation", tmp_path / "r", overrides=COARSE + [
        f"evaporation.acceleration={K!r}", NO_RAMP, "output.figures=false", "output.vtk=false",
        "run.output_interval=2e-3", "output.history_interval=5e-4"], end_time=1e-2)
    h = data.history
    np.testing.assert_allclose(h["t"], np.arange(21) * 5e-4, rtol=1e-12, atol=1e-15)
    assert np.array_equal(h["flow_time"], h["t"] / K)
    np.testing.assert_allclose(data.times, np.arange(6) * 2e-3, rtol=1e-12, atol=1e-15)
    assert data.status == "complete"
    assert "clock K = 20" in (tmp_path / "r" / "run.log").read_text()
    timing = data.timing
    assert timing["steps"] == int(h["step"][-1]) and timing["wall_s"] > 0


def test_the_clock_ramps_from_1_to_K_and_flow_time_sums_the_flow_steps():
    """K = 50 with a 10 ms ramp: the factor rises linearly from 1 at t = 0 to 50 at 10 ms
    and stays there; the flow time is the sum of the flow steps, within 1 % of the ramp's
    integral ln(K) T_r / (K - 1) + (t - T_r) / K (each step takes the factor at its start)."""
    K, T_r = 50.0, 1e-2
    sim = _sim(K, f"evaporation.acceleration_ramp={T_r!r}")
    seen = []
    while sim.t < 2 * T_r:
        seen.append((sim.t, sim.clock_factor()))
        sim.step()
    t, k = np.array(seen).T
    assert k[0] == 1.0 and k[-1] == K
    on = t < T_r
    np.testing.assert_allclose(k[on], 1 + (K - 1) * t[on] / T_r, rtol=1e-14)
    assert np.all(k[~on] == K) and np.all(np.diff(k) >= 0)
    exact = np.log(K) * T_r / (K - 1) + (sim.t - T_r) / K
    assert sim.flow_time == pytest.approx(exact, rel=1e-2)
    assert sim.flow_time > sim.t / K * 1.5  # the ramp's slow start shows in the flow time
    # K = 1 has no ramp to speak of: the factor is exactly 1 at every step
    one = _sim(1.0)
    one.step()
    assert one.clock_factor() == 1.0 and one.flow_time == one.t


def _clock_histories(Ks, end: float, every: float, *sets) -> dict:
    """The coarse drop at each clock factor: d^2 and the temperatures every ``every`` to ``end``."""
    from evapsph.analysis.diagnostics import transfer_row

    hist = {}
    for K in Ks:
        sim = _sim(K, *sets)
        rows = {"t": [], "d2": [], "liquid_T_mean": [], "interface_T_mean": [], "interface_Y_mean": []}
        for k in range(int(round(end / every)) + 1):
            sim.advance(k * every)
            r = transfer_row(sim, sim.state.phase == LIQUID)
            rows["t"].append(sim.t)
            for c in ("d2", "liquid_T_mean", "interface_T_mean", "interface_Y_mean"):
                rows[c].append(r[c])
        hist[K] = {c: np.array(v) for c, v in rows.items()}
    return hist


@pytest.mark.slow
def test_equivalence_bound_at_coarse_resolution():
    """K = 5 and K = 25 against K = 1 over 20 ms of the coarse drop's cooling transient:
    d^2 within 0.2 % of d0^2, mean liquid and interface T within 0.2 K (the interface mean
    as a 5 ms running mean: row by row it scatters by 0.3 K at K = 1 itself). Measured:
    d^2 3e-5 / 1.2e-4, liquid T 0.017 / 0.064 K, interface T 0.13 / 0.16 K."""
    end = 2e-2
    hist = _clock_histories((1.0, 5.0, 25.0), end, 1e-3)
    assert hist[1.0]["d2"][-1] / hist[1.0]["d2"][0] < 0.998  # the drop did evaporate (0.4 %)
    assert hist[1.0]["liquid_T_mean"][0] - hist[1.0]["liquid_T_mean"][-1] > 1.0  # and cool
    for K in (5.0, 25.0):
        dev = deviations(hist[1.0], hist[K])
        assert dev["rows"] == 21
        assert dev["d2"] <= D2_BOUND, (K, dev)
        assert dev["liquid_T_mean"] <= T_BOUND, (K, dev)
        assert dev["interface_T_mean"] <= T_BOUND, (K, dev)
    # the measure can fail: d^2 losing 0.3 % more over the window shows up
    drift = 1 - 3e-3 * hist[25.0]["t"] / end
    assert deviations(hist[1.0], {**hist[25.0], "d2": hist[25.0]["d2"] * drift})["d2"] > D2_BOUND


def test_fast_twin_equivalence_bound():
    """Fast twin of test_equivalence_bound_at_coarse_resolution: dx = 0.1 mm, K = 25 against
    K = 1 over 10 ms: d^2 within the clock study's bound of d0^2, liquid and interface T
    within its bound (measured 7e-6, 0.004 K, 0.004 K), and the drop did evaporate and cool
    (d^2/d0^2 0.9977, 1.23 K)."""
    hist = _clock_histories((1.0, 25.0), 1e-2, 1e-3, "domain.dx=1e-4")
    assert hist[1.0]["d2"][-1] / hist[1.0]["d2"][0] < 0.999
    assert hist[1.0]["liquid_T_mean"][0] - hist[1.0]["liquid_T_mean"][-1] > 1.0
    dev = deviations(hist[1.0], hist[25.0])
    assert dev["d2"] <= D2_BOUND and dev["liquid_T_mean"] <= T_BOUND and dev["interface_T_mean"] <= T_BOUND, dev


K_CASE = ["run", "single-evaporation", "--set", "domain.dx=6e-5", "--set", "run.output_interval=5e-3",
          "--set", "output.figures=false", "--set", "evaporation.acceleration=20", "--end-time", "4e-2", "--quiet"]
#: the default tier's twin: dx = 0.08 mm, the same K, frames and end
K_FAST = [a if a != "domain.dx=6e-5" else "domain.dx=8e-5" for a in K_CASE]


@pytest.mark.parametrize("case", [pytest.param(K_CASE, id="dx6e-5", marks=pytest.mark.slow),
                                  pytest.param(K_FAST, id="dx8e-5")])
def test_resume_with_K_is_bit_identical(tmp_path, case):
    ref = tmp_path / "ref"
    p = _evapsph(*case, "--out", str(ref))
    assert p.wait(HANG) == 0, p.stderr.read()
    out = tmp_path / "killed"
    p = _evapsph(*case, "--out", str(out), "--set", "run.checkpoint_interval=0.2")
    _wait_for(out / "checkpoint.h5", p)
    p.send_signal(signal.SIGKILL)
    p.wait(30)
    assert evapsph.load(out).status == "running"
    r = _evapsph("run", "--resume", str(out), "--quiet")
    assert r.wait(HANG) == 0, r.stderr.read()
    _same_run(ref, out)


@pytest.mark.parametrize("value, word", [("0", "greater than 0"), ("-2", "greater than 0"), ("nan", "finite"),
                                         ("inf", "finite"), (repr(2 * ACCELERATION_MAX), "less than or equal"),
                                         ('"fast"', "valid number")])
def test_bad_acceleration_is_a_one_line_error_and_writes_nothing(tmp_path, value, word):
    out = tmp_path / "r"
    p = subprocess.run([sys.executable, "-m", "evapsph", "run", "single-evaporation", "--out", str(out),
                        "--set", f"evaporation.acceleration={value}"], capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "[evaporation] acceleration" in lines[0] and word in lines[0], lines
    assert "Traceback" not in p.stderr
    assert not out.exists()


def test_a_clock_whose_transport_would_crawl_is_refused_in_one_line(tmp_path):
    """gas.cp = 0.003 J/(kg K) puts the conduction limit 1e4 x below the flow's: at the
    default K the transport would take ~1e6 sub-steps per flow step. Refused before anything is written;
    at K = 1 the same properties only shorten the step (the paper's scheme)."""
    out = tmp_path / "r"
    p = subprocess.run([sys.executable, "-m", "evapsph", "run", "single-evaporation", "--out", str(out),
                        "--set", "gas.cp=0.003", "--set", "domain.dx=8e-5"], capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    K = load_config("single-evaporation").evaporation.acceleration
    assert len(lines) == 1 and f"[evaporation] acceleration = {K:g} needs" in lines[0] and "sub-steps" in lines[0], lines
    assert "conduction limit" in lines[0] and not out.exists()
    sim = Simulation(load_config("single-evaporation", COARSE + ["gas.cp=0.003", "evaporation.acceleration=1"]))
    assert sim.dt_fixed == pytest.approx(sim.dt_transport)
    # the bound sits well above what the paper's drop needs at the largest K the config allows
    from evapsph.engine.transport import SUBSTEPS_MAX
    paper = _sim(35)
    assert ACCELERATION_MAX * paper.dt_fixed / paper.dt_transport < SUBSTEPS_MAX


def test_the_clock_warns_past_its_bounds():
    ok = clock.assess(load_config("single-evaporation", ["evaporation.acceleration=20"]))
    bad = clock.assess(load_config("single-evaporation", ["evaporation.acceleration=300"]))
    assert ok.warning is None
    assert bad.stefan_mach > clock.CLOCK_MACH_BOUND and "lower the acceleration" in bad.warning
    assert bad.stefan_mach == pytest.approx(15 * ok.stefan_mach, rel=1e-12)
    assert clock.assess(load_config("static-droplet")) is None


def test_the_clock_bounds_of_a_sphere_use_the_spheres_outflow_and_lifetime():
    """An axisymmetric run is a sphere: u_s = D ln(1+B) / (R (1 - R/R_inf)) and the sphere's
    lifetime in its far field, not the 2D law's (which gave the sphere case Mach 0.058 and
    154 capillary times at K = 100; it is 0.108 and 65.7, inside the clock's measured bounds,
    which K = 200 passes)."""
    import math

    from evapsph.theory import solutions as theory

    cfg = load_config("single-evaporation-axisymmetric")
    a = clock.assess(cfg)
    R, R_inf = cfg.droplets[0].radius, cfg.domain.far_field_radius
    planar = clock.assess(load_config("single-evaporation-axisymmetric", ['domain.geometry="planar"',
                                                                          "droplets.0.x=3e-3", "domain.width=6e-3"]))
    # the same drop, far field and gas: the outflows differ by ln(R_inf/R) / (1 - R/R_inf)
    assert a.stefan_mach / planar.stefan_mach == pytest.approx(math.log(R_inf / R) / (1 - R / R_inf), rel=1e-12)
    Y_s = float(Saturation.from_config(cfg)(cfg.liquid.T0))
    assert a.lifetime == pytest.approx(theory.lifetime_sphere(R, R_inf, cfg.liquid.rho, cfg.gas.rho, cfg.gas.D, Y_s),
                                       rel=1e-12)
    assert a.stefan_mach == pytest.approx(0.108, abs=5e-4) and a.lifetime_ratio == pytest.approx(65.7, abs=0.05)
    assert a.warning is None
    past = clock.assess(load_config("single-evaporation-axisymmetric", ["evaporation.acceleration=200"]))
    assert "exceeds 0.17" in past.warning and "below 50" in past.warning


def test_no_built_in_case_warns_about_its_clock():
    for name in evapsph.builtin_cases():
        a = clock.assess(load_config(name))
        assert a is None or a.warning is None, (name, a.warning)


def test_acceleration_leaves_a_capillary_case_unchanged():
    """K only scales transport: a capillary case is unchanged by it, bit for bit."""
    a = Simulation(load_config("static-droplet", ["domain.dx=8e-5"]))
    b = Simulation(load_config("static-droplet", ["domain.dx=8e-5", "evaporation.acceleration=50"]))
    for _ in range(20):
        a.step()
        b.step()
    assert np.array_equal(a.state.x, b.state.x) and a.t == b.t


def test_bad_K_raises_config_error_from_python():
    with pytest.raises(ConfigError, match=r"\[evaporation\] acceleration"):
        load_config("single-evaporation", ["evaporation.acceleration=-1"])


@pytest.mark.slow
def test_the_ramp_holds_the_start_where_the_full_clock_at_t0_does_not():
    """At full K from t = 0 the start's vapour burst throws a corner gas particle out of the
    box (K = 50 at dx = 0.05 mm without the surface's start-up: step 350, t = 11 ms). The
    cases' default clock, ramped from 1 over its first 20 ms, holds through 30 ms at that dx;
    K = 50 unramped does not, unless the surface starts up (its "auto" start-up engages when
    the full clock makes the first gas layer fill K times faster), which holds it through
    30 ms too (measured)."""
    from evapsph.engine.solver import SimulationUnstable

    def run(sim, end=3e-2):
        while sim.t < end * (1 - 1e-12):
            sim.step(end - sim.t)
            if sim.step_count % 50 == 0:
                sim.check()
        sim.check()

    cfg = load_config("single-evaporation", ["domain.dx=5e-5"])
    assert cfg.evaporation.acceleration >= 35 and cfg.evaporation.acceleration_ramp == 2e-2
    run(Simulation(cfg))
    with pytest.raises(SimulationUnstable, match="left the domain"):
        run(Simulation(load_config("single-evaporation", ["domain.dx=5e-5", "evaporation.acceleration=50",
                                                          NO_RAMP, "evaporation.surface_ramp=0"])))
    run(Simulation(load_config("single-evaporation", ["domain.dx=5e-5", "evaporation.acceleration=50", NO_RAMP])))
