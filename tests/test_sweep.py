"""Sweeps: local processes and a real Dask LocalCluster with a worker killed mid-sweep."""
import os
import signal
import threading
import time

import pytest

from evapsph import ConfigError
from evapsph.studies.sweep import parse_vary, plan, sweep

BASE = ["output.figures=false", "output.vtk=false", "run.output_interval=2.5e-4", "domain.dx=4e-5"]


def _rows(table):
    import csv

    with open(table, newline="") as fh:
        return list(csv.DictReader(fh))


def test_plan_is_the_product_and_validates_first():
    runs = plan("static-droplet", parse_vary(["domain.dx=4e-5,2e-5", "numerics.cfl=0.1,0.2"]))
    assert [r["name"] for r in runs] == ["dx-4e-5_cfl-0.1", "dx-4e-5_cfl-0.2", "dx-2e-5_cfl-0.1", "dx-2e-5_cfl-0.2"]
    with pytest.raises(ConfigError, match="numerics"):
        plan("static-droplet", parse_vary(["numerics.cfll=0.1"]))
    with pytest.raises(ConfigError, match="--vary"):
        parse_vary(["numerics.cfl"])


def test_local_sweep_runs_skips_and_tabulates(tmp_path):
    lines = []
    table = sweep("static-droplet", ["numerics.cfl=0.1,0.2"], tmp_path, workers=2, base=BASE, end_time=5e-4,
                  log=lines.append)
    progress = [ln for ln in lines if ln.startswith("[")]
    assert [ln[:6] for ln in progress] == ["[1/2] ", "[2/2] "] and all("left" in ln for ln in progress)
    rows = _rows(table)
    assert [r["status"] for r in rows] == ["complete", "complete"]
    assert {r["numerics.cfl"] for r in rows} == {"0.1", "0.2"}
    assert float(rows[0]["step"]) > float(rows[1]["step"])  # smaller CFL, more steps
    assert (tmp_path / "comparison" / "liquid_mass.png").exists()
    # running it again skips the finished runs
    sweep("static-droplet", ["numerics.cfl=0.1,0.2"], tmp_path, workers=2, base=BASE, end_time=5e-4,
          log=lambda s: None)
    assert sorted((tmp_path / "completions.log").read_text().split()) == ["cfl-0.1", "cfl-0.2"]


@pytest.mark.slow
def test_dask_sweep_survives_a_killed_worker(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    values = "0.1,0.12,0.15,0.2"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        result = {}

        def go():
            result["table"] = sweep("static-droplet", [f"numerics.cfl={values}"], tmp_path,
                                    scheduler=cluster.scheduler_address,
                                    base=BASE + ["run.checkpoint_interval=0.2"], end_time=1.5e-3, log=lambda s: None)

        th = threading.Thread(target=go)
        th.start()
        # wait until a run is under way, then kill the worker processes that run them
        t0 = time.time()
        while not any((tmp_path / d / "checkpoint.h5").exists() for d in os.listdir(tmp_path)
                      if (tmp_path / d).is_dir()):
            assert time.time() - t0 < 120
            time.sleep(0.05)
        with distributed.Client(cluster.scheduler_address) as client:
            pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        th.join(600)
        assert not th.is_alive()
    rows = _rows(result["table"])
    assert len(rows) == 4 and all(r["status"] == "complete" for r in rows)
    done = (tmp_path / "completions.log").read_text().split()
    assert sorted(done) == sorted(f"cfl-{v}" for v in values.split(","))  # each completed exactly once


def _hold_lock(run_dir, seconds):
    """Another process holding ``run_dir``'s lock for ``seconds`` (started and holding)."""
    import subprocess
    import sys

    holder = subprocess.Popen([sys.executable, "-c", "import fcntl, sys, time; fh = open(sys.argv[1], 'a'); "
                               "fcntl.flock(fh, fcntl.LOCK_EX); print('locked', flush=True); "
                               f"time.sleep({seconds})", str(run_dir / ".lock")], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "locked"
    return holder


def test_a_run_directory_in_use_is_refused_and_a_sweep_waits_for_it(tmp_path):
    """Two processes never write one run: a second run there is a one-line error, and a
    sweep (or ``paper``) that reaches a directory in use waits for the run to end."""
    from evapsph import run
    from evapsph.io.output import wait_for_run

    out = tmp_path / "cfl-0.1"
    out.mkdir()
    holder = _hold_lock(out, 3)
    with pytest.raises(ConfigError, match="in use by another evapsph run"):
        run("static-droplet", out, overrides=BASE, end_time=5e-4)
    assert not (out / "history.csv").exists()  # nothing written over the run in use
    t0 = time.perf_counter()
    assert wait_for_run(out, poll=0.1)
    assert holder.wait() == 0 and time.perf_counter() - t0 > 1.0  # it waited for the holder to end
    assert not wait_for_run(out)  # nothing runs there now
    data = run("static-droplet", out, overrides=BASE, end_time=5e-4)  # and the directory is free again
    assert data.status == "complete"


def test_a_sweep_runs_the_free_directories_before_waiting_for_one_in_use(tmp_path):
    """The first run of a sweep is in use by another process: the sweep does the second
    first and then waits for the first (it does not queue everything behind it)."""
    from evapsph.io.output import run_in_use

    busy = tmp_path / "cfl-0.1"
    busy.mkdir()
    holder = _hold_lock(busy, 4)
    assert run_in_use(busy) and not run_in_use(tmp_path / "cfl-0.15")
    sweep("static-droplet", ["numerics.cfl=0.1,0.15"], tmp_path, base=BASE, end_time=5e-4, log=lambda m: None)
    assert holder.wait() == 0
    assert (tmp_path / "completions.log").read_text().split() == ["cfl-0.15", "cfl-0.1"]
    assert not run_in_use(busy)
