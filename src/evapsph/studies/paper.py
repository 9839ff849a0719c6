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
spheres    the interacting drops and the single drop as    as the planar ones
           spheres (the axisymmetric mode, beyond the
           paper): against the 3D law and Kelvin's images
=========  ==============================================  ===========================

The full version is the paper's, with the evaporation cases' clock K
(:mod:`evapsph.engine.clock`): at K = 1 the 3 s runs take ~6 million steps (hours); the clock
divides that by K. ``--quick`` keeps every figure but shortens the runs; its interacting-drop
study uses the frozen mode (heat and mass transfer without motion), which is what
sets the drops' interaction through the vapour field. Each run lands in
``OUT/runs/<name>``, the two studies are sweeps (:mod:`evapsph.studies.sweep`) in
``OUT/study_resolution`` and ``OUT/study_spacing``; every run can be resumed or
re-plotted like any run, and running the command again skips what is complete.
"""
from __future__ import annotations

import math
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from evapsph.io.output import atomic_write_text, load, wait_for_run
from evapsph.driver.runner import run

RESOLUTIONS = {2401: 5e-5, 3721: 4e-5, 6561: 3e-5, 14641: 2e-5}
SPACINGS = (2, 3, 6, 8, 9, 10)
PAPER_SMALLEST_C = 8  # "when C > 8, the influence between the interacting droplets can be ignored"
#: end times [s] of the capillary cases, the single-drop runs and the interacting drops
FULL = {"capillary": 5e-3, "evaporation": 3.0, "interacting": 0.1}
QUICK = {"capillary": 1e-3, "evaporation": 2e-3, "interacting": 0.1}


def _run(case, out, sets, end, quiet):
    path = out / "runs" / (case if not sets else case + "_" + "_".join(s.split("=")[0].split(".")[-1] + "-" +
                                                                     s.split("=")[1] for s in sets))
    return _run_at(case, path, sets, end, quiet)


def _not_complete(runs) -> list[str]:
    """Report lines for the runs of a study that did not complete (empty if all did)."""
    bad = [(label, d) for label, d in runs if d.status != "complete"]
    if not bad:
        return []
    return ["Not every run of this study completed, so its figures and numbers are not given:", ""] + [
        f"- {label}: {d.status}" + (f", {d.message}" if d.message else "") for label, d in bad]


class Wall(float):
    """A run's wall time [s], with ``untimed``: the steps its ``timing.json`` does not cover
    (a segment killed before it recorded its time), 0 where it covers them all."""

    untimed: int = 0
    steps: int = 0


def _wall(data) -> Wall:
    """The run's wall time from its ``timing.json`` (NaN if it wrote none), and how many of
    its history's steps no segment timed."""
    timing = data.timing
    w = Wall(timing.get("wall_s", float("nan")))
    steps = data.history.get("step")
    if timing and steps is not None and len(steps):
        w.steps = int(steps[-1])
        w.untimed = max(0, w.steps - int(timing.get("steps", 0)))
    return w


#: the paper's quantitative statements on the single drop (section 4.2)
PAPER_SURFACE_T = (353.0, 321.0, 2.4)      # from [K], to [K], over [s]
PAPER_LIFETIMES_3D = (4.2835, 24.0503)     # the 3D D^2-law lifetimes of its Fig. 13 [s]


