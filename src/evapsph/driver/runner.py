"""Running a case: output directory, progress bar, history, frames, checkpoints, figures.

:func:`run` is what ``evapsph run`` and ``evapsph.run`` call. It validates everything
before it writes anything, and refuses a directory that already holds a run (unless
``force``, or ``resume`` to continue it from its ``checkpoint.h5``).

Long runs: a checkpoint is written every ``run.checkpoint_interval`` seconds of wall
time and at the end. SIGINT (Ctrl-C) and SIGTERM are caught between steps: the run
writes a checkpoint and stops with a message saying how to resume. A resumed run
continues bit for bit as the uninterrupted run would have. On an instability (non-
finite values, a particle leaving the domain, a density far off its phase's range) the
run stops with a message naming the step, the quantity and the particle, after saving
the last state that passed the check as a frame.
"""
from __future__ import annotations

import math

import signal
import time
from pathlib import Path

from evapsph.config import Config, ConfigError, from_dict, load_config, read_toml, to_toml
from evapsph.analysis.diagnostics import equivalent_d2, history_row
from evapsph.io.output import (RunData, RunLock, RunWriter, atomic_write_text, checkpoint_time, load, prepare_directory,
                               read_checkpoint, write_checkpoint, write_status)
from evapsph.engine.schedule import Schedule
from evapsph.engine.solver import Simulation, SimulationUnstable


class Progress:
    """A tqdm bar over simulated time showing steps/s and particle-steps/s."""

    def __init__(self, end_time: float, n_particles: int, enabled: bool, name: str, t0: float = 0.0, steps0: int = 0):
        self.n = n_particles
        self.end = end_time
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=end_time, initial=t0, unit="s", unit_scale=False, desc=name, dynamic_ncols=True,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} s "
                                       "[{elapsed}<{remaining}{postfix}]", mininterval=0.5)
        self.t_last = t0
        self.wall0 = time.perf_counter()
        self.steps0 = steps0
        self.samples: list[tuple[float, int]] = [(0.0, steps0)]  # (wall since start, steps)

    def sample(self, steps: int) -> None:
        """Record the step count against the wall clock (for :meth:`rates`)."""
        self.samples.append((time.perf_counter() - self.wall0, steps))

    def rates(self) -> dict:
        """Mean and steady rates of this segment: the steady one over the segment's last
        90 % of wall time (without the JIT warm-up and the first frames)."""
        wall, steps = self.samples[-1]
        done = steps - self.steps0
        out = {"wall_s": wall, "steps": done, "particles": self.n,
               "steps_per_s": done / wall if wall > 0 else 0.0}
        out["particle_steps_per_s"] = out["steps_per_s"] * self.n
        w0, s0 = next(((w, k) for w, k in self.samples if w >= 0.1 * wall), self.samples[0])
        rate = (steps - s0) / (wall - w0) if wall > w0 else out["steps_per_s"]
        out["steady_steps_per_s"] = rate
        out["steady_particle_steps_per_s"] = rate * self.n
        return out

    def update(self, t: float, steps: int) -> None:
        self.sample(steps)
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


class RunFailed(RuntimeError):
    """A run ended on an error it did not foresee (status "failed"); what it wrote is kept."""


class Stop(Exception):
    """A signal asked the run to stop (after a checkpoint)."""


class _Signals:
    """SIGINT/SIGTERM set a flag that the loop checks between steps."""

    def __init__(self):
        self.received = None
        self._old = {}

    def __enter__(self):
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._old[sig] = signal.signal(sig, self._handle)
            except ValueError:  # not the main thread (e.g. a Dask worker thread)
                pass
        return self

    def _handle(self, signum, frame):
        self.received = signal.Signals(signum).name

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)


