"""``evapsph paper``: every numerical experiment of the paper, each of its figures
written by the program, and a report that sets our numbers beside the paper's.

=========  ==============================================  ===========================
figure     experiment                                      full / ``--quick``
=========  ==============================================  ===========================
3, 4       square drop, hyperbolic and quintic kernels     5 ms / 1 ms
5          coalescence of two drops                        5 ms / 1 ms
7, 8       single drop at n = 2401, 3721, 6561, 14641      3 s / 2 ms (moving)
9-13       single drop at n = 3721 (from the study above)  3 s / 2 ms
14-16      two drops at C = 2, 3, 6, 8, 9, 10 and the      0.1 s moving / 0.1 s frozen
           single drop in the C = 10 box                   transport at dx = 0.05 mm
=========  ==============================================  ===========================

The full version is the paper's: hours of computing (the 3 s runs take ~6 million
steps). ``--quick`` keeps every figure but shortens the runs; its interacting-drop
study uses the frozen mode (heat and mass transfer without motion), which is what
sets the drops' interaction through the vapour field. Each run lands in
``OUT/runs/<name>``, the two studies are sweeps (:mod:`evapsph.sweep`) in
``OUT/study_resolution`` and ``OUT/study_spacing``; every run can be resumed or
re-plotted like any run, and running the command again skips what is complete.
"""
from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import numpy as np

from .output import atomic_write_text, load
from .runner import run

RESOLUTIONS = {2401: 5e-5, 3721: 4e-5, 6561: 3e-5, 14641: 2e-5}
SPACINGS = (2, 3, 6, 8, 9, 10)
PAPER_SMALLEST_C = 8  # "when C > 8, the influence between the interacting droplets can be ignored"
#: end times [s] of the capillary cases, the single-drop runs and the interacting drops
FULL = {"capillary": 5e-3, "evaporation": 3.0, "interacting": 0.1}
QUICK = {"capillary": 1e-3, "evaporation": 2e-3, "interacting": 0.1}


def _run(case, out, sets, end, quiet):
    path = out / "runs" / (case if not sets else case + "_" + "_".join(s.split("=")[0].split(".")[-1] + "-" +
                                                                     s.split("=")[1] for s in sets))
    if (path / "status.txt").exists():
        status = load(path).status
        if status == "complete":
            return load(path)
        if status in ("running", "interrupted") and (path / "checkpoint.h5").exists():
            return run(None, path, resume=True, progress=not quiet)
    return run(case, path, overrides=sets, end_time=end, progress=not quiet, force=True)


def _copy(src: Path, dst: Path) -> Path:
    tmp = dst.with_name(dst.stem + ".tmp" + dst.suffix)
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)
    return dst