def statements(single) -> list[str]:
    """The paper's statements on the single drop beside ours (a markdown table): the surface
    temperature, d^2 against the paper's two 3D D^2-law lifetimes, and the lifetimes of the
    quasi-steady reference at the extreme surface temperatures: the 2D drop in its box
    (planar runs) or the sphere in its far field (axisymmetric runs)."""
    from evapsph.theory import solutions as th
    from evapsph.physics.saturation import Saturation

    cfg, h = single.config, single.history
    liq, gas = cfg.liquid, cfg.gas
    t, Ts = h["t"], h["interface_T_mean"]
    ok = np.isfinite(Ts)
    i_lo = int(np.argmin(np.where(ok, Ts, np.inf)))
    T_hi, T_lo = float(np.nanmax(Ts[1:])) if Ts.size > 1 else float("nan"), float(Ts[i_lo])
    k24 = int(np.argmin(np.abs(t - PAPER_SURFACE_T[2])))
    d2 = h["d2"] / h["d2"][0]
    t_end = float(t[-1])
    sat = Saturation.from_config(cfg)
    R0 = math.sqrt(h["d2"][0]) / 2
    if cfg.domain.geometry == "axisymmetric":
        R_inf = cfg.domain.far_field_radius or math.inf
        where = (f"the quasi-steady sphere in its far field (R_inf = {R_inf * 1e3:g} mm)" if math.isfinite(R_inf)
                 else "the quasi-steady sphere in unbounded gas")
        life = [th.lifetime_sphere(R0, R_inf, liq.rho, gas.rho, gas.D, float(sat(T)), gas.Y0) for T in (T_hi, T_lo)]
        head = ["| statement | paper | evapsph (sphere) |", "|---|---|---|"]
        life_row = f"| lifetime of {where} at the extreme surface temperatures | - |"
    else:
        R_inf = th.conformal_radius_square(min(cfg.domain.width, cfg.domain.height))
        life = [th.lifetime_2d(R0, R_inf, liq.rho, gas.rho, gas.D, float(sat(T)), gas.Y0) for T in (T_hi, T_lo)]
        head = ["| statement | paper | evapsph |", "|---|---|---|"]
        life_row = "| 2D lifetimes in this box at the extreme surface temperatures | - |"
    return head + [
        f"| surface temperature over the run | {PAPER_SURFACE_T[0]:g} K falling to {PAPER_SURFACE_T[1]:g} K over "
        f"{PAPER_SURFACE_T[2]:g} s | mean surface T {T_hi:.1f} K (after the first row) falling to {T_lo:.1f} K "
        f"(at {t[i_lo]:.3g} s); {Ts[k24]:.1f} K at {t[k24]:.3g} s |",
        f"| d^2/d0^2 at {t_end:g} s | between the 3D D^2 laws: {max(0.0, 1 - t_end / PAPER_LIFETIMES_3D[0]):.3f} "
        f"(lifetime {PAPER_LIFETIMES_3D[0]:g} s) and {max(0.0, 1 - t_end / PAPER_LIFETIMES_3D[1]):.3f} "
        f"({PAPER_LIFETIMES_3D[1]:g} s) | {d2[-1]:.4f} |",
        f"{life_row} {life[0]:.2f} s at {T_hi:.1f} K, {life[1]:.2f} s at {T_lo:.1f} K; our d^2 extrapolated "
        f"linearly from the last half: {_extrapolated_lifetime(t, d2):.2f} s |", *_reference_row(single, d2), ""]


def _reference_row(single, d2) -> list[str]:
    """The 1D transient reference of the same drop (docs/theory.md) beside our d^2 at the end."""
    from evapsph.io.plotting import run_reference

    ref = run_reference(single)
    if ref is None:
        return []
    r2 = ref["d2"] / ref["d2"][0]
    return [f"| the 1D transient reference of this drop (`evapsph reference`) at {ref['t'][-1]:g} s | - | "
            f"d^2/d0^2 {r2[-1]:.4f} ({d2[-1] - r2[-1]:+.4f} of d0^2 ours less its), surface T "
            f"{ref['interface_T_mean'][-1]:.1f} K, liquid {ref['liquid_T_mean'][-1]:.1f} K |",
            _quasi_steady_row(single.config, ref)]


def quasi_steady_ratio(cfg, ref) -> np.ndarray:
    """The 1D reference's mass flux over the quasi-steady flux at its own radius and surface
    vapour fraction at each of its times (the cylinder in the box's equivalent circle for a
    planar case, the sphere in its far field for an axisymmetric one): how far from
    quasi-steady the transient drop is."""
    from evapsph.theory import solutions as th

    gas = cfg.gas
    if cfg.domain.geometry == "axisymmetric":
        R_inf = cfg.domain.far_field_radius or math.inf

        def flux(R, Y):
            return th.rate_sphere(R, R_inf, gas.rho, gas.D, Y, gas.Y0) / (4.0 * math.pi * R * R)
    else:
        R_inf = cfg.domain.far_field_radius or th.conformal_radius_square(min(cfg.domain.width, cfg.domain.height))

        def flux(R, Y):
            return th.rate_2d(R, R_inf, gas.rho, gas.D, Y, gas.Y0) / (2.0 * math.pi * R)
    qs = np.array([flux(R, Y) if np.isfinite(Y) else np.nan
                   for R, Y in zip(ref["equivalent_radius"], ref["interface_Y_mean"])])
    return ref["mass_flux"] / qs