def run(config: "Config | dict | str | Path | None" = None, out: "str | Path | None" = None, *,
        overrides: list[str] | None = None, end_time: float | None = None, max_steps: int | None = None,
        progress: bool = False, force: bool = False, resume: bool = False) -> RunData:
    """Run a case and return its output read back (:class:`evapsph.io.output.RunData`).

    ``config`` is a :class:`Config`, a dict of sections, a TOML path or a built-in case
    name; ``overrides`` are ``section.key=value`` strings. Without ``out`` the run is
    written to ``runs/<name>``. ``resume=True`` continues the run in ``out`` from its
    checkpoint (``config`` may then be omitted; ``end_time`` may extend the run).
    """
    if resume:
        if out is None:
            raise ConfigError("--resume needs the run directory to continue")
        out = Path(out)
        if not (out / "config.toml").is_file():
            raise ConfigError(f"'{out}' is not an evapsph run directory (no config.toml); give the --out of a run")
        cfg = from_dict(read_toml(out / "config.toml"))
    else:
        cfg = load_config(config, overrides)
    if end_time is not None:
        if not (isinstance(end_time, (int, float)) and end_time > 0):
            raise ConfigError(f"--end-time {end_time!r}: must be a positive time in seconds")
        cfg.run.end_time = float(end_time)
        chosen = any(o.replace(" ", "").startswith("run.output_interval=") for o in overrides or [])
        if not resume and not chosen and cfg.run.end_time < 10 * cfg.run.output_interval:
            cfg.run.output_interval = cfg.run.end_time / 10  # a shortened run still gets 10 frames
        cfg.run.output_interval = min(cfg.run.output_interval, cfg.run.end_time)
    if max_steps is not None:
        if max_steps < 0:
            raise ConfigError(f"--max-steps {max_steps}: must be >= 0")
        cfg.run.max_steps = int(max_steps)
    out = Path(out) if out is not None else Path("runs") / cfg.run.name
    sim = Simulation(cfg)
    lock = RunLock(out).acquire()
    try:
        return _run_locked(cfg, sim, out, resume, force, progress, end_time)
    finally:
        lock.release()


def _run_locked(cfg: Config, sim: Simulation, out: Path, resume: bool, force: bool, progress: bool,
                end_time: float | None) -> RunData:
    if resume:
        snap, mark = read_checkpoint(out)
        sim.restore(snap)
        writer = RunWriter(out, cfg, resume=mark)
        if end_time is not None:
            atomic_write_text(out / "config.toml", to_toml(cfg))
        counters = (int(mark["k_out"]), int(mark["k_hist"]))
    else:
        prepare_directory(out, force=force)
        writer = RunWriter(out, cfg)
        counters = None
    write_status(out, "running")
    _announce(sim, out, progress)
    bar = Progress(cfg.run.end_time, sim.state.n, progress, cfg.run.name, t0=sim.t, steps0=sim.step_count)
    timing = _Timing(out, resume)
    loop = _Loop(sim, writer, bar, cfg, out, counters)
    loop.timing = timing
    status, message = "complete", ""
    try:
        with _Signals() as sig:
            loop.signals = sig
            loop.run()
        if loop.ended:
            message = loop.ended
        elif cfg.run.max_steps and sim.t < cfg.run.end_time * (1 - 1e-12):
            status, message = "stopped", f"stopped after max_steps = {cfg.run.max_steps} at t = {sim.t:.6g} s"
    except SimulationUnstable as err:
        status, message = "unstable", str(err)
        loop.save_last_good()
    except (Stop, KeyboardInterrupt) as err:
        name = str(err) or "SIGINT"
        status, message = "interrupted", (f"{name} at step {sim.step_count}, t = {sim.t:.6g} s; checkpoint written: "
                                          f"continue with `evapsph run --resume {out}`")
        try:
            if loop.last_checkpoint_step != sim.step_count:
                loop.checkpoint()
        except SimulationUnstable as bad:  # the state fails its check: no checkpoint of it
            status, message = "unstable", f"{name} received; no checkpoint written, the state fails its check: {bad}"
    except Exception as err:  # anything unforeseen: the run ends "failed", what it wrote is kept
        import traceback

        status, message = "failed", (f"step {sim.step_count} (t = {sim.t:.6g} s): {type(err).__name__}: {err}; "
                                     f"the traceback is in {out / 'run.log'}")
        with open(out / "run.log", "a") as fh:
            fh.write(f"failed: {traceback.format_exc()}")
    finally:
        bar.sample(sim.step_count)
        bar.close()
        writer.close()
        write_status(out, status, message)
        timing.write(bar.rates())
    if cfg.output.figures and writer.n_frames and status not in ("interrupted", "failed"):
        _figures(out)
    data = load(out)
    if status in ("complete", "stopped"):
        data.evaporation_constant = _evaporation_constant(data)
    if status in ("unstable", "failed"):
        kept = f"frames up to t = {data.times[-1]:.6g} s kept in {out}" if data.n_frames else "no frame was written"
        t_checkpoint = checkpoint_time(out)
        if t_checkpoint is not None:
            kept += f", the last checkpoint at t = {t_checkpoint:.6g} s"
        raise (SimulationUnstable if status == "unstable" else RunFailed)(f"{message} ({kept})")
    if status == "interrupted":
        raise KeyboardInterrupt(message)
    return data


