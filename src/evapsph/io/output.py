"""Run directories: what a run writes and how it is read back.

A run directory holds

* ``config.toml``   -- the resolved configuration (every default written);
* ``history.csv``   -- one row of scalar diagnostics every ``history_interval``;
* ``particles.h5``  -- one group per output frame (``frame_00000`` ..., each an external
  link to ``frames/frame_NNNNN.h5``, so every file is written whole), datasets
  ``x`` (N x 2), ``v`` (N x 2), ``rho``, ``p``, ``m``, ``phase`` (0 gas, 1 liquid,
  2 boundary), ``T``, ``Y``, ``vapour_mass`` (M = m Y, gas) and attributes ``t``
  and ``step``;
* ``particles.pvd`` + ``paraview/frame_*.vtu`` -- the ParaView time series;
* ``figures/``      -- particle snapshots coloured by phase and by pressure;
* ``checkpoint.h5`` -- the restart point (``evapsph run --resume DIR``);
* ``status.txt``    -- how the run ended (or ``running``).

Every file is written to a temporary name and renamed, so a kill at any instant leaves
the directory readable.
"""
from __future__ import annotations

import csv
import io
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from evapsph.config import Config, ConfigError, from_dict, read_toml, to_toml

# dataset name -> Particles attribute
FRAME_FIELDS = {"x": "x", "v": "v", "rho": "rho", "p": "p", "m": "m", "phase": "phase", "T": "T", "Y": "Y",
                "vapour_mass": "M"}