#: what the quasi-steady row of the statements measures
QUASI_STEADY_NOTE = ("The quasi-steady row compares the transient reference with the quasi-steady law at its own "
                     "radius and surface vapour fraction: above 1, the vapour field is still building up, steeper "
                     "at the surface than its steady profile; below 1, the surface has cooled and its Y_s fallen "
                     "faster than the vapour field around it relaxes. Where it is within 1 %, the d^2 law's "
                     "quasi-steady picture holds at the drop's instantaneous surface state.")


def _quasi_steady_row(cfg, ref) -> str:
    """How far from quasi-steady the reference drop is, and from when it is within 1 %."""
    t, ratio = ref["t"], quasi_steady_ratio(cfg, ref)
    at = [(tt, ratio[int(np.argmin(np.abs(t - tt)))]) for tt in (0.01, 0.1, 1.0, float(t[-1])) if tt <= t[-1]]
    off = np.flatnonzero(~(np.abs(ratio - 1.0) <= 0.01))
    since = (f"within 1 % from {t[off[-1] + 1]:.3g} s on" if off.size == 0 or off[-1] + 1 < t.size
             else "not within 1 % by the end")
    return ("| how far from quasi-steady: the reference's mass flux over the quasi-steady flux at its own radius and "
            "surface Y | - | " + ", ".join(f"{r:.4f} at {tt:g} s" for tt, r in at) + f"; {since} |")


def _extrapolated_lifetime(t: np.ndarray, d2: np.ndarray) -> float:
    """Where a straight line through d^2/d0^2 over the run's second half reaches zero."""
    sel = t >= 0.5 * t[-1]
    if sel.sum() < 2:
        return float("nan")
    slope, icpt = np.polyfit(t[sel], d2[sel], 1)
    return float(-icpt / slope) if slope < 0 else float("inf")


def _spacing_study(case: str, out: Path, study: str, base: list[str], end: float, pool: dict, quiet: bool,
                   rep: "_Report", tag: str) -> dict:
    """The paper's C study of ``case`` (a [drop_row] case): a sweep over SPACINGS in
    ``out/study`` and the single drop in the C = 10 box; the evaporated mass per drop over
    the single drop's at the end, the smallest C from which every larger spacing is within
    2 % of it, and the comparison figures (evaporated mass, T and Y snapshots)."""
    from evapsph.io.plotting import compare_figures, snapshot_grid
    from evapsph.studies.sweep import run_name, sweep

    sweep(case, ["drop_row.spacing_ratio=" + ",".join(str(C) for C in SPACINGS)], out / study, base=base,
          end_time=end, **pool, log=lambda msg: None)
    runs = [load(out / study / run_name([("drop_row.spacing_ratio", str(C))])) for C in SPACINGS]
    rep.walls += [(f"two {tag}drops, C = {C}", _wall(r)) for C, r in zip(SPACINGS, runs)]
    failed = _not_complete([(f"C = {C}", r) for C, r in zip(SPACINGS, runs)])
    if failed:
        return {"failed": failed}
    ref = _run(case, out, base + ["drop_row.count=1", "drop_row.spacing_ratio=10", "drop_row.box_spacing_ratio=10"],
               end, quiet)
    rep.walls.append((f"single {tag}drop in the C = 10 box", _wall(ref)))
    if ref.status != "complete":
        return {"failed": _not_complete([("single drop in the C = 10 box", ref)])}
    labels = [f"C = {C}" for C in SPACINGS]
    paths = compare_figures(runs + [ref], out / study / "comparison", labels + ["single, C = 10 box"])
    # the paper shows C = 2, 7, 10 in Figs. 14-15, but 7 is not in its study: we show 6
    mid = SPACINGS.index(6) if 6 in SPACINGS else len(SPACINGS) // 2
    pick = [runs[0], runs[mid], runs[-1], ref]
    names = [f"C = {SPACINGS[0]}", f"C = {SPACINGS[mid]}", f"C = {SPACINGS[-1]}", "single"]
    grids = [snapshot_grid(pick, names, "T", out / study / "comparison" / "temperature_vs_C.png", "T [K]"),
             snapshot_grid(pick, names, "Y", out / study / "comparison" / "vapour_vs_C.png", "Y")]
    m_ref = ref.history["liquid_mass"][0] - ref.history["liquid_mass"][-1]
    ratios = [float((r.history["liquid_mass"][0] - r.history["liquid_mass"][-1]) / 2 / m_ref) for r in runs]
    smallest = None
    for C, q in reversed(list(zip(SPACINGS, ratios))):
        if abs(q - 1) > 0.02:
            break
        smallest = C
    return {"failed": [], "ratios": ratios, "smallest": smallest, "figures": [paths[1], *grids],
            "K": runs[0].config.evaporation.acceleration}


