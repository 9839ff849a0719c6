"""Benchmark: cost of the whole SPH step on the square-droplet case.

Runs the paper's resolution (dx = 0.04 mm, 60 x 60 fluid particles + walls) and 4x the
particles (dx = 0.02 mm), and prints particle-steps per second for the whole step
(neighbour list, colour, normals, curvature, forces, continuity, XSPH, integration,
Shepard), counting every particle the step touches (fluid and wall).

    python benchmarks/bench_step.py [--steps 400] [--layers all|omp-spin|omp-passive|workqueue]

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

LAYERS = {
    "omp-spin": {"NUMBA_THREADING_LAYER": "omp", "GOMP_SPINCOUNT": "100000"},
    "omp-passive": {"NUMBA_THREADING_LAYER": "omp", "OMP_WAIT_POLICY": "passive"},
    "workqueue": {"NUMBA_THREADING_LAYER": "workqueue"},
}
TARGET = 2.5e6


def measure(dx: float, steps: int) -> dict:
    from evapsph.config import load_config
    from evapsph.solver import Simulation

    sim = Simulation(load_config("square-droplet", [f"domain.dx={dx!r}"]))
    for _ in range(20):  # JIT and first neighbour build
        sim.step()
    r0 = sim.neighbours.rebuilds
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step()
    el = time.perf_counter() - t0
    n = sim.state.n
    n_fluid = int((sim.state.phase != 2).sum())
    return {"dx": dx, "particles": n, "fluid_particles": n_fluid, "steps": steps,
            "seconds_per_step": el / steps, "particle_steps_per_s": n * steps / el,
            "fluid_particle_steps_per_s": n_fluid * steps / el,
            "neighbour_rebuilds_per_step": (sim.neighbours.rebuilds - r0) / steps}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--layers", default="all")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps([measure(4e-5, args.steps), measure(2e-5, max(args.steps // 4, 50))]))
        return 0
    layers = list(LAYERS) if args.layers == "all" else args.layers.split(",")
    print(f"evapsph step benchmark, square-droplet, {os.cpu_count()} cores; target {TARGET / 1e6:.1f} M particle-steps/s"
          " at the paper's resolution")
    print(f"{'threading':12s} {'dx [mm]':>8s} {'particles':>9s} {'us/step':>9s} {'M p-steps/s':>12s} "
          f"{'(fluid only)':>12s} {'rebuilds/step':>13s} {'vs paper res':>12s}")
    for name in layers:
        env = {k: v for k, v in os.environ.items()
               if k not in ("NUMBA_THREADING_LAYER", "GOMP_SPINCOUNT", "OMP_WAIT_POLICY")}
        env.update(LAYERS[name])
        out = subprocess.run([sys.executable, __file__, "--child", "1", "--steps", str(args.steps)],
                             env=env, capture_output=True, text=True, check=True)
        rows = json.loads(out.stdout.strip().splitlines()[-1])
        base = rows[0]["particle_steps_per_s"]
        for r in rows:
            print(f"{name:12s} {r['dx'] * 1e3:8.3f} {r['particles']:9d} {r['seconds_per_step'] * 1e6:9.0f} "
                  f"{r['particle_steps_per_s'] / 1e6:12.2f} {r['fluid_particle_steps_per_s'] / 1e6:12.2f} "
                  f"{r['neighbour_rebuilds_per_step']:13.3f} {r['particle_steps_per_s'] / base:12.2f}")
        verdict = "meets" if base >= TARGET else "misses"
        print(f"{'':12s} -> {verdict} the {TARGET / 1e6:.1f} M target at the paper's resolution "
              f"({base / TARGET:.2f} x target)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