def atomic_write_text(path: Path, text: str) -> None:
    """Write a text file through a temporary name (reports, tables, run files)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def elapsed_and_left(spent: float, done: int, total: int) -> str:
    """A long command's progress: the time so far and, from the mean time per item done,
    an estimate of the time left ("3 min 05 s so far, about 12 min 20 s left")."""
    def clock(seconds: float) -> str:
        m, s = divmod(int(round(seconds)), 60)
        h, m = divmod(m, 60)
        return f"{h} h {m:02d} min" if h else f"{m} min {s:02d} s"

    text = f"{clock(spent)} so far"
    return text + (f", about {clock(spent / done * (total - done))} left" if done > 0 else "")


def save_figure(fig, path: Path, dpi: int = 110) -> Path:
    """Save a matplotlib figure through a temporary name."""
    path = Path(path)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)
    return path


def _atomic_h5(path: Path, fill) -> None:
    """Write an HDF5 file through a temporary name: a kill leaves the old file or the new."""
    tmp = path.with_name(path.name + ".tmp")
    with h5py.File(tmp, "w") as f:
        fill(f)
    os.replace(tmp, path)


RUN_FILES = ("history.csv", "particles.h5", "particles.pvd", "checkpoint.h5", "status.txt", "timing.json", "run.log")


LOCK_FILE = ".lock"


class RunLock:
    """An exclusive lock on a run directory, held for the life of its run (``flock`` on a
    ``.lock`` file; the system drops it when the process ends, however it ends). A
    second run in the same directory is refused instead of writing over the first."""

    def __init__(self, out: Path):
        self.path = Path(out) / LOCK_FILE
        self._fh = None

    def acquire(self) -> "RunLock":
        import fcntl

        _check_not_a_file(self.path.parent)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fh = open(self.path, "a")
        for _ in range(20):  # a probe (run_in_use) holds it for microseconds: retry for 1 s
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except OSError:
                time.sleep(0.05)
        else:
            fh.close()
            raise ConfigError(f"'{self.path.parent}' is in use by another evapsph run; wait for it to end "
                              "or choose another --out") from None
        self._fh = fh
        return self

    def release(self) -> None:
        if self._fh is not None:
            self._fh.close()  # closing drops the lock
            self._fh = None


def run_in_use(out: Path) -> bool:
    """Whether another process runs in ``out`` now (its lock is held)."""
    import fcntl

    path = Path(out) / LOCK_FILE
    if not path.exists():
        return False
    with open(path, "a") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return True
        fcntl.flock(fh, fcntl.LOCK_UN)
        return False


def wait_for_run(out: Path, poll: float = 5.0) -> bool:
    """Block while another process runs in ``out``; True if one was waited for."""
    if not run_in_use(out):
        return False
    while run_in_use(out):
        time.sleep(poll)
    return True


def _check_not_a_file(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(f"output path '{out}' exists and is not a directory; choose another --out")


def prepare_directory(out: Path, force: bool = False) -> None:
    """Create ``out``; refuse one that already holds a run unless ``force``."""
    _check_not_a_file(out)
    if (out / "history.csv").exists() and not force:
        raise ConfigError(f"output directory '{out}' already holds a run; choose another --out, "
                          f"pass --force to overwrite it, or --resume {out} to continue it")
    out.mkdir(parents=True, exist_ok=True)
    if force:
        for name in RUN_FILES:
            (out / name).unlink(missing_ok=True)
        for sub, pattern in (("paraview", "*.vtu"), ("frames", "*.h5")):
            if (out / sub).is_dir():
                for f in (out / sub).glob(pattern):
                    f.unlink()


_FRAME_NAME = re.compile(r"frame_(\d+)\.(h5|vtu)")


def _drop_frames_from(folder: Path, n_frames: int) -> None:
    """Delete the frames numbered ``n_frames`` on and any temporary a kill left behind."""
    for f in folder.glob("frame_*"):
        named = _FRAME_NAME.fullmatch(f.name)
        if named is None or int(named.group(1)) >= n_frames:
            f.unlink()


class RunWriter:
    """Writes a run directory; every file goes through a temporary name and a rename.

    Frames are one HDF5 file each (``frames/frame_NNNNN.h5``); ``particles.h5`` holds an
    external link per frame, so it reads as one file with a group per frame and is
    rewritten (atomically, it is small) at each frame. History rows are kept in memory
    and ``history.csv`` is rewritten at every frame, checkpoint and at the end (and at
    most every ``flush_seconds`` otherwise)."""

    flush_seconds = 10.0

    def __init__(self, out: Path, cfg: Config, resume: dict | None = None):
        self.out = Path(out)
        self.cfg = cfg
        (self.out / "frames").mkdir(exist_ok=True)
        if cfg.output.vtk:
            (self.out / "paraview").mkdir(exist_ok=True)
        self._rows: list[list[str]] = []
        self._columns: list[str] | None = None
        self._pvd: list[tuple[float, str]] = []
        self._frame_times: list[float] = []
        self.n_frames = 0
        self._last_flush = time.monotonic()
        if resume is None:
            atomic_write_text(self.out / "config.toml", to_toml(cfg))
        else:
            self._reopen(resume)

    # --- resume ------------------------------------------------------------------
    def _reopen(self, mark: dict) -> None:
        """Back to the checkpoint: keep its history rows and frames, drop what came after."""
        n_rows, n_frames = int(mark["history_rows"]), int(mark["n_frames"])
        path = self.out / "history.csv"
        if path.exists():
            with open(path, newline="") as fh:
                rows = list(csv.reader(fh))
            if rows:
                self._columns, self._rows = rows[0], rows[1:1 + n_rows]
        self._frame_times = [float(t) for t in mark["frame_times"][:n_frames]]
        self.n_frames = n_frames
        _drop_frames_from(self.out / "frames", n_frames)
        if self.cfg.output.vtk:
            _drop_frames_from(self.out / "paraview", n_frames)
            self._pvd = [(t, f"paraview/frame_{k:05d}.vtu") for k, t in enumerate(self._frame_times)]
            self._write_pvd()
        self._write_master()
        self.flush_history()

    @property
    def frame_times(self) -> list[float]:
        """Times of the frames written so far."""
        return self._frame_times

    def mark(self) -> dict:
        """What a checkpoint records about the output written so far."""
        return {"history_rows": len(self._rows), "n_frames": self.n_frames,
                "frame_times": np.array(self._frame_times, dtype=np.float64)}

    # --- history -----------------------------------------------------------------
    def history(self, row: dict) -> None:
        if self._columns is None:
            self._columns = list(row)
        self._rows.append([_fmt(row[c]) for c in self._columns])
        if time.monotonic() - self._last_flush > self.flush_seconds:
            self.flush_history()

    def flush_history(self) -> None:
        if self._columns is None:
            return
        buf = io.StringIO()
        w = csv.writer(buf)
        w.writerow(self._columns)
        w.writerows(self._rows)
        atomic_write_text(self.out / "history.csv", buf.getvalue())
        self._last_flush = time.monotonic()

    # --- frames ------------------------------------------------------------------
    def frame(self, sim, state=None, t=None, step=None) -> None:
        """Write a frame of ``sim`` (or of a saved ``state`` at ``t``, ``step``)."""
        s = state if state is not None else sim.state
        t = sim.t if t is None else t
        step = sim.step_count if step is None else step
        name = f"frame_{self.n_frames:05d}"

        def fill(f):
            for key, attr in FRAME_FIELDS.items():
                f.create_dataset(key, data=getattr(s, attr))
            f.attrs["t"] = t
            f.attrs["step"] = step

        _atomic_h5(self.out / "frames" / f"{name}.h5", fill)
        self._frame_times.append(float(t))
        self.n_frames += 1
        self._write_master()
        if self.cfg.output.vtk:
            self._vtu(s, t, name)
        self.flush_history()

    def _write_master(self) -> None:
        def fill(f):
            for k in range(self.n_frames):
                f[f"frame_{k:05d}"] = h5py.ExternalLink(f"frames/frame_{k:05d}.h5", "/")
            f.attrs["n_frames"] = self.n_frames
            f.attrs["times"] = np.array(self._frame_times, dtype=np.float64)

        _atomic_h5(self.out / "particles.h5", fill)

    def _vtu(self, s, t: float, name: str) -> None:
        from pyevtk.hl import pointsToVTK

        z = np.zeros(s.n)
        data = {
            "phase": s.phase.astype(np.int32), "rho": s.rho.copy(), "p": s.p.copy(), "m": s.m.copy(),
            "T": s.T.copy(), "Y": s.Y.copy(), "vapour_mass": s.M.copy(),
            "velocity": (s.v[:, 0].copy(), s.v[:, 1].copy(), z.copy()),
        }
        tmp = self.out / "paraview" / f"{name}.tmp"
        pointsToVTK(str(tmp), s.x[:, 0].copy(), s.x[:, 1].copy(), z, data=data)
        os.replace(self.out / "paraview" / f"{name}.tmp.vtu", self.out / "paraview" / f"{name}.vtu")
        self._pvd.append((t, f"paraview/{name}.vtu"))
        self._write_pvd()

    def _write_pvd(self) -> None:
        items = "\n".join(f'    <DataSet timestep="{t:.9g}" group="" part="0" file="{f}"/>' for t, f in self._pvd)
        atomic_write_text(self.out / "particles.pvd",
                          '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                          f"  <Collection>\n{items}\n  </Collection>\n</VTKFile>\n")

    def close(self) -> None:
        self.flush_history()


def _fmt(v) -> str:
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return repr(float(v))


# ----------------------------------------------------------------------------------


@dataclass
class RunData:
    """A run directory read back: ``config``, ``history`` (column -> array) and frames."""
    path: Path
    config: Config
    history: dict[str, np.ndarray]
    times: np.ndarray
    status: str = "complete"
    message: str = ""
    #: the lines a run that just ended reported of its evaporation constant (driver.runner)
    evaporation_constant: list[str] = field(default_factory=list)

    @property
    def n_frames(self) -> int:
        return self.times.size

    @property
    def timing(self) -> dict:
        """``timing.json``: wall time and step rates (empty if the run wrote none)."""
        import json

        p = self.path / "timing.json"
        return json.loads(p.read_text()) if p.exists() else {}

    def frame(self, i: int = -1) -> dict[str, np.ndarray]:
        """Frame ``i`` (negative counts from the end) as a dict of arrays plus ``t``, ``step``."""
        n = self.n_frames
        if not -n <= i < n:
            raise IndexError(f"frame {i} out of range: the run has {n} frames")
        i %= n
        with h5py.File(self.path / "particles.h5", "r") as f:
            g = f[f"frame_{i:05d}"]
            out = {k: g[k][()] for k in g}
            out["t"] = float(g.attrs["t"])
            out["step"] = int(g.attrs["step"])
        return out

    def frames(self):
        for i in range(self.n_frames):
            yield self.frame(i)

    def frame_at(self, t: float) -> dict[str, np.ndarray]:
        return self.frame(int(np.argmin(np.abs(self.times - t))))


def write_columns(path: Path, columns, table: dict[str, np.ndarray]) -> Path:
    """A table of equal-length columns as CSV, written atomically (reference.csv)."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(columns)
    for k in range(len(table[columns[0]])):
        w.writerow([_fmt(float(table[c][k])) for c in columns])
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, buf.getvalue())
    return path