def _spheres(out: Path, rep: "_Report", ends: dict, quick: bool, quiet: bool, pool: dict, planar: dict) -> None:
    """The paper's evaporation experiments with the drops as spheres (the axisymmetric
    mode): the C study beside the planar one, then the single sphere over the paper's
    3 s against the 3D D^2 law."""
    from evapsph.theory.solutions import two_sphere_rate_ratio

    inter_end, ev_end = ends["interacting"], ends["evaporation"]
    frozen = ["evaporation.frozen=true", "domain.dx=5e-05"] if quick else []
    lines = ["## Beyond the paper: the drops as spheres", "",
             "The same experiments in the axisymmetric mode (`[domain] geometry = \"axisymmetric\"`): each drop "
             "is a sphere on the axis, so its evaporation follows the 3D law the paper compares with.", ""]
    study = _spacing_study("interacting-evaporation-axisymmetric", out, "study_spacing_spheres", frozen, inter_end,
                           pool, quiet, rep, "spherical ")
    if study["failed"]:
        lines += ["### Interacting spheres", "", *study["failed"], ""]
    else:
        _copy(study["figures"][0], out / "spheres_evaporated_mass_vs_C.png")
        _copy(study["figures"][1], out / "spheres_temperature_vs_C.png")
        planar_row = (["| planar drops (above) | " + " | ".join(f"{q:.4f}" for q in planar["ratios"]) + " |"]
                      if not planar["failed"] else [])
        lines += ["### Interacting spheres", "",
                  f"Evaporated mass per sphere at t = {inter_end:g} s (K = {study['K']:g}) over the single sphere's in "
                  f"the C = 10 box{' (frozen transport, dx = 0.05 mm)' if quick else ''}, beside the planar drops "
                  "and the steady ratio of two spheres in unbounded gas (Kelvin's images, "
                  "`theory.two_sphere_rate_ratio`; the box and the start, when neither drop feels the other, both "
                  "raise the measured ratio toward 1):", "",
                  "| C | " + " | ".join(str(C) for C in SPACINGS) + " |", "|---|" + "---|" * len(SPACINGS),
                  "| spheres | " + " | ".join(f"{q:.4f}" for q in study["ratios"]) + " |", *planar_row,
                  "| two spheres, unbounded, steady | " + " | ".join(f"{two_sphere_rate_ratio(C):.4f}" for C in SPACINGS)
                  + " |", "",
                  f"Smallest C within 2 % of the single sphere: "
                  f"{study['smallest'] if study['smallest'] else 'none of those run'} (the paper's planar drops: "
                  f"C > {PAPER_SMALLEST_C}).", ""]
    rep.add("spheres", lines + ["### The single sphere", "", "Running.", ""])
    single = _run("single-evaporation-axisymmetric", out, [], ev_end, quiet)
    rep.walls.append(("single sphere", _wall(single)))
    lines += ["### The single sphere", ""]
    if single.status != "complete":
        lines += _not_complete([("single sphere", single)])
    h = single.history
    if len(h.get("t", ())) > 1:
        for src, dst in (("d2.png", "spheres_d2_against_time.png"), ("temperature.png", "spheres_temperature.png"),
                         ("phase.png", "spheres_single_drop.png")):
            if (single.path / "figures" / src).exists():
                _copy(single.path / "figures" / src, out / dst)
        lines += [f"The paper's drop as a sphere (R = 0.3 mm, K = {single.config.evaporation.acceleration:g}) at "
                  f"t = {h['t'][-1]:.3g} s: d^2/d0^2 = {h['d2'][-1] / h['d2'][0]:.5f}, liquid T "
                  f"{h['liquid_T_min'][-1]:.2f}-{h['liquid_T_max'][-1]:.2f} K. Figures: spheres_d2_against_time.png "
                  "(with the 3D law at the extreme surface temperatures), spheres_temperature.png.", "",
                  *statements(single)]
    rep.add("spheres", lines)

