"""Checkpoints, bit-identical resume after SIGKILL, signals, atomic output."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import evapsph

# hang guards, not speed bounds (also test_clock's): the CI host has run 4 x slower than this one
HANG = 1800

CASE = ["run", "single-evaporation", "--set", "evaporation.acceleration=1", "--set", "domain.dx=6e-5", "--set", "run.output_interval=2.5e-4",
        "--set", "output.figures=false", "--end-time", "2e-3", "--quiet"]
#: the default tier's twin of CASE: the same run at dx = 0.08 mm (a third of the particles), the
#: same frames and end, so a kill or a signal still lands mid-run
FAST_CASE = [a if a != "domain.dx=6e-5" else "domain.dx=8e-5" for a in CASE]


def _evapsph(*args, **kw):
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, "-m", "evapsph", *args], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def _wait_for(path, process, timeout=HANG):
    """Until ``path`` exists; a ``process`` that ended first fails the test with its stderr."""
    t0 = time.time()
    while not path.exists():
        if process.poll() is not None:
            raise AssertionError(f"the run ended ({process.returncode}) before {path.name}: {process.stderr.read()}")
        if time.time() - t0 > timeout:
            raise TimeoutError(path)
        time.sleep(0.05)


def _same_run(a, b):
    ra, rb = evapsph.load(a), evapsph.load(b)
    assert ra.n_frames == rb.n_frames
    np.testing.assert_array_equal(ra.times, rb.times)
    for i in range(ra.n_frames):
        fa, fb = ra.frame(i), rb.frame(i)
        for k in fa:
            if isinstance(fa[k], np.ndarray):
                assert np.array_equal(fa[k], fb[k]), (i, k)
    for c in ra.history:
        assert np.array_equal(ra.history[c], rb.history[c], equal_nan=True), c


@pytest.fixture(scope="module", params=[pytest.param(CASE, id="dx6e-5", marks=pytest.mark.slow),
                                        pytest.param(FAST_CASE, id="dx8e-5")])
def reference(request, tmp_path_factory):
    """(the run's command line, its uninterrupted run): the slow tier's case and its fast twin."""
    out = tmp_path_factory.mktemp("ref") / "run"
    p = _evapsph(*request.param, "--out", str(out))
    assert p.wait(HANG) == 0, p.stderr.read()
    return request.param, out


@pytest.mark.xdist_group("long_runs_reference")
def test_resume_after_sigkill_is_bit_identical(reference, tmp_path):
    case, reference = reference
    out = tmp_path / "killed"
    p = _evapsph(*case, "--out", str(out), "--set", "run.checkpoint_interval=0.2")
    _wait_for(out / "checkpoint.h5", p)
    time.sleep(0.3)
    p.send_signal(signal.SIGKILL)
    p.wait(30)
    data = evapsph.load(out)  # a kill leaves the directory readable
    assert data.status == "running" and data.n_frames >= 1
    data.frame(-1)
    assert data.times[-1] < 2e-3  # killed mid-way
    r = _evapsph("run", "--resume", str(out), "--quiet")
    assert r.wait(HANG) == 0, r.stderr.read()
    assert evapsph.load(out).status == "complete"
    _same_run(reference, out)


@pytest.mark.xdist_group("long_runs_reference")
@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_signal_writes_a_checkpoint_and_says_how_to_resume(reference, tmp_path, sig, code):
    case, reference = reference
    out = tmp_path / "sig"
    p = _evapsph(*case, "--out", str(out))
    _wait_for(out / "frames" / "frame_00001.h5", p)
    p.send_signal(sig)
    assert p.wait(60) == code
    err = p.stderr.read()
    assert "--resume" in err and "Traceback" not in err
    assert evapsph.load(out).status == "interrupted"
    r = _evapsph("run", "--resume", str(out), "--quiet")
    assert r.wait(HANG) == 0, r.stderr.read()
    _same_run(reference, out)


def test_resume_without_a_checkpoint_is_a_one_line_error(tmp_path):
    (tmp_path / "config.toml").write_text(evapsph.to_toml(evapsph.load_config("static-droplet")))
    p = _evapsph("run", "--resume", str(tmp_path))
    assert p.wait(60) == 2
    err = p.stderr.read().strip()
    assert "checkpoint" in err and len(err.splitlines()) == 1


def test_unstable_run_keeps_its_frames_and_names_the_particle(tmp_path):
    out = tmp_path / "bad"
    with pytest.raises(evapsph.SimulationUnstable, match=r"step \d+.*particle \d+"):
        evapsph.run("static-droplet", out, overrides=["numerics.cfl=1.0",
                                                      "domain.dx=4e-5",
                                                      "output.figures=false"], end_time=5e-3)
    data = evapsph.load(out)
    assert data.status == "unstable" and data.n_frames >= 2
    last = data.frame(-1)
    assert np.isfinite(last["x"]).all() and np.isfinite(last["rho"]).all()
    # the last saved frame passed the check: no density beyond the 50 % guard
    gas = last["phase"] == 0
    assert np.abs(last["rho"][gas] / 1.2 - 1).max() <= 0.5
