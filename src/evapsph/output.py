"""Run directories: what a run writes and how it is read back.

A run directory holds

* ``config.toml``   -- the resolved configuration (every default written);
* ``history.csv``   -- one row of scalar diagnostics every ``history_interval``;
* ``particles.h5``  -- one group per output frame (``frame_00000`` ...), datasets
  ``x`` (N x 2), ``v`` (N x 2), ``rho``, ``p``, ``m``, ``phase`` (0 gas, 1 liquid,
  2 boundary), ``T``, ``Y``, ``vapour_mass`` (M = m Y, gas) and attributes ``t``
  and ``step``;
* ``particles.pvd`` + ``paraview/frame_*.vtu`` -- the ParaView time series;
* ``figures/``      -- particle snapshots coloured by phase and by pressure.
"""
from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .config import Config, ConfigError, from_dict, read_toml, to_toml

# dataset name -> Particles attribute
FRAME_FIELDS = {"x": "x", "v": "v", "rho": "rho", "p": "p", "m": "m", "phase": "phase", "T": "T", "Y": "Y",
                "vapour_mass": "M"}


def _atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def prepare_directory(out: Path, force: bool = False) -> None:
    """Create ``out``; refuse one that already holds a run unless ``force``."""
    if out.exists() and not out.is_dir():
        raise ConfigError(f"output path '{out}' exists and is not a directory; choose another --out")
    if (out / "history.csv").exists() and not force:
        raise ConfigError(f"output directory '{out}' already holds a run; choose another --out or pass --force")
    out.mkdir(parents=True, exist_ok=True)
    if force:
        for name in ("history.csv", "particles.h5", "particles.pvd"):
            (out / name).unlink(missing_ok=True)
        pv = out / "paraview"
        if pv.is_dir():
            for f in pv.glob("*.vtu"):
                f.unlink()


class RunWriter:
    def __init__(self, out: Path, cfg: Config):
        self.out = Path(out)
        self.cfg = cfg
        _atomic_write_text(self.out / "config.toml", to_toml(cfg))
        self._hist = open(self.out / "history.csv", "w", newline="")
        self._csv = csv.writer(self._hist)
        self._columns: list[str] | None = None
        self.n_frames = 0
        self._pvd: list[tuple[float, str]] = []
        if cfg.output.vtk:
            (self.out / "paraview").mkdir(exist_ok=True)

    def history(self, row: dict) -> None:
        if self._columns is None:
            self._columns = list(row)
            self._csv.writerow(self._columns)
        self._csv.writerow([_fmt(row[c]) for c in self._columns])
        self._hist.flush()

    def frame(self, sim) -> None:
        s = sim.state
        name = f"frame_{self.n_frames:05d}"
        with h5py.File(self.out / "particles.h5", "a") as f:
            if name in f:
                del f[name]
            g = f.create_group(name)
            for key, attr in FRAME_FIELDS.items():
                g.create_dataset(key, data=getattr(s, attr))
            g.attrs["t"] = sim.t
            g.attrs["step"] = sim.step_count
            f.attrs["n_frames"] = self.n_frames + 1
        if self.cfg.output.vtk:
            self._vtu(sim, name)
        self.n_frames += 1

    def _vtu(self, sim, name: str) -> None:
        from pyevtk.hl import pointsToVTK

        s = sim.state
        z = np.zeros(s.n)
        data = {
            "phase": s.phase.astype(np.int32), "rho": s.rho.copy(), "p": s.p.copy(), "m": s.m.copy(),
            "T": s.T.copy(), "Y": s.Y.copy(), "vapour_mass": s.M.copy(),
            "velocity": (s.v[:, 0].copy(), s.v[:, 1].copy(), z.copy()),
        }
        pointsToVTK(str(self.out / "paraview" / name), s.x[:, 0].copy(), s.x[:, 1].copy(), z, data=data)
        self._pvd.append((sim.t, f"paraview/{name}.vtu"))
        items = "\n".join(f'    <DataSet timestep="{t:.9g}" group="" part="0" file="{f}"/>' for t, f in self._pvd)
        _atomic_write_text(self.out / "particles.pvd",
                           '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                           f"  <Collection>\n{items}\n  </Collection>\n</VTKFile>\n")

    def close(self) -> None:
        self._hist.close()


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

    @property
    def n_frames(self) -> int:
        return self.times.size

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
        if name in ("step", "n_liquid", "n_gas"):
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
            names = sorted(k for k in f if k.startswith("frame_"))
            times = [float(f[k].attrs["t"]) for k in names]
    status, message = "complete", ""
    if (path / "status.txt").exists():
        status, _, message = (path / "status.txt").read_text().partition("\n")
    return RunData(path=path, config=cfg, history=history, times=np.array(times), status=status.strip(),
                   message=message.strip())


def write_status(out: Path, status: str, message: str = "") -> None:
    _atomic_write_text(Path(out) / "status.txt", f"{status}\n{message}\n")
