"""The evaporation clock's equivalence study: the same drop at several K against K = 1.

``evapsph clock-study`` runs a case (the paper's single drop by default) over a window of
physical time at K = 1 and at each K asked for (a sweep, :mod:`evapsph.studies.sweep`: runs that
are complete are skipped, stopped ones resumed), and compares every history row at the
same physical time with the K = 1 run:

* d^2/d0^2 (the largest absolute deviation, in units of d0^2);
* the mean liquid temperature, the mean interface temperature [K];
* the mean interface vapour mass fraction Y.

The interface means are taken over the liquid particles that have a gas neighbour, a set
that changes as particles move: they scatter from row to row by a few tenths of a kelvin
at K = 1 itself (the run's own noise floor, printed with the table). They are compared
as running means over :data:`SMOOTH_ROWS` rows (5 ms at the default history interval),
with the raw largest deviation beside them.

It writes ``clock_study.md`` (the table, with the wall time and the steps of each run)
and ``clock_study.png`` (the curves and the deviations against K), and names the
largest K that meets the acceptance bounds (d^2 within 0.2 % of d0^2, both
temperatures within 0.2 K), the rule by which the evaporation cases' default was chosen.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from evapsph.io.output import atomic_write_text, load, save_figure

#: acceptance bounds of a K against K = 1
D2_BOUND = 2e-3
T_BOUND = 0.2
SMOOTH_ROWS = 5
NOISY = ("interface_T_mean", "interface_Y_mean")
QUANTITIES = (("d2", "d^2/d0^2", "-"), ("liquid_T_mean", "mean liquid T", "K"),
              ("interface_T_mean", "mean interface T", "K"), ("interface_Y_mean", "mean interface Y", "-"))


def _series(h: dict, key: str) -> np.ndarray:
    return h["d2"] / h["d2"][0] if key == "d2" else h[key]


def running_mean(a: np.ndarray, rows: int = SMOOTH_ROWS) -> np.ndarray:
    """Centred running mean over ``rows`` finite values (shorter at the ends)."""
    a = np.asarray(a, dtype=float)
    out = np.full(a.shape, np.nan)
    half = rows // 2
    for i in range(a.size):
        w = a[max(0, i - half):i + half + 1]
        w = w[np.isfinite(w)]
        if w.size and np.isfinite(a[i]):
            out[i] = w.mean()
    return out


def _max_abs(a: np.ndarray, b: np.ndarray) -> float:
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] - b[ok]))) if ok.any() else float("nan")


def noise_floor(ref: dict, key: str = "interface_T_mean") -> float:
    """Largest |raw - running mean| of a quantity in one run: its row-to-row scatter."""
    return _max_abs(ref[key], running_mean(ref[key]))


def deviations(ref: dict, run: dict) -> dict[str, float]:
    """Largest |run - ref| of each quantity over the rows at the same physical times (the
    interface means as running means; ``<key>_raw``: row by row)."""
    t_ref, t_run = ref["t"], run["t"]
    common, i_ref, i_run = np.intersect1d(np.round(t_ref, 12), np.round(t_run, 12), return_indices=True)
    if common.size < 2:
        raise ValueError("the two runs share fewer than two history times; give them the same history_interval")
    out = {"t_end": float(common[-1]), "rows": int(common.size)}
    for key, _, _ in QUANTITIES:
        a, b = _series(ref, key)[i_ref], _series(run, key)[i_run]
        if key in NOISY:
            out[key + "_raw"] = _max_abs(a, b)
            a, b = running_mean(a), running_mean(b)
        out[key] = _max_abs(a, b)
    return out


def accepted(dev: dict) -> bool:
    return (dev["d2"] <= D2_BOUND and dev["liquid_T_mean"] <= T_BOUND and dev["interface_T_mean"] <= T_BOUND)


def study(out: "str | Path" = "clock-study", Ks=(2, 5, 10, 20, 50), end_time: float = 0.3,
          case: str = "single-evaporation", sets: list[str] | None = None, history_interval: float = 1e-3,
          workers: int = 1, log=print) -> Path:
    """Run the study (K = 1 and ``Ks``) and write its table and figure; returns the table's path."""
    from evapsph.studies.sweep import run_name, sweep

    out = Path(out)
    Ks = [float(k) for k in Ks if float(k) != 1.0]
    values = ["1"] + [f"{k:g}" for k in Ks]
    base = list(sets or []) + [f"output.history_interval={history_interval!r}", "output.vtk=false",
                               "output.figures=false"]
    sweep(case, ["evaporation.acceleration=" + ",".join(values)], out / "runs", base=base, end_time=end_time,
          workers=workers, log=lambda msg: None)
    runs = {float(v): load(out / "runs" / run_name([("evaporation.acceleration", v)])) for v in values}
    return report(runs, out, case, end_time, log)