def _copy(src: Path, dst: Path) -> Path:
    tmp = dst.with_name(dst.stem + ".tmp" + dst.suffix)
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)
    return dst


def _spreads(fractions) -> tuple[float, float]:
    """Spread (max - min over mean) of liquid-mass fractions and of the evaporated
    fractions 1 - f (nan when nothing evaporated)."""
    v = np.asarray(fractions, dtype=float)
    lost = 1.0 - v
    return (float(v.max() - v.min()) / float(v.mean()),
            float(lost.max() - lost.min()) / float(lost.mean()) if lost.mean() > 0 else math.nan)


def _resolution_so_far(study, out: Path) -> list[str]:
    """The resolution curves as far as every run has come (a study that outlasts a session
    shows its progress): Fig. 8 so far and the spread at the time all runs have reached."""
    from evapsph.io.plotting import compare_figures

    have = [(n, d) for n, d in study if len(d.history.get("t", ())) > 1]
    if len(have) < 2:
        return []
    t_common = min(float(d.history["t"][-1]) for _, d in have)
    vals = []
    for n, d in have:
        h = d.history
        vals.append((n, float(np.interp(t_common, h["t"], h["liquid_mass"] / h["liquid_mass"][0]))))
    paths = compare_figures([d for _, d in have], out / "study_resolution" / "comparison", [f"n = {n}" for n, _ in have])
    _copy(paths[0], out / "fig08_resolution_liquid_mass_so_far.png")
    spread, lost_spread = _spreads([q for _, q in vals])
    reached = ", ".join(f"n = {n}: {float(d.history['t'][-1]):.3g} s" for n, d in have)
    return [f"So far (runs reached {reached}), liquid mass / initial at t = {t_common:.3g} s, the time every run "
            "has reached: " + ", ".join(f"n = {n}: {q:.6f}" for n, q in vals)
            + f"; spread {spread * 100:.3g} % of the liquid mass"
            + (f", {lost_spread * 100:.3g} % of the evaporated mass" if math.isfinite(lost_spread) else "")
            + ". Figure: fig08_resolution_liquid_mass_so_far.png.", ""]


def _run_at(case, path: Path, sets, end, quiet):
    """Run (or resume, or reuse) ``case`` in ``path``; a complete run stopped before its
    figures were drawn gets them now. A run going on in ``path`` (another process) is
    waited for first."""
    wait_for_run(path)
    if (path / "status.txt").exists():
        status = load(path).status
        if status == "complete":
            if not (path / "figures" / "phase.png").exists():
                from evapsph.io.plotting import run_figures

                run_figures(path)
            return load(path)
        if status in ("running", "interrupted") and (path / "checkpoint.h5").exists():
            return run(None, path, resume=True, progress=not quiet)
    return run(case, path, overrides=sets, end_time=end, progress=not quiet, force=True)


