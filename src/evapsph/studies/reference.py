"""The 1D transient reference of a single-drop case or run (``evapsph reference``).

:func:`reference` resolves a case name, a TOML file, a :class:`Config` or a run directory
into the radially symmetric problem of :mod:`evapsph.analysis.transient_drop` and returns
its history (column -> array, the SPH history.csv's names where they apply);
:func:`run_reference` writes it as ``reference.csv``. A run's figures draw it beside
the SPH curves (:func:`evapsph.io.plotting.d2_figure`).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from evapsph.analysis.transient_drop import COLUMNS, NotRepresentable
from evapsph.analysis.transient_drop import transient_drop as _transient_drop
from evapsph.config import Config, ConfigError, load_config
from evapsph.io.output import read_history, write_columns


def resolve_config(source, overrides=None) -> tuple[Config, Path | None]:
    """(config, run directory or None) of a case name, TOML path, Config or run directory."""
    if isinstance(source, (str, Path)) and Path(source).is_dir():
        if not (Path(source) / "config.toml").is_file():
            raise ConfigError(f"'{source}' is a directory without config.toml: give a run directory, a built-in "
                              "case or a TOML case file")
        return load_config(Path(source) / "config.toml", overrides), Path(source)
    return load_config(source, overrides), None


def transient_drop(cfg: Config, *args, **kw) -> dict[str, np.ndarray]:
    """analysis.transient_drop.transient_drop, a case it cannot represent a ConfigError."""
    try:
        return _transient_drop(cfg, *args, **kw)
    except NotRepresentable as err:
        raise ConfigError(str(err)) from None


def reference(source, overrides: list[str] | None = None, end_time: float | None = None, cells_liquid: int = 40,
              cells_gas: int = 120) -> dict[str, np.ndarray]:
    """The 1D reference history of a single-drop case (name, TOML path, Config or run
    directory): ``evapsph.reference("single-evaporation")["d2"]``. Its times are the case's
    history interval, to its end time (or ``end_time``), or until d^2/d0^2 = 1e-3."""
    cfg, _ = resolve_config(source, overrides)
    return transient_drop(cfg, cells_liquid, cells_gas, t_end=end_time)


def run_reference(source, out: Path | None = None, overrides: list[str] | None = None,
                  end_time: float | None = None, cells: int = 40) -> tuple[Path, dict, float]:
    """``evapsph reference``: a run directory gets ``reference.csv`` (and its d^2 figure
    redrawn with it); a case writes ``out`` (default ``<case name>-reference.csv``).
    Returns (path, history, wall seconds)."""
    cfg, run_dir = resolve_config(source, overrides)
    t0 = time.perf_counter()
    if run_dir is not None and end_time is None:
        hist = read_history(run_dir / "history.csv") if (run_dir / "history.csv").exists() else {}
        end_time = float(hist["t"][-1]) if hist and len(hist["t"]) else None
    h = transient_drop(cfg, cells, 3 * cells, t_end=end_time)
    wall = time.perf_counter() - t0
    if out is None:
        out = run_dir / "reference.csv" if run_dir is not None else Path(f"{cfg.run.name}-reference.csv")
    path = write_columns(Path(out), COLUMNS, h)
    if run_dir is not None and (run_dir / "figures").is_dir() and (run_dir / "history.csv").exists():
        from evapsph.io.output import load
        from evapsph.io.plotting import d2_figure

        d2_figure(load(run_dir), run_dir / "figures" / "d2.png")
    return path, h, wall