def report(runs: dict, out: Path, case: str, end_time: float, log=print) -> Path:
    """Table and figure of runs by K (K = 1 among them)."""
    ref = runs[1.0].history
    rows = []
    for K, data in sorted(runs.items()):
        timing = data.timing
        row = {"K": K, "status": data.status, "steps": int(data.history["step"][-1]),
               "wall_s": timing.get("wall_s", float("nan")),
               "rate": timing.get("steady_particle_steps_per_s", float("nan"))}
        if K != 1.0 and data.status == "complete":
            row.update(deviations(ref, data.history))
            row["accepted"] = accepted(row)
        rows.append(row)
    ok = [r["K"] for r in rows if r.get("accepted")]
    best = max(ok) if ok else None
    wall1 = rows[0]["wall_s"]
    steps1 = rows[0]["steps"]
    lines = [f"# The evaporation clock against K = 1: `{case}` to {end_time:g} s", "",
             "Largest deviation from the K = 1 run over the rows at the same physical times "
             f"(every {ref['t'][1] - ref['t'][0]:.3g} s). Acceptance: d^2 within {D2_BOUND * 100:g} % of d0^2, "
             f"mean liquid and interface T within {T_BOUND:g} K.", "",
             f"Interface means as {SMOOTH_ROWS}-row running means (row by row in brackets); the K = 1 run's own "
             f"row-to-row scatter of the interface T: {noise_floor(ref):.3f} K.", "",
             "| K | d^2/d0^2 | liquid T [K] | interface T [K] | interface Y | flow steps | fewer steps | wall [s] | "
             "speed-up | accepted |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["K"] == 1.0:
            dev = "reference | - | - | -"
            acc = "-"
        elif "d2" in r:
            dev = (f"{r['d2']:.2e} | {r['liquid_T_mean']:.3f} | {r['interface_T_mean']:.3f} "
                   f"({r['interface_T_mean_raw']:.3f}) | {r['interface_Y_mean']:.2e} ({r['interface_Y_mean_raw']:.1e})")
            acc = "yes" if r["accepted"] else "no"
        else:
            dev = f"{r['status']} | - | - | -"
            acc = "no"
        done = r["status"] == "complete"
        speed = wall1 / r["wall_s"] if done and r["wall_s"] and np.isfinite(r["wall_s"]) else float("nan")
        fewer = steps1 / r["steps"] if done else float("nan")
        lines.append(f"| {r['K']:g} | {dev} | {r['steps']} | {fewer:.1f} | {r['wall_s']:.0f} | {speed:.1f} | {acc} |")
    lines += ["", f"Largest accepted K: {best:g}." if best else "No K was accepted.", ""]
    unstable = [r for r in rows if r["status"] == "unstable"]
    for r in unstable:
        lines.append(f"K = {r['K']:g} went unstable: {runs[r['K']].message}")
    table = out / "clock_study.md"
    atomic_write_text(table, "\n".join(lines) + "\n")
    _figure(runs, rows, out / "clock_study.png")
    log(f"clock study: {table} (largest accepted K: {best})")
    return table


def _k_ticks(ax, ks) -> None:
    """Ticks at the K values run (a log axis's minor labels would overlap)."""
    from matplotlib.ticker import NullFormatter, NullLocator

    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(list(ks))
    ax.set_xticklabels([f"{k:g}" for k in ks])


def _figure(runs: dict, rows: list[dict], path: Path) -> Path:
    from evapsph.io.plotting import pyplot

    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    Ks = sorted(runs)
    for n, (key, label, unit) in enumerate(QUANTITIES):
        ax = axes.flat[n]
        for i, K in enumerate(Ks):
            h = runs[K].history
            ok = runs[K].status == "complete"
            ax.plot(h["t"], _series(h, key), color="k" if K == 1.0 else cmap(i / max(len(Ks) - 1, 1)),
                    lw=2.0 if K == 1.0 else 1.0, ls="-" if ok else ":",
                    label=f"K = {K:g}" + ("" if ok else f" ({runs[K].status})"))
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{label}" + (f" [{unit}]" if unit != "-" else ""))
        ax.set_title(label)
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    ax = axes.flat[4]
    done = [r for r in rows if "d2" in r]
    if done:
        k = [r["K"] for r in done]
        ax.loglog(k, [max(r["d2"], 1e-9) / D2_BOUND for r in done], "o-", label="d^2 / 0.2 %")
        ax.loglog(k, [max(r["liquid_T_mean"], 1e-9) / T_BOUND for r in done], "s-", label="liquid T / 0.2 K")
        ax.loglog(k, [max(r["interface_T_mean"], 1e-9) / T_BOUND for r in done], "^-", label="interface T / 0.2 K")
        ax.axhline(1.0, color="r", ls="--", lw=1)
        ax.legend(fontsize=8)
        _k_ticks(ax, k)
    ax.set_xlabel("K")
    ax.set_ylabel("largest deviation / bound")
    ax.set_title("deviation from K = 1 over the window")
    ax.grid(alpha=0.3, which="both")
    ax = axes.flat[5]
    timed = [r for r in rows if np.isfinite(r["wall_s"]) and r["status"] == "complete"]
    ax.loglog([r["K"] for r in timed], [r["wall_s"] for r in timed], "o-")
    _k_ticks(ax, [r["K"] for r in timed])
    ax.set_xlabel("K")
    ax.set_ylabel("wall time [s]")
    ax.set_title("cost of the window")
    ax.grid(alpha=0.3, which="both")
    return save_figure(fig, path)