def read_history(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(header):
        vals = [r[k] for r in body if len(r) == len(header)]
        arr = np.array(vals, dtype=float)
        if name in ("step", "n_liquid", "n_gas", "merges"):
            arr = arr.astype(np.int64)
        cols[name] = arr
    return cols


def load(path: str | Path) -> RunData:
    """Read a run directory written by :func:`evapsph.run` or ``evapsph run``."""
    path = Path(path)
    if not (path / "config.toml").is_file():
        raise ConfigError(f"'{path}' is not an evapsph run directory (no config.toml); give the --out of a run")
    cfg = from_dict(read_toml(path / "config.toml"))
    history = read_history(path / "history.csv") if (path / "history.csv").exists() else {}
    times = []
    if (path / "particles.h5").exists():
        with h5py.File(path / "particles.h5", "r") as f:
            times = list(f.attrs["times"]) if "times" in f.attrs else [
                float(f[k].attrs["t"]) for k in sorted(k for k in f if k.startswith("frame_"))]
    status, message = "complete", ""
    if (path / "status.txt").exists():
        status, _, message = (path / "status.txt").read_text().partition("\n")
    return RunData(path=path, config=cfg, history=history, times=np.array(times), status=status.strip(),
                   message=message.strip())


def write_status(out: Path, status: str, message: str = "") -> None:
    atomic_write_text(Path(out) / "status.txt", f"{status}\n{message}\n")


# ----------------------------------------------------------------------------------
# checkpoints


def write_checkpoint(out: Path, sim, extra: dict) -> Path:
    """``checkpoint.h5``: the simulation's :meth:`~evapsph.engine.solver.Simulation.snapshot`
    plus the runner's counters (``extra``), written atomically."""
    snap = sim.snapshot()
    path = Path(out) / "checkpoint.h5"

    def fill(f):
        for k, v in snap.items():
            if k != "scalars":
                f.create_dataset(k, data=v)
        for k, v in snap["scalars"].items():
            f.attrs[k] = v
        g = f.create_group("runner")
        for k, v in extra.items():
            if isinstance(v, np.ndarray):
                g.create_dataset(k, data=v)
            else:
                g.attrs[k] = v

    _atomic_h5(path, fill)
    return path


def checkpoint_time(out: Path) -> float | None:
    """Time of the run's checkpoint in ``out`` (None without one)."""
    path = Path(out) / "checkpoint.h5"
    if not path.is_file():
        return None
    with h5py.File(path, "r") as f:
        return float(f.attrs["t"])


def read_checkpoint(out: Path) -> tuple[dict, dict]:
    path = Path(out) / "checkpoint.h5"
    if not path.is_file():
        raise ConfigError(f"'{out}' has no checkpoint.h5 to resume from; start the run again without --resume")
    snap: dict = {}
    extra: dict = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.startswith("runner/"):
                snap[name] = obj[()]
        f.visititems(visit)
        snap["scalars"] = {k: f.attrs[k] for k in f.attrs}
        g = f["runner"]
        extra.update({k: g.attrs[k] for k in g.attrs})
        extra.update({k: g[k][()] for k in g})
    return snap, extra