def _start_longest(case: str, path: Path, sets: list[str], end: float, workers: int):
    """With ``workers`` >= 2, start the paper's longest run (the finest resolution) at once
    in its own process on cores / workers threads, and take those threads from this
    process's runs; the resolution study finds it running (it waits for it last) or done.
    Returns (thread, this process's threads before, the cores left to the sweeps) or None.

    The sweeps' bound goes to :func:`sweep` as ``cores``, not through NUMBA_NUM_THREADS:
    Numba re-reads that variable at every compilation and refuses a value other than the
    thread count it launched with."""
    import threading

    import numba

    from evapsph.io.output import run_in_use
    from evapsph.studies.sweep import run_status, run_task

    if workers < 2 or run_status(path) == "complete" or run_in_use(path):
        return None
    cores = int(os.environ.get("NUMBA_NUM_THREADS", 0)) or os.cpu_count() or 1
    take = max(1, cores // workers)
    task = threading.Thread(target=run_task, args=(case, sets, str(path), end), kwargs={"threads": take},
                            name="evapsph-longest", daemon=True)
    task.start()
    while task.is_alive() and not run_in_use(path) and run_status(path) != "complete":
        time.sleep(0.2)  # until the run holds its directory: nothing else may start there
    before = numba.get_num_threads()
    numba.set_num_threads(max(1, before - take))
    return task, before, max(1, cores - take)


def _finish_longest(longest, wait: bool = True) -> None:
    """Give this process its threads back, however the paper ended,
    after waiting for the longest run started by :func:`_start_longest` if ``wait`` (not
    on an error or a stop: that run then ends with this process, resumable)."""
    if longest is None:
        return
    import numba

    task, threads, _ = longest
    if wait:
        task.join()
    numba.set_num_threads(threads)


class _Report:
    """``report.md``, rewritten as each section completes: a paper run that is stopped
    leaves the sections it finished (and says which are still to come)."""

    ORDER = ("capillary", "single", "interacting", "resolution", "spheres")
    TITLES = {"capillary": "Section 4.1: surface tension", "single": "Section 4.2: single drop",
              "interacting": "Section 4.2: interacting drops", "resolution": "Section 4.2: resolution study",
              "spheres": "Beyond the paper: the drops as spheres"}

    def __init__(self, out: Path, header: list[str], log=None):
        self.path = out / "report.md"
        self.log = log  # hears a line as each section is written
        self.header = header
        self.sections: dict[str, list[str]] = {}
        self.walls: list[tuple[str, Wall]] = []
        self.t0 = time.perf_counter()

    def add(self, name: str, lines: list[str]) -> None:
        self.sections[name] = lines
        self.write()
        if self.log:
            done = sum(n in self.sections for n in self.ORDER)
            spent = time.perf_counter() - self.t0
            self.log(f"[{done}/{len(self.ORDER)}] {self.TITLES[name]}: written to {self.path} "
                     f"({spent / 60:.1f} min so far)")

    def write(self) -> Path:
        lines = list(self.header)
        for name in self.ORDER:
            if name in self.sections:
                lines += self.sections[name]
        todo = [self.TITLES[n] for n in self.ORDER if n not in self.sections]
        if todo:
            lines += ["## Still running", "", "Not finished when this report was written (run `evapsph paper` "
                      "again to resume them): " + "; ".join(todo) + ".", ""]
        lines += ["## Wall time of each experiment", "", "| experiment | wall [s] |", "|---|---|"]
        lines += [(f"| {name} | at least {w:.0f} ({w.untimed} of its {w.steps} steps were run by segments killed "
                   "before they recorded their time) |") if getattr(w, "untimed", 0) else f"| {name} | {w:.0f} |"
                  for name, w in self.walls]
        total = sum(w for _, w in self.walls if np.isfinite(w))
        short = any(getattr(w, "untimed", 0) for _, w in self.walls)
        lines += [f"| all runs | {'at least ' if short else ''}{total:.0f} ({total / 3600:.2f} h) |", "",
                  f"This invocation took {time.perf_counter() - self.t0:.0f} s (runs that were complete are "
                  "skipped).", ""]
        atomic_write_text(self.path, "\n".join(lines))
        return self.path


def paper(out: "str | Path" = "paper", quick: bool = False, quiet: bool = False, workers: int = 1,
          log=None) -> Path:
    """Run the paper's experiments and write its figures and ``report.md`` into ``out``.

    The order is the cost's: the capillary cases, the single drop at n = 3721 (Figs. 9-13),
    the interacting drops, then the resolution study, whose finest run is the longest;
    ``report.md`` is rewritten after each (``log`` hears a line then). ``workers`` runs that many runs at once (each
    with cores / workers threads); with two or more, the longest run (the finest
    resolution) starts at once in its own process beside everything else, and the studies
    get the other workers."""
    from evapsph.analysis import diagnostics as dg
    from evapsph.config import load_config
    from evapsph.io.plotting import compare_figures, initial_distributions
    from evapsph.studies.sweep import run_name, sweep

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    K = load_config("single-evaporation").evaporation.acceleration
    rep = _Report(out, ["# The paper's experiments, reproduced by evapsph", "",
                        f"`evapsph paper{' --quick' if quick else ''}`. Our numbers beside the paper's "
                        "(Xiao et al. 2023); every number of ours was measured by this run. Each evaporation "
                        "experiment states its evaporation clock K (docs/user-guide.md, \"The evaporation clock\"; "
                        f"the cases' default is K = {K:g}); every time below is physical time. Wall times are "
                        "this machine's, summed over a run's segments.", ""], log)
    ends = QUICK if quick else FULL
    cap_end = ends["capillary"]
    ev_end = ends["evaporation"]
    dxs = [repr(dx) for dx in RESOLUTIONS.values()]
    study_dir = out / "study_resolution"
    finest = min(dxs, key=float)
    longest = _start_longest("single-evaporation", study_dir / run_name([("domain.dx", finest)]),
                             [f"domain.dx={finest}"], ev_end, workers)
    # the sweeps' workers and cores beside it
    pool = {"workers": workers} if longest is None else {"workers": workers - 1, "cores": longest[2]}
    try:
        # --- section 4.1: capillary cases
        lines = ["## Section 4.1: surface tension", "", "| figure | case | max/min radius at end | paper |",
                 "|---|---|---|---|"]
        for fig, case in (("fig03", "square-droplet"), ("fig04", "square-droplet-quintic"),
                          ("fig05", "droplet-coalescence")):
            data = _run(case, out, [], cap_end, quiet)
            rep.walls.append((case, _wall(data)))
            f = data.frame(-1)
            rnd = dg.roundness(f["x"], f["phase"], f["m"], data.config.domain.dx, rho=f["rho"])
            _copy(data.path / "figures" / "phase.png", out / f"{fig}_{case}.png")
            lines.append(f"| {fig[3:].lstrip('0')} | {case} | {rnd:.3f} (t = {f['t'] * 1e3:.3g} ms) | round at 5 ms |")
        lines += ["", "The water drop merged from two cannot be round at 5 ms: it rings in mode 2 with a viscous "
                  "decay time of ~45 ms (the check against theory is `capillary.merged_drop_ringing`, "
                  "docs/verification.md).", ""]
        rep.add("capillary", lines)
        # --- the single drop at n = 3721 (Figs. 9-13): the resolution study's run of that dx
        dx_single = repr(RESOLUTIONS[3721])
        single = _run_at("single-evaporation", study_dir / run_name([("domain.dx", dx_single)]),
                         [f"domain.dx={dx_single}"], ev_end, quiet)
        rep.walls.append(("single drop, n = 3721", _wall(single)))
        names = {"phase.png": "fig09_single_drop.png", "temperature.png": "fig10_temperature.png",
                 "vapour.png": "fig11_vapour_mass_fraction.png", "gas_mass.png": "fig12_gas_particle_mass.png",
                 "d2.png": "fig13_d2_against_time.png"}
        for src, dst in names.items():
            _copy(single.path / "figures" / src, out / dst)
        h = single.history
        rep.add("single", ["## Section 4.2: single drop", "",
                           f"Single drop (Figs. 9-13, K = {single.config.evaporation.acceleration:g}) at "
                           f"t = {h['t'][-1]:g} s: d^2/d0^2 = {h['d2'][-1] / h['d2'][0]:.5f}, "
                           f"liquid T {h['liquid_T_min'][-1]:.2f}-{h['liquid_T_max'][-1]:.2f} K, surface T "
                           f"{np.nanmin(h['interface_T_min']):.2f}-{np.nanmax(h['interface_T_max']):.2f} K. Our lines "
                           "on Fig. 13 add the 2D law, the right reference for a 2D run (see docs/theory.md).", ""]
                + statements(single) + [QUASI_STEADY_NOTE, ""])
        # --- interacting drops
        inter_end = ends["interacting"]
        frozen = ["evaporation.frozen=true", "domain.dx=5e-05"] if quick else []
        planar = _spacing_study("interacting-evaporation", out, "study_spacing", frozen, inter_end, pool, quiet, rep,
                                "")
        if planar["failed"]:
            rep.add("interacting", ["## Section 4.2: interacting drops", "", *planar["failed"], ""])
        else:
            ratios, smallest = planar["ratios"], planar["smallest"]
            _copy(planar["figures"][0], out / "fig16_evaporated_mass_vs_C.png")
            _copy(planar["figures"][1], out / "fig14_temperature_vs_C.png")
            _copy(planar["figures"][2], out / "fig15_vapour_vs_C.png")
            rep.add("interacting", [
                "## Section 4.2: interacting drops", "",
                f"Evaporated mass per drop at t = {inter_end:g} s (K = {planar['K']:g}) over the single drop's"
                f"{' (frozen transport, dx = 0.05 mm)' if quick else ''}:", "",
                "| C | " + " | ".join(str(C) for C in SPACINGS) + " |", "|---|" + "---|" * len(SPACINGS),
                "| ratio | " + " | ".join(f"{q:.4f}" for q in ratios) + " |", "",
                f"Smallest C within 2 % of the single drop: {smallest if smallest else 'none of those run'}; "
                f"the paper: C > {PAPER_SMALLEST_C}. Note that in 2D the box matters: every run keeps 2 mm "
                "to the walls, so the box grows with C.", ""])
        # --- beyond the paper: the same experiments with spheres (axisymmetric)
        _spheres(out, rep, ends, quick, quiet, pool, planar)
        # --- the resolution study (Figs. 7, 8): the finest first, it is the longest
        order = sorted(dxs, key=float)
        sweep("single-evaporation", ["domain.dx=" + ",".join(order)], study_dir, end_time=ev_end, **pool,
              log=lambda msg: None)
        study = [(n, load(study_dir / run_name([("domain.dx", d)]))) for n, d in zip(RESOLUTIONS, dxs)]
        rep.walls += [(f"single drop, n = {n}", _wall(d)) for n, d in study if n != 3721]
        failed = _not_complete([(f"n = {n}", d) for n, d in study])
        if failed:
            rep.add("resolution", ["## Section 4.2: resolution study", "", *failed, "", *_resolution_so_far(study, out)])
            return rep.path
        initial_distributions([d for _, d in study], [f"n = {n}" for n, _ in study], out / "fig07_resolutions.png")
        paths = compare_figures([d for _, d in study], study_dir / "comparison", [f"n = {n}" for n, _ in study])
        _copy(paths[0], out / "fig08_resolution_liquid_mass.png")
        finals = np.array([d.history["liquid_mass"][-1] / d.history["liquid_mass"][0] for _, d in study])
        spread, lost_spread = _spreads(finals)
        rep.add("resolution", [
            "## Section 4.2: resolution study", "",
            f"Resolution study (Figs. 7, 8), liquid mass / initial at t = {ev_end:g} s: "
            + ", ".join(f"n = {n}: {v:.6f}" for (n, _), v in zip(study, finals))
            + f"; spread {spread * 100:.3g} % of the liquid mass, {lost_spread * 100:.3g} % of the evaporated mass "
            "(the paper: the curves 'almost coincide').", "",
            "| statement | paper | evapsph |", "|---|---|---|",
            f"| spread of the resolution curves | 'almost coincide' | {spread * 100:.3g} % of the liquid mass, "
            f"{lost_spread * 100:.3g} % of the evaporated mass |", ""])
        return rep.path
    finally:
        _finish_longest(longest, wait=sys.exc_info()[0] is None)