def _evaporation_constant(data: RunData) -> list[str]:
    """The run's evaporation constant over its linear stage, beside the quasi-steady estimate
    (:func:`evapsph.analysis.evaporation_constant.report`), into ``run.log`` and returned; none
    for a run without evaporation or a frozen one (whose particles keep their volumes). A
    failure here never costs the run: the data are whole, the lines a reading of them."""
    ev = data.config.evaporation
    if not ev.enabled or ev.frozen:
        return []
    from evapsph.analysis.evaporation_constant import report

    try:
        lines = report(data.config, data.history["t"], data.history["d2"])
    except Exception as err:
        lines = [f"warning: the evaporation constant failed ({type(err).__name__}: {err})"]
    with open(data.path / "run.log", "a") as fh:
        fh.write("".join(line + "\n" for line in lines))
    return lines


def _figures(out: Path) -> None:
    """The run's figures; one that fails leaves the run as it ended and says so (stderr and
    ``run.log``, with the traceback there): the data are whole, ``evapsph plot`` redraws."""
    import sys
    import traceback

    from evapsph.io.plotting import run_figures

    try:
        run_figures(out)
    except Exception as err:  # a figure never costs the run
        line = f"warning: the figures failed ({type(err).__name__}: {err}); redraw them with `evapsph plot {out}`"
        with open(out / "run.log", "a") as fh:
            fh.write(line + "\n" + traceback.format_exc())
        print(f"evapsph: {line}", file=sys.stderr)


class _Timing:
    """``timing.json``: the wall time and step rates of each segment of the run (one per
    start or resume) and their total. The segment in progress is written at every
    checkpoint and at the end, so a segment that is killed keeps its time to its last
    checkpoint."""

    def __init__(self, out: Path, resume: bool):
        import json

        self.path = out / "timing.json"
        self.prior = []
        if resume and self.path.exists():
            try:
                self.prior = json.loads(self.path.read_text()).get("segments", [])
            except (ValueError, OSError):
                self.prior = []

    def write(self, rates: dict) -> None:
        import json

        segments = self.prior + [{k: round(v, 6) if isinstance(v, float) else v for k, v in rates.items()}]
        wall = sum(seg["wall_s"] for seg in segments)
        steps = sum(seg["steps"] for seg in segments)
        total = {"wall_s": round(wall, 3), "steps": steps,
                 "particle_steps_per_s": round(steps * rates["particles"] / wall, 1) if wall > 0 else 0.0,
                 "steady_particle_steps_per_s": segments[-1]["steady_particle_steps_per_s"], "segments": segments}
        atomic_write_text(self.path, json.dumps(total, indent=1) + "\n")


def _passes_note(sim, K: float) -> str:
    """How the transport of one flow step is taken at the full clock: sub-steps or a super-step."""
    if sim.frozen or K == 1.0 or not math.isfinite(sim.dt_transport):
        return ""
    how, passes = sim.transport_plan(K * sim.dt_fixed)
    need = K * sim.dt_fixed / sim.dt_transport
    if how == "euler":
        return f" ({need:.3g} limits a flow step: {passes} Euler sub-steps)"
    if how != "single":
        return f" ({need:.3g} limits a flow step: {how.upper()} super-steps of {passes} passes)"
    return ""


