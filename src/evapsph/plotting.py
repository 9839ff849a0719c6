"""Figures of a run directory (matplotlib, written as PNG files).

* ``figures/phase.png``    -- particle snapshots coloured by phase (the paper's Figs. 3-5);
* ``figures/pressure.png`` -- the same snapshots coloured by pressure;
* ``figures/history.png``  -- equivalent radius, kinetic energy and mean pressures.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .output import RunData, load
from .state import BOUNDARY, GAS, LIQUID

PHASE_COLOURS = {GAS: "#9ecae1", LIQUID: "#08306b", BOUNDARY: "#bdbdbd"}

#: snapshot times of the paper's figures, by case name (s), and the figure they reproduce
PAPER_SNAPSHOTS = {
    "square-droplet": ((2e-4, 6e-4, 1e-3, 5e-3), "Fig. 3"),
    "square-droplet-quintic": ((2e-4, 6e-4, 1e-3, 5e-3), "Fig. 4"),
    "droplet-coalescence": ((5e-4, 1e-3, 2e-3, 5e-3), "Fig. 5"),
}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def snapshot_times(run: RunData, n: int = 4) -> list[int]:
    """Indices of ``n`` frames spread over the run, last included."""
    k = run.n_frames
    if k <= n:
        return list(range(k))
    return sorted(set(int(round(x)) for x in np.linspace(0, k - 1, n)))


def draw_particles(ax, frame: dict, field: str = "phase", cmap: str = "viridis", vmin=None, vmax=None,
                   show_walls: bool = False, size: float | None = None):
    x, phase = frame["x"], frame["phase"]
    sel = np.ones(phase.size, bool) if show_walls else phase != BOUNDARY
    s = size if size is not None else max(0.5, 4000.0 / max(sel.sum(), 1))
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"t = {frame['t'] * 1e3:.3g} ms", fontsize=9)
    if field == "phase":
        colours = np.array([PHASE_COLOURS[int(p)] for p in phase[sel]])
        return ax.scatter(x[sel, 0] * 1e3, x[sel, 1] * 1e3, c=colours, s=s, linewidths=0)
    return ax.scatter(x[sel, 0] * 1e3, x[sel, 1] * 1e3, c=frame[field][sel], s=s, linewidths=0, cmap=cmap,
                      vmin=vmin, vmax=vmax)


def snapshot_figure(run: RunData, field: str, path: Path, label: str, frames: list[int] | None = None,
                    cmap: str = "viridis", title: str | None = None) -> Path:
    plt = _plt()
    idx = frames if frames is not None else snapshot_times(run)
    data = [run.frame(i) for i in idx]
    fig, axes = plt.subplots(1, len(data), figsize=(3.2 * len(data) + 0.8, 3.4), squeeze=False)
    vmin = vmax = None
    if field != "phase":
        vals = np.concatenate([d[field][d["phase"] != BOUNDARY] for d in data])
        vmin, vmax = np.percentile(vals, [1, 99])
    sc = None
    for ax, d in zip(axes[0], data):
        sc = draw_particles(ax, d, field, cmap=cmap, vmin=vmin, vmax=vmax)
    if field != "phase" and sc is not None:
        fig.colorbar(sc, ax=axes[0].tolist(), label=label, shrink=0.85)
    fig.suptitle(title or f"{run.config.run.name}: {label}", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def history_figure(run: RunData, path: Path) -> Path:
    plt = _plt()
    h = run.history
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    t = h["t"] * 1e3
    axes[0].plot(t, h["equivalent_radius"] * 1e3)
    axes[0].set_ylabel("equivalent radius [mm]")
    axes[1].semilogy(t, np.maximum(h["kinetic_energy"], 1e-30))
    axes[1].set_ylabel("kinetic energy [J/m]")
    axes[2].plot(t, h["liquid_pressure_mean"], label="liquid")
    axes[2].plot(t, h["gas_pressure_mean"], label="gas")
    axes[2].set_ylabel("mean pressure [Pa]")
    axes[2].legend()
    for ax in axes:
        ax.set_xlabel("t [ms]")
    fig.suptitle(run.config.run.name, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_figures(out: "str | Path") -> list[Path]:
    """Write the standard figures of a run directory; returns their paths."""
    run = load(out)
    fig_dir = Path(out) / "figures"
    fig_dir.mkdir(exist_ok=True)
    frames, title = None, None
    paper = PAPER_SNAPSHOTS.get(run.config.run.name)
    if paper and run.n_frames and run.times[-1] >= paper[0][-1] * (1 - 1e-9):
        frames = sorted({int(np.argmin(np.abs(run.times - t))) for t in paper[0]})
        title = f"{run.config.run.name} (the paper's {paper[1]})"
    paths = [snapshot_figure(run, "phase", fig_dir / "phase.png", "phase (dark: liquid)", frames=frames,
                             title=title and title + ": phase"),
             snapshot_figure(run, "p", fig_dir / "pressure.png", "pressure [Pa]", frames=frames, cmap="coolwarm",
                             title=title and title + ": pressure [Pa]")]
    if run.history:
        paths.append(history_figure(run, fig_dir / "history.png"))
    return paths
