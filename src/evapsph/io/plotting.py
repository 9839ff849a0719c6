"""Figures of a run directory (matplotlib, written as PNG files).

* ``figures/phase.png``    -- particle snapshots coloured by phase (the paper's Figs. 3-5);
* ``figures/pressure.png`` -- the same snapshots coloured by pressure;
* ``figures/history.png``  -- equivalent radius, kinetic energy and mean pressures;

and, for evaporation runs (the paper's Figs. 9-13):

* ``figures/temperature.png``, ``figures/vapour.png``, ``figures/gas_mass.png`` --
  snapshots coloured by T, by Y and by the gas particles' mass ratio m/m_ref;
* ``figures/d2.png`` -- d^2/d0^2 against time with the 3D D^2 law (the paper's lines)
  and the 2D quasi-steady law at the run's highest and lowest surface temperatures.

:func:`compare_figures` plots several runs together: the liquid mass curves of a
resolution study (Fig. 8) and the evaporated mass of a drop-spacing study (Fig. 16).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from evapsph.io.output import RunData, load, save_figure
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID

PHASE_COLOURS = {GAS: "#9ecae1", LIQUID: "#08306b", BOUNDARY: "#bdbdbd"}

#: snapshot times of the paper's figures, by case name (s), and the figure they reproduce
PAPER_SNAPSHOTS = {
    "square-droplet": ((2e-4, 6e-4, 1e-3, 5e-3), "Fig. 3"),
    "square-droplet-quintic": ((2e-4, 6e-4, 1e-3, 5e-3), "Fig. 4"),
    "droplet-coalescence": ((5e-4, 1e-3, 2e-3, 5e-3), "Fig. 5"),
    "single-evaporation": ((0.0, 1.0, 2.0, 3.0), "Figs. 9-12"),
    "interacting-evaporation": ((0.0, 0.05, 0.1), "Figs. 14-15"),
}


def pyplot():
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


def _spacing(frame: dict, sel: np.ndarray) -> float:
    """Typical particle spacing: the median distance to the nearest neighbour."""
    from scipy.spatial import cKDTree

    pts = frame["x"][sel]
    if pts.shape[0] < 2:
        return 1.0
    d, _ = cKDTree(pts).query(pts, k=2)
    return float(np.median(d[:, 1]))


def mirrored(frame: dict) -> dict:
    """An axisymmetric frame as the meridian plane shows it: every particle also drawn at
    its mirror image (-r, z) across the axis."""
    n = frame["phase"].size
    out = dict(frame)
    for k, a in frame.items():
        if isinstance(a, np.ndarray) and a.shape[:1] == (n,):
            out[k] = np.concatenate([a, a])
    x = out["x"].copy()
    x[:n, 0] = -x[:n, 0]
    out["x"] = x
    return out


def _is_axis(run: RunData) -> bool:
    return run.config.domain.geometry == "axisymmetric"


def field_image(frame: dict, values: np.ndarray, dx: float | None = None, show_walls: bool = False):
    """A particle field on a grid of spacing dx/2 over the particles' box: each pixel takes
    the value of the nearest particle within 0.8 dx (NaN farther: empty space shows).
    Returns (image, extent in mm)."""
    from scipy.spatial import cKDTree

    x, phase = frame["x"], frame["phase"]
    sel = np.ones(phase.size, bool) if show_walls else phase != BOUNDARY
    dx = dx or _spacing(frame, sel)
    pts = x[sel]
    lo = pts.min(axis=0) - 0.5 * dx
    hi = pts.max(axis=0) + 0.5 * dx
    step = 0.5 * dx
    nx = max(int(np.ceil((hi[0] - lo[0]) / step)), 1)
    ny = max(int(np.ceil((hi[1] - lo[1]) / step)), 1)
    gx = lo[0] + (np.arange(nx) + 0.5) * step
    gy = lo[1] + (np.arange(ny) + 0.5) * step
    X, Y = np.meshgrid(gx, gy)
    dist, idx = cKDTree(pts).query(np.column_stack([X.ravel(), Y.ravel()]))
    img = np.asarray(values, dtype=float)[sel][idx]
    img[dist > 0.8 * dx] = np.nan
    extent = (lo[0] * 1e3, (lo[0] + nx * step) * 1e3, lo[1] * 1e3, (lo[1] + ny * step) * 1e3)
    return img.reshape(ny, nx), extent


def _time_label(t: float) -> str:
    return f"t = {t:.3g} s" if t >= 0.1 else f"t = {t * 1e3:.3g} ms"


def draw_particles(ax, frame: dict, field="phase", cmap: str = "viridis", vmin=None, vmax=None,
                   show_walls: bool = False, dx: float | None = None, axis: bool = False):
    """Draw a frame's field on ``ax`` as an image of the particles (each a cell of its
    spacing, equal aspect, axes in mm); returns the image for a colour bar. ``axis``: an
    axisymmetric frame, drawn mirrored about the axis with r and z labels."""
    from matplotlib.colors import ListedColormap

    if axis:
        frame = mirrored(frame)
    if field == "phase":
        values = frame["phase"].astype(float)
        cmap_obj = ListedColormap([PHASE_COLOURS[GAS], PHASE_COLOURS[LIQUID], PHASE_COLOURS[BOUNDARY]])
        vmin, vmax = -0.5, 2.5
    else:
        values = field(frame) if callable(field) else frame[field]
        cmap_obj = cmap
    img, extent = field_image(frame, values, dx, show_walls)
    im = ax.imshow(img, origin="lower", extent=extent, cmap=cmap_obj, vmin=vmin, vmax=vmax,
                   interpolation="nearest")
    ax.set_aspect("equal")
    ax.set_xlabel("r [mm]" if axis else "x [mm]", fontsize=8)
    ax.set_ylabel("z [mm]" if axis else "y [mm]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(_time_label(float(frame["t"])), fontsize=9)
    return im


def _panel_size(frame: dict, width: float = 3.0, axis: bool = False) -> tuple[float, float]:
    x = frame["x"][frame["phase"] != BOUNDARY]
    span = np.ptp(x, axis=0)
    if axis:
        span[0] = 2 * x[:, 0].max()  # drawn mirrored about the axis
    return width, width * float(span[1] / span[0]) if span[0] > 0 else width


def snapshot_figure(run: RunData, field: str, path: Path, label: str, frames: list[int] | None = None,
                    cmap: str = "viridis", title: str | None = None) -> Path:
    """Snapshots of one field at several frames, one shared colour scale with its unit."""
    plt = pyplot()
    idx = frames if frames is not None else snapshot_times(run)
    data = [run.frame(i) for i in idx]
    axis = _is_axis(run)
    w, hgt = _panel_size(data[0], axis=axis)
    bar = 0.0 if field == "phase" else 0.9
    fig, axes = plt.subplots(1, len(data), figsize=(w * len(data) + bar + 0.4, hgt + 0.9), squeeze=False,
                             constrained_layout=True)
    vmin = vmax = None
    if field != "phase":
        vals = np.concatenate([(field(d) if callable(field) else d[field])[d["phase"] != BOUNDARY] for d in data])
        vals = vals[np.isfinite(vals)]
        vmin, vmax = np.percentile(vals, [1, 99]) if vals.size else (None, None)
    im = None
    for ax, d in zip(axes[0], data):
        im = draw_particles(ax, d, field, cmap=cmap, vmin=vmin, vmax=vmax, dx=run.config.domain.dx, axis=axis)
    if field != "phase" and im is not None:
        fig.colorbar(im, ax=axes[0].tolist(), label=label, shrink=0.9)
    fig.suptitle(title or f"{run.config.run.name}: {label}", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, path)
    plt.close(fig)
    return path


def history_figure(run: RunData, path: Path) -> Path:
    plt = pyplot()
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
    save_figure(fig, path)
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
    if run.config.evaporation.enabled and run.n_frames:
        paths += evaporation_figures(run, fig_dir, frames=frames)
    return paths


def _gas_mass_ratio(run: RunData):
    m_ref = run.config.gas.rho * run.config.domain.dx ** 2
    if _is_axis(run):  # a ring's mass per radian: its areal mass m / r against rho dx^2
        return lambda f: np.where(f["phase"] == GAS, f["m"] / (f["x"][:, 0] * m_ref), np.nan)
    return lambda f: np.where(f["phase"] == GAS, f["m"] / m_ref, np.nan)


def evaporation_figures(run: RunData, fig_dir: Path, frames: list[int] | None = None) -> list[Path]:
    """Snapshots by T, Y and gas mass (Figs. 10-12) and d^2 with the theory lines (Fig. 13)."""
    name = run.config.run.name
    out = [snapshot_figure(run, "T", fig_dir / "temperature.png", "T [K]", frames=frames, cmap="inferno",
                           title=f"{name}: temperature (the paper's Fig. 10)"),
           snapshot_figure(run, "Y", fig_dir / "vapour.png", "vapour mass fraction Y", frames=frames, cmap="viridis",
                           title=f"{name}: vapour mass fraction (Fig. 11)"),
           snapshot_figure(run, _gas_mass_ratio(run), fig_dir / "gas_mass.png", "gas particle mass m/m_ref",
                           frames=frames, cmap="magma", title=f"{name}: gas particle mass (Fig. 12)")]
    if run.history and "d2" in run.history:
        out.append(d2_figure(run, fig_dir / "d2.png"))
    return out


def theory_lines(run: RunData, t: np.ndarray) -> dict[str, np.ndarray]:
    """d^2/d0^2 of the 3D D^2 law and the 2D law at the run's extreme surface temperatures
    (axisymmetric runs: the D^2 law and, with a far field, the sphere in its Dirichlet
    sphere; the 2D law's R_inf is the far field's radius where there is one, else the
    square box's conformal radius)."""
    from evapsph.theory import solutions as th
    from evapsph.physics.saturation import Saturation

    cfg, h = run.config, run.history
    liq, gas = cfg.liquid, cfg.gas
    sat = Saturation.from_config(cfg)
    d0 = math.sqrt(h["d2"][0])
    R0 = d0 / 2
    hi = h.get("interface_T_max", h["interface_T_mean"])
    lo = h.get("interface_T_min", h["interface_T_mean"])
    ok = np.isfinite(hi) & np.isfinite(lo)
    temps = (float(hi[ok].max()), float(lo[ok].min())) if ok.any() else (liq.T0, liq.T0)
    R_ff = cfg.domain.far_field_radius
    R_inf = R_ff or th.conformal_radius_square(min(cfg.domain.width, cfg.domain.height))
    axis = cfg.domain.geometry == "axisymmetric"
    lines = {}
    for T in temps:
        Y = float(sat(T))
        lines[f"3D D^2 law, T_s = {T:.1f} K (Y_s = {Y:.4f})"] = th.d2_law(t, d0, liq.rho, gas.rho, gas.D, Y, gas.Y0) / d0 ** 2
        if axis and R_ff:
            R = th.radius_sphere(t, R0, R_ff, liq.rho, gas.rho, gas.D, Y, gas.Y0)
            lines[f"sphere in its far field (R_inf = {R_ff * 1e3:g} mm), T_s = {T:.1f} K"] = (2 * R) ** 2 / d0 ** 2
        elif not axis:
            R = th.radius_2d(t, R0, R_inf, liq.rho, gas.rho, gas.D, Y, gas.Y0)
            lines[f"2D law, T_s = {T:.1f} K"] = (2 * R) ** 2 / d0 ** 2
    return lines


def run_reference(run: RunData) -> dict[str, np.ndarray] | None:
    """The 1D transient reference of a single-drop run (analysis/transient_drop.py) to the
    run's last time, kept in the run's ``reference.csv``; None for a run it cannot represent
    (two drops, a square drop, no evaporation, no round outer boundary)."""
    from evapsph.analysis.transient_drop import COLUMNS, NotRepresentable, transient_drop
    from evapsph.io.output import read_history, write_columns

    h = run.history
    if not h or "t" not in h or not len(h["t"]):
        return None
    t_end = float(h["t"][-1])
    if not t_end > 0.0:  # a run that stopped before its first row after the start
        return None
    path = run.path / "reference.csv"
    if path.exists():
        ref = read_history(path)
        if ref and len(ref.get("t", ())) and (ref["t"][-1] >= t_end * (1 - 1e-9) or ref["d2"][-1] < 0.01 * ref["d2"][0]):
            return ref
    try:
        ref = transient_drop(run.config, t_end=t_end, times=h["t"])
    except (NotRepresentable, RuntimeError):  # a figure never fails for its reference line
        return None
    write_columns(path, COLUMNS, ref)
    return ref


def d2_figure(run: RunData, path: Path) -> Path:
    """d^2/d0^2 with the theory lines (Fig. 13), and the liquid and surface temperatures
    with the wet-bulb limit."""
    from evapsph.theory.outflow import case_wet_bulb

    plt = pyplot()
    h = run.history
    t = h["t"]
    fig, (ax, axT) = plt.subplots(1, 2, figsize=(11.0, 4.0))
    ax.plot(t, h["d2"] / h["d2"][0], "k-", lw=2, label="SPH")
    ref = run_reference(run)
    if ref is not None:
        ax.plot(ref["t"], ref["d2"] / ref["d2"][0], "C3-", lw=1.2, label="1D transient reference")
    if not run.config.evaporation.frozen:  # the linear stages and their K (analysis/evaporation_constant.py)
        from evapsph.analysis.evaporation_constant import linear_stage

        for name, hist, colour in (("SPH", h, "C2"), ("reference", ref, "C4")):
            stage = linear_stage(hist["t"], hist["d2"]) if hist is not None else None
            if stage is not None:
                ts = np.array([stage.t_start, stage.t_end])
                ax.plot(ts, stage.fitted(ts), color=colour, lw=3, alpha=0.45,
                        label=f"{name} linear stage, K = {stage.K_mm2_s:.4g} mm^2/s")
    tt = np.linspace(0, max(float(t[-1]), 1e-12), 200)
    for (label, y), style in zip(theory_lines(run, tt).items(), ("--", ":", "-.", (0, (1, 3)))):
        ax.plot(tt, y, linestyle=style, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("d^2 / d0^2")
    ax.set_title(f"{run.config.run.name}: d^2 against time (the paper's Fig. 13)", fontsize=9)
    ax.legend(fontsize=7)
    cfg = run.config
    # without heat transfer the liquid keeps its temperature; a saturated gas has no wet bulb
    wb = case_wet_bulb(cfg) if cfg.evaporation.heat_transfer else None
    T_wb = wb[0] if wb is not None else None
    axT.plot(t, h["liquid_T_mean"], "k-", label="liquid, mean")
    axT.plot(t, h["liquid_T_min"], "k:", label="liquid, min")
    if "interface_T_mean" in h:
        axT.plot(t, h["interface_T_mean"], "C1-", label="surface, mean")
    if ref is not None:
        axT.plot(ref["t"], ref["liquid_T_mean"], "C3-", lw=1.0, label="1D reference, liquid mean")
        axT.plot(ref["t"], ref["interface_T_mean"], "C3--", lw=1.0, label="1D reference, surface")
    if T_wb is not None:
        axT.axhline(T_wb, color="C0", ls="--", label=f"wet bulb {T_wb:.1f} K")
    axT.set_xlabel("t [s]")
    axT.set_ylabel("T [K]")
    axT.set_title("liquid temperature and its quasi-steady limit", fontsize=9)
    axT.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def compare_figures(runs: list[RunData], out: Path, labels: list[str] | None = None) -> list[Path]:
    """Comparison plots across runs: liquid mass (Fig. 8) and evaporated mass (Fig. 16)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    labels = labels or [r.path.name for r in runs]
    return [
        _curves(runs, labels, lambda r, h: h["liquid_mass"] / h["liquid_mass"][0], "liquid mass / initial",
                "liquid mass (the paper's Fig. 8)", out / "liquid_mass.png"),
        _curves(runs, labels, lambda r, h: (h["liquid_mass"][0] - h["liquid_mass"]) / max(len(r.config.droplets), 1),
                f"evaporated mass per drop [{'kg' if runs and _is_axis(runs[0]) else 'kg/m'}]",
                "evaporated mass per drop (the paper's Fig. 16)", out / "evaporated_mass.png"),
    ]


def _curves(runs, labels, y_of, ylabel: str, title: str, path: Path) -> Path:
    """One curve per run of y_of(run, history) against t."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    for r, lab in zip(runs, labels):
        ax.plot(r.history["t"], y_of(r, r.history), label=lab)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def initial_distributions(runs: list[RunData], labels: list[str], path: Path) -> Path:
    """The initial particle distributions of several runs (the paper's Fig. 7): the
    particles as dots (their number is the point), a zoom on the drop's edge beside each."""
    plt = pyplot()
    fig, axes = plt.subplots(2, len(runs), figsize=(3.0 * len(runs), 6.2), squeeze=False, constrained_layout=True)
    for k, (r, lab) in enumerate(zip(runs, labels)):
        f = r.frame(0)
        x, ph = f["x"] * 1e3, f["phase"]
        fluid = ph != BOUNDARY
        colours = np.array([PHASE_COLOURS[int(p)] for p in ph[fluid]])
        for row, ax in enumerate(axes[:, k]):
            ax.scatter(x[fluid, 0], x[fluid, 1], c=colours, s=1.5 if row == 0 else 9.0, linewidths=0)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=7)
            ax.set_xlabel("x [mm]", fontsize=8)
        liq = x[ph == 1]
        if liq.size:
            c = liq.mean(axis=0)
            R = float(np.max(np.hypot(*(liq - c).T)))
            axes[1, k].set_xlim(c[0] + 0.6 * R, c[0] + 1.4 * R)
            axes[1, k].set_ylim(c[1] - 0.4 * R, c[1] + 0.4 * R)
        axes[0, k].set_title(f"{lab} ({int(fluid.sum())} particles)", fontsize=9)
        axes[1, k].set_title("edge of the drop", fontsize=8)
    fig.suptitle("initial particle distributions (the paper's Fig. 7)", fontsize=10)
    save_figure(fig, path)
    plt.close(fig)
    return path


def _snapshot_columns(runs, frames, labels, field, path, label, vmin, vmax) -> Path:
    """:func:`snapshot_grid` for axisymmetric runs: one column per run (their boxes are
    tall), the meridian plane mirrored about the axis, a shared height scale."""
    plt = pyplot()
    spans = [np.ptp(f["x"][f["phase"] != BOUNDARY], axis=0) for f in frames]
    hmax = max(float(s[1]) for s in spans)
    wsum = sum(2.0 * float(s[0]) for s in spans)
    fig = plt.figure(figsize=(min(3.0 + 9.0 * wsum / hmax, 14.0), 7.0), constrained_layout=True)
    grid = fig.add_gridspec(1, len(runs) + 1, width_ratios=[2.0 * float(s[0]) / hmax for s in spans] + [0.03])
    im = None
    for k, (f, r, lab) in enumerate(zip(frames, runs, labels)):
        ax = fig.add_subplot(grid[0, k])
        im = draw_particles(ax, f, field, cmap="inferno" if field == "T" else "viridis", vmin=vmin, vmax=vmax,
                            dx=r.config.domain.dx, axis=True)
        ax.set_title(f"{lab}\n{_time_label(float(f['t']))}", fontsize=8)
    fig.colorbar(im, cax=fig.add_subplot(grid[0, -1]), label=label)
    save_figure(fig, path)
    plt.close(fig)
    return path


def snapshot_grid(runs: list[RunData], labels: list[str], field: str, path: Path, label: str) -> Path:
    """The last frame of several runs coloured by one field, one shared scale (Figs. 14-15);
    axisymmetric runs side by side, each mirrored about its axis."""
    plt = pyplot()
    frames = [r.frame(-1) for r in runs]
    vals = np.concatenate([f[field][f["phase"] != BOUNDARY] for f in frames])
    vmin, vmax = np.percentile(vals, [1, 99])
    if runs and _is_axis(runs[0]):
        return _snapshot_columns(runs, frames, labels, field, path, label, vmin, vmax)
    # one row per run, each panel as wide as its own box (the boxes grow with C)
    spans = [np.ptp(f["x"][f["phase"] != BOUNDARY], axis=0) for f in frames]
    wmax = max(float(s[0]) for s in spans)
    fig = plt.figure(figsize=(8.0, sum(1.0 + 6.6 * float(s[1]) / wmax for s in spans) + 0.4), constrained_layout=True)
    grid = fig.add_gridspec(len(runs), 2, width_ratios=[1.0, 0.04],
                            height_ratios=[float(s[1]) / wmax + 0.15 for s in spans])
    im = None
    for k, (f, r, lab) in enumerate(zip(frames, runs, labels)):
        ax = fig.add_subplot(grid[k, 0])
        im = draw_particles(ax, f, field, cmap="inferno" if field == "T" else "viridis", vmin=vmin, vmax=vmax,
                            dx=r.config.domain.dx)
        ax.set_title(f"{lab}, {_time_label(float(f['t']))}", fontsize=9)
    fig.colorbar(im, cax=fig.add_subplot(grid[:, 1]), label=label)
    save_figure(fig, path)
    plt.close(fig)
    return path
