"""Parameter studies: ``evapsph sweep CASE --vary key=v1,v2,... [--vary ...]``.

The product of the values is run, each run in its own directory under the sweep's
``--out`` (named after its values), then ``sweep.csv`` tabulates the runs with their
summary figures and ``comparison/`` holds the comparison plots.

Each run is one task, :func:`run_task`, which is idempotent: a run whose status is
``complete`` is skipped, one that left a checkpoint is resumed, anything else starts
afresh. So an interrupted sweep resumes by running the same command again, and a task
that a dying worker had half done is finished, not repeated, by whichever worker
retries it. Tasks run ``evapsph run`` in a subprocess (the solver's threads and memory
stay in that process). Locally they run in a pool of ``--workers`` processes; with
``--scheduler ADDRESS`` they are submitted to an existing Dask distributed cluster
(``dask.distributed.Client(ADDRESS)``), so a study scales across machines with no new
code: every worker needs evapsph installed and the output directory on a shared
filesystem.
"""
from __future__ import annotations

import csv
import io
import itertools
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from evapsph.config import ConfigError, load_config
from evapsph.io.output import atomic_write_text, elapsed_and_left, run_in_use, wait_for_run

SUMMARY = ("t", "step", "n_liquid", "liquid_mass", "equivalent_radius", "max_speed", "d2", "evaporation_rate",
           "absorbed_vapour_mass", "liquid_T_mean", "mass_error")


def parse_vary(items: list[str]) -> list[tuple[str, list[str]]]:
    """``key=v1,v2`` -> (key, [v1, v2]); values stay TOML text for ``--set``."""
    out = []
    for text in items:
        if "=" not in text:
            raise ConfigError(f"--vary '{text}': expected section.key=v1,v2,... e.g. --vary domain.dx=4e-5,2e-5")
        key, vals = text.split("=", 1)
        values = [v.strip() for v in vals.split(",") if v.strip()]
        if not values:
            raise ConfigError(f"--vary '{text}': give at least one value")
        out.append((key.strip(), values))
    return out


def run_name(assign: list[tuple[str, str]]) -> str:
    parts = []
    for key, value in assign:
        v = value.strip('"').replace("/", "_").replace(" ", "")
        parts.append(f"{key.split('.')[-1]}-{v}")
    return "_".join(parts) or "base"


def plan(case: str, vary: list[tuple[str, list[str]]], base: list[str] | None = None) -> list[dict]:
    """The runs of a sweep, each validated before anything runs."""
    runs = []
    keys = [k for k, _ in vary]
    for combo in itertools.product(*[vals for _, vals in vary]):
        assign = list(zip(keys, combo))
        sets = list(base or []) + [f"{k}={v}" for k, v in assign]
        load_config(case, sets)  # one-line error naming the key, before any run starts
        runs.append({"name": run_name(assign), "values": dict(assign), "sets": sets})
    return runs


def run_task(case: str, sets: list[str], out: str, end_time: float | None = None,
             threads: int | None = None) -> dict:
    """Run (or resume, or skip) one run of a sweep; returns its summary row."""
    out = Path(out)
    wait_for_run(out)  # a run already going in that directory (another sweep, a user) is waited for
    status = run_status(out)
    if status != "complete":
        cmd = [sys.executable, "-m", "evapsph", "run", "--quiet"]
        if status is not None and (out / "checkpoint.h5").exists():
            cmd += ["--resume", str(out)]
        else:
            cmd += [case, "--out", str(out), "--force"] + sum((["--set", s] for s in sets), [])
        if end_time is not None:
            cmd += ["--end-time", repr(end_time)]
        env = dict(os.environ)
        if threads:
            env["NUMBA_NUM_THREADS"] = str(threads)
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, preexec_fn=_die_with_parent)
        wall = time.perf_counter() - t0
        status = run_status(out) or "failed"
        if status == "complete":
            with open(out.parent / "completions.log", "a") as fh:
                fh.write(f"{out.name}\n")
        elif proc.returncode:
            msg = (proc.stderr.strip().splitlines() or ["failed"])[-1]
            return {"run": out.name, "status": status, "message": msg, "wall_s": wall}
    return summary(out)


def _die_with_parent() -> None:
    """Linux: the run gets SIGKILL if the worker that started it dies, so a retried task
    never races an orphaned run in the same directory."""
    try:
        import ctypes
        import signal

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def run_status(out: Path) -> str | None:
    p = out / "status.txt"
    return p.read_text().split("\n", 1)[0].strip() if p.exists() else None


def summary(out: Path) -> dict:
    from evapsph.io.output import load

    data = load(out)
    row = {"run": out.name, "status": data.status}
    h = data.history
    for k in SUMMARY:
        if k in h and len(h[k]):
            row[k] = float(h[k][-1])
    if "liquid_mass" in h and len(h["liquid_mass"]):
        row["evaporated_mass"] = float(h["liquid_mass"][0] - h["liquid_mass"][-1])
    return row


def sweep(case: str, vary: list[str], out: "str | Path", *, workers: int = 1, scheduler: str | None = None,
          base: list[str] | None = None, end_time: float | None = None, cores: int | None = None,
          log=print) -> Path:
    """Run the product of ``vary`` and write ``out/sweep.csv`` and ``out/comparison/``.

    Locally the ``workers`` runs share ``cores`` (default: NUMBA_NUM_THREADS if set, else
    every core), each on ``cores // workers`` threads."""
    out = Path(out)
    varied = parse_vary(vary)
    runs = plan(case, varied, base)
    out.mkdir(parents=True, exist_ok=True)
    args = [(case, r["sets"], str(out / r["name"]), end_time) for r in runs]
    if scheduler:
        from dask.distributed import Client

        with Client(scheduler) as client:
            futures = [client.submit(run_task, *a, pure=False, key=f"evapsph-{r['name']}-{i}")
                       for i, (a, r) in enumerate(zip(args, runs))]
            rows = client.gather(futures)
    else:
        if cores is None:
            cores = int(os.environ.get("NUMBA_NUM_THREADS", 0)) or os.cpu_count() or 1  # the user's bound, if set
        threads = max(1, cores // max(workers, 1))
        # runs going on elsewhere (another sweep, a user's `evapsph run`) are waited for last,
        # so the others do not queue behind them
        order = sorted(range(len(args)), key=lambda i: run_in_use(Path(args[i][2])))
        rows = [None] * len(args)
        t0 = time.perf_counter()
        with ThreadPoolExecutor(max_workers=max(workers, 1)) as pool:  # each task is a subprocess
            futures = {pool.submit(run_task, *args[i], threads=threads): i for i in order}
            for k, future in enumerate(as_completed(futures)):
                i = futures[future]
                rows[i] = future.result()
                log(f"[{k + 1}/{len(args)}] {rows[i]['run']}: {rows[i]['status']}; "
                    + elapsed_and_left(time.perf_counter() - t0, k + 1, len(args)))
    for r, row in zip(runs, rows):
        row.update({k: v for k, v in r["values"].items()})
        if scheduler:
            log(f"{row['run']}: {row['status']}")
    table = out / "sweep.csv"
    cols = ["run", "status"] + [k for k, _ in varied]
    cols += sorted({k for row in rows for k in row} - set(cols))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols)
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(table, buf.getvalue())
    done = [out / r["name"] for r, row in zip(runs, rows) if row["status"] == "complete"]
    if len(done) > 1:
        from evapsph.io.output import load
        from evapsph.io.plotting import compare_figures

        compare_figures([load(d) for d in done], out / "comparison", [d.name for d in done])
    return table