def paper(out: "str | Path" = "paper", quick: bool = False, quiet: bool = False) -> Path:
    """Run the paper's experiments and write its figures and ``report.md`` into ``out``."""
    from .plotting import compare_figures, initial_distributions

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    lines = ["# The paper's experiments, reproduced by evapsph", "",
             f"`evapsph paper{' --quick' if quick else ''}`. Our numbers beside the paper's "
             "(Xiao et al. 2023); every number of ours was measured by this run.", ""]
    ends = QUICK if quick else FULL
    cap_end = ends["capillary"]
    # --- section 4.1: capillary cases
    lines += ["## Section 4.1: surface tension", "", "| figure | case | max/min radius at end | paper |",
              "|---|---|---|---|"]
    from . import diagnostics as dg

    for fig, case in (("fig03", "square-droplet"), ("fig04", "square-droplet-quintic"),
                      ("fig05", "droplet-coalescence")):
        data = _run(case, out, [], cap_end, quiet)
        f = data.frame(-1)
        rnd = dg.roundness(f["x"], f["phase"], f["m"], data.config.domain.dx, rho=f["rho"])
        _copy(data.path / "figures" / "phase.png", out / f"{fig}_{case}.png")
        lines.append(f"| {fig[3:].lstrip('0')} | {case} | {rnd:.3f} (t = {f['t'] * 1e3:.3g} ms) | round at 5 ms |")
    # --- section 4.2: resolution study and the single drop
    ev_end = ends["evaporation"]
    from .sweep import run_name, sweep

    dxs = [repr(dx) for dx in RESOLUTIONS.values()]
    sweep("single-evaporation", ["domain.dx=" + ",".join(dxs)], out / "study_resolution", end_time=ev_end,
          log=lambda msg: None)
    study = [(n, load(out / "study_resolution" / run_name([("domain.dx", d)]))) for n, d in zip(RESOLUTIONS, dxs)]
    initial_distributions([d for _, d in study], [f"n = {n}" for n, _ in study], out / "fig07_resolutions.png")
    paths = compare_figures([d for _, d in study], out / "study_resolution" / "comparison",
                            [f"n = {n}" for n, _ in study])
    _copy(paths[0], out / "fig08_resolution_liquid_mass.png")
    finals = np.array([d.history["liquid_mass"][-1] / d.history["liquid_mass"][0] for _, d in study])
    spread = float(finals.max() - finals.min()) / float(finals.mean())
    lost = 1.0 - finals
    lost_spread = float(lost.max() - lost.min()) / float(lost.mean())
    lines += ["", "## Section 4.2: single drop", "",
              f"Resolution study (Figs. 7, 8), liquid mass / initial at t = {ev_end:g} s: "
              + ", ".join(f"n = {n}: {v:.6f}" for (n, _), v in zip(study, finals))
              + f"; spread {spread * 100:.3g} % of the liquid mass, {lost_spread * 100:.3g} % of the evaporated mass "
              "(the paper: the curves 'almost coincide').", ""]
    single = dict(study)[3721]
    names = {"phase.png": "fig09_single_drop.png", "temperature.png": "fig10_temperature.png",
             "vapour.png": "fig11_vapour_mass_fraction.png", "gas_mass.png": "fig12_gas_particle_mass.png",
             "d2.png": "fig13_d2_against_time.png"}
    for src, dst in names.items():
        _copy(single.path / "figures" / src, out / dst)
    h = single.history
    lines += [f"Single drop (Figs. 9-13) at t = {h['t'][-1]:g} s: d^2/d0^2 = {h['d2'][-1] / h['d2'][0]:.5f}, "
              f"liquid T {h['liquid_T_min'][-1]:.2f}-{h['liquid_T_max'][-1]:.2f} K, surface T "
              f"{np.nanmin(h['interface_T_min']):.2f}-{np.nanmax(h['interface_T_max']):.2f} K. "
              "The paper: surface T from 353 K to 321 K over 2.4 s, evaporation time between the 3D D^2-law "
              "lifetimes 4.2835 s and 24.0503 s. Our lines on Fig. 13 add the 2D law, the right reference "
              "for a 2D run (see docs/theory.md).", ""]
    # --- interacting drops
    inter_end = ends["interacting"]
    frozen = ["evaporation.frozen=true", "domain.dx=5e-05"] if quick else []
    sweep("interacting-evaporation", ["drop_row.spacing_ratio=" + ",".join(str(C) for C in SPACINGS)],
          out / "study_spacing", base=frozen, end_time=inter_end, log=lambda msg: None)
    runs = [load(out / "study_spacing" / run_name([("drop_row.spacing_ratio", str(C))])) for C in SPACINGS]
    labels = [f"C = {C}" for C in SPACINGS]
    ref = _run("interacting-evaporation", out, frozen + ["drop_row.count=1", "drop_row.spacing_ratio=10",
                                                         "drop_row.box_spacing_ratio=10"], inter_end, quiet)
    paths = compare_figures(runs + [ref], out / "study_spacing" / "comparison", labels + ["single, C = 10 box"])
    _copy(paths[1], out / "fig16_evaporated_mass_vs_C.png")
    from .plotting import snapshot_grid

    # the paper shows C = 2, 7, 10 in Figs. 14-15, but 7 is not in its study: we show 6
    pick = [runs[0], runs[SPACINGS.index(6)], runs[-1], ref]
    snapshot_grid(pick, ["C = 2", "C = 6", "C = 10", "single"], "T", out / "fig14_temperature_vs_C.png", "T [K]")
    snapshot_grid(pick, ["C = 2", "C = 6", "C = 10", "single"], "Y", out / "fig15_vapour_vs_C.png", "Y")
    m_ref = (ref.history["liquid_mass"][0] - ref.history["liquid_mass"][-1])
    ratios = [float((r.history["liquid_mass"][0] - r.history["liquid_mass"][-1]) / 2 / m_ref) for r in runs]
    within = [C for C, q in zip(SPACINGS, ratios) if abs(q - 1) <= 0.02]
    smallest = min(within) if within else None
    lines += ["## Section 4.2: interacting drops", "",
              f"Evaporated mass per drop at t = {inter_end:g} s over the single drop's"
              f"{' (frozen transport, dx = 0.05 mm)' if quick else ''}:", "",
              "| C | " + " | ".join(str(C) for C in SPACINGS) + " |", "|---|" + "---|" * len(SPACINGS),
              "| ratio | " + " | ".join(f"{q:.4f}" for q in ratios) + " |", "",
              f"Smallest C within 2 % of the single drop: {smallest if smallest else 'none of those run'}; "
              f"the paper: C > {PAPER_SMALLEST_C}. Note that in 2D the box matters: every run keeps 2 mm "
              "to the walls, so the box grows with C.", ""]
    lines += [f"Total time {time.perf_counter() - t0:.0f} s.", ""]
    report = out / "report.md"
    atomic_write_text(report, "\n".join(lines))
    return report
