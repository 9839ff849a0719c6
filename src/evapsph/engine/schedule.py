"""Where a run's steps land: each step ends at the next history or frame time (the k-th
history time is k x history_interval, the k-th frame k x output_interval, both capped at
run.end_time). ``evapsph run`` steps by it, and so does a verification that must step a
case as a user's run does (a strong-evaporation run depends on where its steps land)."""
from __future__ import annotations

from dataclasses import dataclass

#: a time within this fraction of a landing time is at it
LANDED = 1e-12


@dataclass
class Schedule:
    """The next frame (``k_out``) and history (``k_hist``) times of a run ending at ``end``."""
    end: float
    out_dt: float
    hist_dt: float
    k_out: int = 1
    k_hist: int = 1

    @classmethod
    def of(cls, cfg, k_out: int = 1, k_hist: int = 1) -> "Schedule":
        return cls(cfg.run.end_time, cfg.run.output_interval, cfg.history_interval, k_out, k_hist)

    def _next(self, k: int, dt: float) -> float:
        return min(k * dt, self.end)

    def running(self, t: float) -> bool:
        return t < self.end * (1 - LANDED)

    def target(self) -> float:
        """Where the next step ends."""
        return min(self._next(self.k_out, self.out_dt), self._next(self.k_hist, self.hist_dt), self.end)

    def history_due(self, t: float) -> bool:
        """Whether t is at the next history time; if so the one after becomes the next."""
        if t < self._next(self.k_hist, self.hist_dt) * (1 - LANDED):
            return False
        self.k_hist += 1
        return True

    def frame_due(self, t: float) -> bool:
        """Whether t is at the next frame time; if so the one after becomes the next."""
        if t < self._next(self.k_out, self.out_dt) * (1 - LANDED):
            return False
        self.k_out += 1
        return True
