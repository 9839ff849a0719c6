"""Benchmark: cost of the whole SPH step.

Two models: ``capillary`` (the square-droplet case) and ``evaporation`` (the
single-evaporation case: the complete model with heat and mass transfer, saturation,
merging/splitting); and, for the axisymmetric mode's cost, ``axisymmetric``
(the static sphere, static-droplet-axisymmetric) beside ``planar-twin`` (the static drop
in the same 0.8 x 1.6 mm box, the same lattice), at dx = 0.02 and 0.01 mm: with both in
``--models`` the benchmark prints the ratio of their costs per particle-step. Each runs at the paper's resolution (dx = 0.04 mm, 60 x 60 lattice
sites, the paper's n = 3721 for the drop case) and at 4x the particles (dx = 0.02 mm,
n = 14641), and prints particle-steps per second for the whole step, counting every
particle the step touches (fluid and wall).

    python benchmarks/bench_step.py [--steps 400] [--repeat 3] [--layers all|omp-spin|omp-passive|workqueue]
                                    [--models capillary,evaporation] [--set SECTION.KEY=VALUE ...]
                                    [--passes] [--real SECONDS]

``--table FILE`` also writes the results as a markdown table into FILE, between the lines
``<!-- bench:start -->`` and ``<!-- bench:end -->`` (benchmarks/README.md's current table),
with the machine, the date and the commit in its header.

``--passes`` adds the cost of each pass of the step (microseconds per step and share),
timed by wrapping the solver's calls. ``--real SECONDS`` also runs ``evapsph run`` on the
model's case (the CLI, with its history, frames, ParaView files and progress bar) for
that much physical time and prints its steady rate (``timing.json``: the last 90 % of
its wall time, without the JIT warm-up) beside the step's, as a ratio.

Each run times ``--repeat`` blocks of ``--steps`` steps and reports the median block's rate,
with the slowest and fastest blocks beside it (this machine's noise reaches 20-40 %).

Each threading setting runs in a fresh process (Numba fixes the layer at its first
parallel call). The settings:

* ``omp-spin``    OpenMP, GOMP_SPINCOUNT=100000: threads spin ~0.1 ms between the
                  back-to-back loops of a step, then sleep (the CLI's default);
* ``omp-passive`` OpenMP, OMP_WAIT_POLICY=passive: threads sleep at once;
* ``workqueue``   Numba's own pool (the CI setting).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from types import SimpleNamespace

LAYERS = {
    "omp-spin": {"NUMBA_THREADING_LAYER": "omp", "GOMP_SPINCOUNT": "100000"},
    "omp-passive": {"NUMBA_THREADING_LAYER": "omp", "OMP_WAIT_POLICY": "passive"},
    "workqueue": {"NUMBA_THREADING_LAYER": "workqueue"},
}
TARGETS = {"capillary": 2.5e6, "evaporation": 3.0e6}
CASES = {"capillary": "square-droplet", "evaporation": "single-evaporation",
         "axisymmetric": "static-droplet-axisymmetric", "planar-twin": "static-droplet"}
#: further overrides of a model's case, and its two resolutions (the paper's and 4x the particles)
MODEL_SETS = {"planar-twin": ["domain.width=8e-4", "domain.height=1.6e-3", "droplets.0.x=4e-4"]}
RESOLUTIONS = {"axisymmetric": (2e-5, 1e-5), "planar-twin": (2e-5, 1e-5)}
#: the axisymmetric step's cost per particle-step over the planar one's
AXIS_BOUND = 1.3


def measure(model: str, dx: float, steps: int, sets=(), repeat: int = 1) -> dict:
    """Time ``repeat`` blocks of ``steps`` steps after a warm-up; the rates are the
    median block's, with the slowest and fastest blocks beside them (the host's noise)."""
    import statistics

    from evapsph.config import load_config
    from evapsph.engine.solver import Simulation

    sim = Simulation(load_config(CASES[model], [*MODEL_SETS.get(model, []), f"domain.dx={dx!r}", *sets]))
    for _ in range(20):  # JIT and first neighbour build
        sim.step()
    r0 = sim.neighbours.rebuilds
    blocks = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        blocks.append(time.perf_counter() - t0)
    el = statistics.median(blocks)
    n = sim.state.n
    n_fluid = int((sim.state.phase != 2).sum())
    return {"model": model, "dx": dx, "particles": n, "fluid_particles": n_fluid, "steps": steps,
            "repeat": repeat, "seconds_per_step": el / steps, "particle_steps_per_s": n * steps / el,
            "particle_steps_per_s_min": n * steps / max(blocks), "particle_steps_per_s_max": n * steps / min(blocks),
            "fluid_particle_steps_per_s": n_fluid * steps / el,
            "neighbour_rebuilds_per_step": (sim.neighbours.rebuilds - r0) / (steps * repeat)}


PASSES = ("refresh_neighbours", "normals_pass", "curvature_pass", "smooth_curvature_pass", "force_pass",
          "kinematic_pass", "compute_transfer", "integrate_transfer", "kick_transfer", "kick", "drift",
          "shepard_filter", "merge_split", "update_pressure", "force_sums", "max_acceleration")


def passes(model: str, dx: float, steps: int, sets=()) -> dict:
    """Microseconds per step spent in each pass (and the rest: Python glue)."""
    import evapsph.engine.solver as solver
    import evapsph.engine.transport as transport
    from evapsph.config import load_config

    spent = dict.fromkeys(PASSES, 0.0)

    def timed(name, fn):
        def wrapper(*a, **kw):
            t0 = time.perf_counter()
            try:
                return fn(*a, **kw)
            finally:
                spent[name] += time.perf_counter() - t0
        return wrapper

    sim = solver.Simulation(load_config(CASES[model], [f"domain.dx={dx!r}", *sets]))
    for _ in range(20):
        sim.step()
    saved = {}
    sim.passes = SimpleNamespace(**vars(sim.passes))  # this run's copy of the geometry's pair passes
    for name in PASSES:
        if hasattr(sim.passes, name):
            setattr(sim.passes, name, timed(name, getattr(sim.passes, name)))
        elif hasattr(solver, name) or hasattr(transport, name):
            for mod in (solver, transport):  # the step's modules: each calls the functions it imported
                if hasattr(mod, name):
                    saved[mod, name] = getattr(mod, name)
                    setattr(mod, name, timed(name, saved[mod, name]))
        elif hasattr(sim, name):
            setattr(sim, name, timed(name, getattr(sim, name)))
    try:
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        total = time.perf_counter() - t0
    finally:
        for (mod, name), fn in saved.items():
            setattr(mod, name, fn)
    # compute_transfer and refresh_neighbours are methods that call module functions: their
    # times include the passes inside them only (none of PASSES is nested in another)
    rows = {k: v / steps * 1e6 for k, v in spent.items() if v > 0}
    rows["(rest)"] = total / steps * 1e6 - sum(rows.values())
    return {"model": model, "dx": dx, "us_per_step": total / steps * 1e6, "passes": rows}


def real_run(model: str, seconds: float, sets=()) -> dict:
    """``evapsph run`` of the model's case for ``seconds`` of physical time; its timing.json."""
    import tempfile

    out = tempfile.mkdtemp(prefix="bench-real-")
    cmd = [sys.executable, "-m", "evapsph", "run", CASES[model], "--out", out, "--force", "--end-time", repr(seconds)]
    for o in sets:
        cmd += ["--set", o]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    with open(os.path.join(out, "timing.json")) as fh:
        return json.load(fh)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--layers", default="all")
    ap.add_argument("--models", default="capillary,evaporation")
    ap.add_argument("--repeat", type=int, default=3,
                    help="timed blocks per run: the median is reported, with the spread (default 3)")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="config override for every run, as in `evapsph run --set`")
    ap.add_argument("--passes", action="store_true", help="also time each pass of the step")
    ap.add_argument("--real", type=float, default=0.0, metavar="SECONDS",
                    help="also run `evapsph run` for this much physical time and compare its steady rate")
    ap.add_argument("--table", metavar="FILE", help="write the results as the markdown table in FILE (between its "
                    "<!-- bench:start --> and <!-- bench:end --> lines)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    models = args.models.split(",")
    if args.child:
        rows = []
        extra = {}
        for model in models:
            coarse, fine = RESOLUTIONS.get(model, (4e-5, 2e-5))
            rows += [measure(model, coarse, args.steps, args.set, args.repeat),
                     measure(model, fine, max(args.steps // 4, 50), args.set, args.repeat)]
            if args.passes:
                extra[f"passes-{model}"] = passes(model, 4e-5, args.steps, args.set)
            if args.real > 0:
                extra[f"real-{model}"] = real_run(model, args.real, args.set)
        print(json.dumps({"rows": rows, "extra": extra}))
        return 0
    layers = list(LAYERS) if args.layers == "all" else args.layers.split(",")
    print(f"evapsph step benchmark, {os.cpu_count()} cores; targets at the paper's resolution: "
          + ", ".join(f"{m} {TARGETS[m] / 1e6:.1f} M particle-steps/s" for m in models if m in TARGETS)
          + (f"; overrides: {' '.join(args.set)}" if args.set else ""))
    table = []
    print(f"{'threading':12s} {'model':12s} {'dx [mm]':>8s} {'particles':>9s} {'us/step':>9s} {'M p-steps/s':>12s} "
          f"{'(min-max)':>11s} {'(fluid only)':>12s} {'rebuilds/step':>13s} {'vs paper res':>12s}")
    for name in layers:
        env = {k: v for k, v in os.environ.items()
               if k not in ("NUMBA_THREADING_LAYER", "GOMP_SPINCOUNT", "OMP_WAIT_POLICY")}
        env.update(LAYERS[name])
        out = subprocess.run([sys.executable, __file__, "--child", "1", "--steps", str(args.steps),
                              "--models", args.models, "--repeat", str(args.repeat), *(f"--set={o}" for o in args.set),
                              *(["--passes"] if args.passes else []), "--real", repr(args.real)],
                             env=env, capture_output=True, text=True, check=True)
        result = json.loads(out.stdout.strip().splitlines()[-1])
        rows, extra = result["rows"], result["extra"]
        for r in rows:
            base = next(q for q in rows if q["model"] == r["model"])["particle_steps_per_s"]
            print(f"{name:12s} {r['model']:12s} {r['dx'] * 1e3:8.3f} {r['particles']:9d} {r['seconds_per_step'] * 1e6:9.0f} "
                  f"{r['particle_steps_per_s'] / 1e6:12.2f} "
                  f"{r['particle_steps_per_s_min'] / 1e6:5.2f}-{r['particle_steps_per_s_max'] / 1e6:5.2f} "
                  f"{r['fluid_particle_steps_per_s'] / 1e6:12.2f} "
                  f"{r['neighbour_rebuilds_per_step']:13.3f} {r['particle_steps_per_s'] / base:12.2f}")
            table.append(f"| {name} | {r['model']} | {r['dx'] * 1e3:g} | {r['particles']} | "
                         f"{r['seconds_per_step'] * 1e6:.0f} | {r['particle_steps_per_s'] / 1e6:.2f} "
                         f"({r['particle_steps_per_s_min'] / 1e6:.2f}-{r['particle_steps_per_s_max'] / 1e6:.2f}) |")
        if "axisymmetric" in models and "planar-twin" in models:
            for dx in RESOLUTIONS["axisymmetric"]:
                a, b = (next(q for q in rows if q["model"] == m and q["dx"] == dx)["particle_steps_per_s"]
                        for m in ("axisymmetric", "planar-twin"))
                print(f"{'':12s} -> axisymmetric at dx = {dx * 1e3:g} mm: {b / a:.2f} x the planar step's cost per "
                      f"particle-step (bound {AXIS_BOUND:g} x): {'meets' if b / a <= AXIS_BOUND else 'misses'}")
        for model in models:
            if model not in TARGETS:
                continue
            base = next(q for q in rows if q["model"] == model)["particle_steps_per_s"]
            target = TARGETS[model]
            verdict = "meets" if base >= target else "misses"
            print(f"{'':12s} -> {model}: {verdict} the {target / 1e6:.1f} M target at the paper's resolution "
                  f"({base / target:.2f} x target)")
            if f"passes-{model}" in extra:
                p = extra[f"passes-{model}"]
                print(f"{'':12s}    passes of the {model} step at dx = 0.04 mm ({p['us_per_step']:.0f} us/step):")
                for k, v in sorted(p["passes"].items(), key=lambda kv: -kv[1]):
                    print(f"{'':12s}      {k:24s} {v:8.0f} us {v / p['us_per_step'] * 100:5.1f} %")
                    table.append(f"| {name} | {model}: {k} | 0.04 | | {v:.0f} | {v / p['us_per_step'] * 100:.1f} % of the step |")
            if f"real-{model}" in extra:
                r = extra[f"real-{model}"]
                steady = r["steady_particle_steps_per_s"]
                print(f"{'':12s}    real run (`evapsph run {CASES[model]}`, {r['steps']} steps, {r['wall_s']:.1f} s wall): "
                      f"steady {steady / 1e6:.2f} M particle-steps/s = {steady / base:.2f} x the step benchmark; "
                      f"mean with JIT {r['particle_steps_per_s'] / 1e6:.2f} M")
    if args.table:
        write_table(args.table, table, " ".join(sys.argv[1:]))
    return 0


def _machine() -> str:
    model = ""
    try:
        with open("/proc/cpuinfo") as fh:
            model = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), "")
    except OSError:
        pass
    return f"{model or 'unknown CPU'}, {os.cpu_count()} cores"


def write_table(path: str, rows: list[str], argv: str) -> None:
    """Put ``rows`` under a header (machine, date, commit, command) between FILE's markers."""
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    head = [f"Measured {time.strftime('%Y-%m-%d')} on {_machine()}, commit {commit or 'unknown'}: "
            f"`python benchmarks/bench_step.py {argv}`. Rates are the median of the timed blocks (slowest-fastest).",
            "", "| threading | model | dx [mm] | particles | us/step | M particle-steps/s |", "|---|---|---|---|---|---|"]
    import re

    text = open(path).read()
    m = re.search(r"^<!-- bench:start -->$.*?^<!-- bench:end -->$", text, flags=re.M | re.S)
    if m is None:
        raise SystemExit(f"--table {path}: the file has no <!-- bench:start --> ... <!-- bench:end --> lines "
                         "to write between")
    table = "\n".join(["<!-- bench:start -->", *head, *rows, "<!-- bench:end -->"])
    with open(path, "w") as fh:
        fh.write(text[:m.start()] + table + text[m.end():])


if __name__ == "__main__":
    sys.exit(main())