def _announce(sim: Simulation, out: Path, progress: bool) -> None:
    """One line on the time step (which fixed limit binds; the body-force limit, set by
    the accelerations, comes on during the run; the evaporation clock) into
    ``run.log`` and, with the progress bar, on stderr; a clock past its bounds warns."""
    import sys

    from evapsph.engine.clock import assess
    from evapsph.theory.sound_speeds import sound_speeds

    line = f"flow step {sim.choose_dt():.3g} s, bound by the {sim.binding_limit()} limit; {sound_speeds(sim.cfg).note}"
    note = assess(sim.cfg)
    if note is not None:
        ramp = sim.cfg.evaporation.acceleration_ramp if not sim.frozen else 0.0
        line += (f"; evaporation clock K = {note.K:g} (transport time = K x flow time"
                 + (f", rising from 1 over the first {ramp:g} s" if ramp and note.K != 1 else "") + "), "
                 f"transport limit {sim.dt_transport:.3g} s per pass" + _passes_note(sim, note.K)
                 + f"; Stefan Mach {note.stefan_mach:.3g}, lifetime/K = {note.lifetime_ratio:.3g} capillary times")
    if sim.surface_ramp:
        line += "; " + sim.surface_ramp_note
    with open(out / "run.log", "a") as fh:
        fh.write(line + "\n")
        if note is not None and note.warning:
            fh.write("warning: " + note.warning + "\n")
    if progress:
        print(f"evapsph: {line}", file=sys.stderr)
    if note is not None and note.warning:
        print(f"evapsph: warning: {note.warning}", file=sys.stderr)


class _Loop:
    def __init__(self, sim: Simulation, writer: RunWriter, bar: Progress, cfg: Config, out: Path, counters=None):
        self.sim, self.writer, self.bar, self.cfg, self.out = sim, writer, bar, cfg, out
        self.signals = None
        self.schedule = Schedule.of(cfg, *counters) if counters else Schedule.of(cfg)
        self.fresh = counters is None
        self.last_checkpoint_step = -1
        self.last_good = None
        self.timing = None
        self.ended = ""  # why the loop ended before end_time (run.end_d2), for status.txt

    def checkpoint(self) -> None:
        """Write the restart point; a state that fails its check is never written."""
        self.sim.guard()
        self.sim.check()
        extra = dict(self.writer.mark(), k_out=self.schedule.k_out, k_hist=self.schedule.k_hist)
        self.writer.flush_history()
        write_checkpoint(self.out, self.sim, extra)
        self.last_checkpoint_step = self.sim.step_count
        if self.timing is not None:
            self.bar.sample(self.sim.step_count)
            self.timing.write(self.bar.rates())
        self.last_check_wall = time.monotonic()

    def _checked(self) -> None:
        self.sim.check()
        s = self.sim
        self.last_good = (s.t, s.step_count, s.state.copy())

    def _drop_gone(self, row) -> bool:
        """``run.end_d2``: the history row's d^2 over the initial liquid's at or below it ends
        the run, complete."""
        end_d2, sim = self.cfg.run.end_d2, self.sim
        if not (end_d2 and sim.evaporation):
            return False
        d2 = row["d2"] / equivalent_d2(sim.liquid_mass0, self.cfg.liquid.rho, sim.axis)
        if d2 > end_d2:
            return False
        self.ended = f"the drop evaporated to d^2/d0^2 = {d2:.4g} (run.end_d2 = {end_d2:g}) at t = {sim.t:.6g} s"
        return True

    def save_last_good(self) -> None:
        if self.last_good is not None and self.writer.n_frames and self.last_good[0] > self.writer.frame_times[-1]:
            t, step, state = self.last_good
            self.writer.frame(self.sim, state=state, t=t, step=step)

    def run(self) -> None:
        sim, writer, cfg, schedule = self.sim, self.writer, self.cfg, self.schedule
        max_steps = cfg.run.max_steps
        every = cfg.run.checkpoint_interval
        if self.fresh:
            self._checked()
            writer.history(history_row(sim))
            writer.frame(sim)
        self.last_check_wall = time.monotonic()
        while schedule.running(sim.t):
            sim.step(schedule.target() - sim.t)
            if schedule.history_due(sim.t):
                self._checked()
                row = history_row(sim)
                writer.history(row)
                self.bar.update(sim.t, sim.step_count)
                if self._drop_gone(row):
                    if self.writer.frame_times[-1] < sim.t:
                        writer.frame(sim)
                    break
            if schedule.frame_due(sim.t):
                writer.frame(sim)
            if max_steps and sim.step_count >= max_steps:
                self._checked()
                writer.history(history_row(sim))
                writer.frame(sim)
                break
            if self.signals is not None and self.signals.received:
                raise Stop(self.signals.received)
            if every > 0 and time.monotonic() - self.last_check_wall >= every:
                self.checkpoint()
        self.checkpoint()
