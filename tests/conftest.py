import importlib
import os

# Threads for the tests (and the processes they start): passive OpenMP where Numba has it,
# else workqueue; never spinning OpenMP, which another process on the cores slows 20x.
# Measured on this 2-core machine: the suite in 663 s with passive OpenMP, 830 s with
# workqueue (one process, two threads); .ci/run's two xdist workers of one thread each: 438 s
# from a clean clone, against 701 s. Set before Numba loads a thread pool.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")
# Under pytest-xdist (`pytest -n N`) the cores are shared out between the workers: a
# worker's runs take cores // N threads, so that N workers do not oversubscribe them.
def _threads_per_worker(workers):
    return str(max(1, (os.cpu_count() or 1) // max(1, workers)))


if os.environ.get("PYTEST_XDIST_WORKER_COUNT") and "NUMBA_NUM_THREADS" not in os.environ:
    os.environ["NUMBA_NUM_THREADS"] = _threads_per_worker(int(os.environ["PYTEST_XDIST_WORKER_COUNT"]))
if "NUMBA_THREADING_LAYER" not in os.environ:
    try:
        importlib.import_module("numba.np.ufunc.omppool")  # fails where libgomp is missing
        os.environ["NUMBA_THREADING_LAYER"] = "omp"
    except ImportError:
        os.environ["NUMBA_THREADING_LAYER"] = "workqueue"

import numpy as np
import pytest

from evapsph.config import load_config


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a long physics run (the slow tier, `pytest -m slow`); its fast twin "
                                       "in the default tier says which slow test it stands for")


def pytest_collection_modifyitems(config, items):
    """The default tier: without a -m expression the slow tier is deselected (`pytest tests`
    is what .ci/run runs); `pytest -m slow` runs the slow tier, `pytest -m "slow or not slow"`
    everything."""
    if config.option.markexpr:
        return
    slow = [it for it in items if it.get_closest_marker("slow")]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [it for it in items if not it.get_closest_marker("slow")]


def pytest_terminal_summary(terminalreporter):
    workers = getattr(terminalreporter.config.option, "numprocesses", None)
    threads = os.environ.get("NUMBA_NUM_THREADS") or (
        _threads_per_worker(workers) if isinstance(workers, int) and workers > 0 else "all cores")
    terminalreporter.write_line(f"threading layer: {os.environ['NUMBA_THREADING_LAYER']} "
                                f"(OMP_WAIT_POLICY={os.environ['OMP_WAIT_POLICY']}), "
                                f"workers: {workers or 1}, threads each: {threads}")


@pytest.fixture
def small_drop_config():
    """A coarse drop in a small box: cheap, for plumbing tests."""
    def make(*overrides):
        base = ["domain.width=8e-4", "domain.height=8e-4", "domain.dx=4e-5",
                "droplets.0.x=4e-4", "droplets.0.y=4e-4", "droplets.0.radius=2e-4",
                "run.end_time=1e-4", "run.output_interval=5e-5", "output.figures=false"]
        return load_config("static-droplet", base + list(overrides))
    return make


def lattice_points(n, dx, jitter=0.0, seed=0):
    rng = np.random.default_rng(seed)
    i = np.arange(n)
    X, Y = np.meshgrid((i + 0.5) * dx, (i + 0.5) * dx)
    pts = np.column_stack([X.ravel(), Y.ravel()])
    return pts + jitter * dx * rng.uniform(-1, 1, pts.shape)
