"""Running a case: output directory, progress bar, history, frames, figures.

:func:`run` is what ``evapsph run`` and ``evapsph.run`` call. It validates everything
before it writes anything, refuses a directory that already holds a run (unless
``force``), and on an instability stops with a message naming the step, quantity and
particle, keeping what it had written (``status.txt`` records how the run ended).
"""
from __future__ import annotations

import time
from pathlib import Path

from .config import Config, ConfigError, load_config
from .diagnostics import history_row
from .output import RunData, RunWriter, load, prepare_directory, write_status
from .solver import Simulation, SimulationUnstable


class Progress:
    """A tqdm bar over simulated time showing steps/s and particle-steps/s."""

    def __init__(self, end_time: float, n_particles: int, enabled: bool, name: str):
        self.n = n_particles
        self.end = end_time
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=end_time, unit="s", unit_scale=False, desc=name, dynamic_ncols=True,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} s "
                                       "[{elapsed}<{remaining}{postfix}]", mininterval=0.5)
        self.t_last = 0.0
        self.wall0 = time.perf_counter()
        self.steps0 = 0

    def update(self, t: float, steps: int) -> None:
        if self.bar is None:
            return
        self.bar.update(min(t, self.end) - self.t_last)
        self.t_last = min(t, self.end)
        el = time.perf_counter() - self.wall0
        if el > 0:
            rate = (steps - self.steps0) / el
            self.bar.set_postfix_str(f"{rate:.0f} steps/s, {rate * self.n / 1e6:.2f} M particle-steps/s",
                                     refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run(config: "Config | dict | str | Path", out: "str | Path | None" = None, *,
        overrides: list[str] | None = None, end_time: float | None = None, max_steps: int | None = None,
        progress: bool = False, force: bool = False) -> RunData:
    """Run a case and return its output read back (:class:`evapsph.output.RunData`).

    ``config`` is a :class:`Config`, a dict of sections, a TOML path or a built-in case
    name; ``overrides`` are ``section.key=value`` strings. Without ``out`` the run is
    written to ``runs/<name>``.
    """
    cfg = load_config(config, overrides)
    if end_time is not None:
        if not (isinstance(end_time, (int, float)) and end_time > 0):
            raise ConfigError(f"--end-time {end_time!r}: must be a positive time in seconds")
        cfg.run.end_time = float(end_time)
        cfg.run.output_interval = min(cfg.run.output_interval, cfg.run.end_time)
    if max_steps is not None:
        if max_steps < 0:
            raise ConfigError(f"--max-steps {max_steps}: must be >= 0")
        cfg.run.max_steps = int(max_steps)
    out = Path(out) if out is not None else Path("runs") / cfg.run.name
    prepare_directory(out, force=force)
    sim = Simulation(cfg)
    writer = RunWriter(out, cfg)
    write_status(out, "running")
    bar = Progress(cfg.run.end_time, sim.state.n, progress, cfg.run.name)
    status, message = "complete", ""
    try:
        _loop(sim, writer, bar, cfg)
        if cfg.run.max_steps and sim.t < cfg.run.end_time * (1 - 1e-12):
            status, message = "stopped", f"stopped after max_steps = {cfg.run.max_steps} at t = {sim.t:.6g} s"
    except SimulationUnstable as err:
        status, message = "unstable", str(err)
    except KeyboardInterrupt:
        status, message = "interrupted", f"interrupted at step {sim.step_count}, t = {sim.t:.6g} s"
    finally:
        bar.close()
        writer.close()
        write_status(out, status, message)
    if cfg.output.figures and writer.n_frames:
        from .plotting import run_figures

        run_figures(out)
    data = load(out)
    if status == "unstable":
        raise SimulationUnstable(f"{message} (frames up to t = {data.times[-1]:.6g} s kept in {out})")
    if status == "interrupted":
        raise KeyboardInterrupt(message)
    return data


def _loop(sim: Simulation, writer: RunWriter, bar: Progress, cfg: Config) -> None:
    end = cfg.run.end_time
    out_dt = cfg.run.output_interval
    hist_dt = cfg.history_interval
    max_steps = cfg.run.max_steps
    writer.history(history_row(sim))
    writer.frame(sim)
    k_out = k_hist = 1
    next_out = min(out_dt, end)
    next_hist = min(hist_dt, end)
    while sim.t < end * (1 - 1e-12):
        target = min(next_out, next_hist, end)
        sim.step(target - sim.t)
        if sim.t >= next_hist * (1 - 1e-12):
            sim.check()
            writer.history(history_row(sim))
            k_hist += 1
            next_hist = min(k_hist * hist_dt, end)
            bar.update(sim.t, sim.step_count)
        if sim.t >= next_out * (1 - 1e-12):
            writer.frame(sim)
            k_out += 1
            next_out = min(k_out * out_dt, end)
        if max_steps and sim.step_count >= max_steps:
            sim.check()
            writer.history(history_row(sim))
            writer.frame(sim)
            break
