"""The evaporation constant of a drop's history: the slope K = -d(d^2)/dt over its linear stage.

A heating drop's d^2 first falls slowly (or rises, where the liquid expands), then, once its
surface is near its wet bulb, nearly linearly: the d^2 law, d^2 = d0^2 - K t. What "the
linear stage" is has no single definition; evapsph takes it as follows, so that it can be
computed the same way for an SPH run, its 1D reference (:mod:`evapsph.analysis.transient_drop`)
and any history a user hands it:

1. the history up to the first time d^2/d0^2 falls to ``end`` (0.1: the last tenth of the
   drop, where the resolution runs out) is kept;
2. the local slope -d(d^2)/dt at each sample is the least-squares slope over a window of
   ``window`` of that span's duration centred on it;
3. the linear stage is the longest run of consecutive samples on which the local slope is
   positive and stays within a factor ``level`` (0.9) of its largest on the run (the later
   of two equally long runs): after a heat-up, where the slope rises to its plateau, or after
   the start's transient diffusion into fresh gas, where it falls to it;
4. K is the least-squares slope of d^2 over the stage.

``level`` sets what counts as linear: with the 0.9 default a heating transient that tends to
its plateau exponentially gives K within 1 % of the plateau's once the transient is a
twentieth of the life (tests/test_evaporation_constant.py). A history that ends before
d^2/d0^2 = ``end`` gives the stage so far, marked so.

In a far field of finite radius R_inf (``[domain] far_field_radius``) the quasi-steady rate of
a sphere is the unbounded one times 1/(1 - R/R_inf), so its d^2 slope is not constant even
at a fixed surface state: :func:`far_field_factor` gives that factor at the stage's mean
radius, for reading K against an estimate made for an unbounded gas
(:mod:`evapsph.fluids.quasi_steady`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LinearStage:
    K: float             # the evaporation constant -d(d^2)/dt over the stage [m^2/s]
    t_start: float       # the stage's first and last times [s]
    t_end: float
    d2_start: float      # d^2/d0^2 there
    d2_end: float
    residual: float      # the largest |d^2 - fit| / d0^2 on the stage
    samples: int         # the history samples it spans
    reached_end: bool    # the history reached d^2/d0^2 <= end (else the stage may go on)
    mean_radius: float   # the stage's mean sphere-equivalent radius [m] (from d^2: sqrt(d^2)/2)
    end: float           # the d^2/d0^2 at which the history was cut
    intercept: float     # the fitted line's d^2/d0^2 at t = 0
    d0_sq: float         # d0^2 [m^2]

    def fitted(self, t):
        """The fitted line's d^2/d0^2 at times t."""
        return self.intercept - self.K / self.d0_sq * np.asarray(t, dtype=float)

    @property
    def K_mm2_s(self) -> float:
        return self.K * 1e6

    def describe(self) -> str:
        """One line: K in mm^2/s and the stage it comes from."""
        more = "" if self.reached_end else f" (the history ends before d^2/d0^2 = {self.end:g}: the stage may go on)"
        return (f"evaporation constant K = {self.K_mm2_s:.4g} mm^2/s, the d^2 slope over t = {self.t_start:.4g}-"
                f"{self.t_end:.4g} s (d^2/d0^2 {self.d2_start:.3f}-{self.d2_end:.3f}, {self.samples} samples, "
                f"largest departure from the line {self.residual:.2g} d0^2){more}")


def _local_slopes(t: np.ndarray, G: np.ndarray, half: float) -> np.ndarray:
    """-dG/dt at each sample: the least-squares slope over the samples within +-half of it (at
    least its two neighbours), from running sums, about each window's own mean time."""
    lo = np.minimum(np.searchsorted(t, t - half, side="left"), np.maximum(np.arange(t.size) - 1, 0))
    hi = np.maximum(np.searchsorted(t, t + half, side="right"), np.minimum(np.arange(t.size) + 2, t.size))
    x = t - t[0]

    def window(f):  # the sum of f over each sample's window
        c = np.concatenate(([0.0], np.cumsum(f)))
        return c[hi] - c[lo]
    n = (hi - lo).astype(float)
    sx, sg = window(x), window(G)
    mx = sx / n
    sxx = window(x * x) - sx * mx
    sxg = window(x * G) - mx * sg
    return -sxg / sxx
def _longest_plateau(slopes: np.ndarray, level: float) -> tuple[int, int]:
    """[a, b): the longest run of positive slopes with min >= level x max on it (the later of
    equal runs), by two pointers with monotone deques of the run's largest and smallest."""
    from collections import deque

    best = (0, 0)
    hi, lo = deque(), deque()
    a = 0
    for b in range(slopes.size):
        if not slopes[b] > 0.0:
            hi.clear()
            lo.clear()
            a = b + 1
            continue
        while hi and slopes[hi[-1]] <= slopes[b]:
            hi.pop()
        hi.append(b)
        while lo and slopes[lo[-1]] >= slopes[b]:
            lo.pop()
        lo.append(b)
        while slopes[lo[0]] < level * slopes[hi[0]]:
            a += 1
            while hi[0] < a:
                hi.popleft()
            while lo[0] < a:
                lo.popleft()
        if b + 1 - a >= best[1] - best[0]:
            best = (a, b + 1)
    return best


def linear_stage(t, d2, *, level: float = 0.9, end: float = 0.1, window: float = 0.05,
                 min_samples: int = 8) -> LinearStage | None:
    """The linear stage of a d^2 history (``d2`` in m^2 at times ``t``, the first sample the
    initial drop) and its slope, as the module describes; None where the history has no
    stage of ``min_samples`` samples on which d^2 falls (a drop that has not started to
    evaporate, or too short a history)."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1), not {level}")
    t = np.asarray(t, dtype=float)
    d2 = np.asarray(d2, dtype=float)
    keep = np.isfinite(t) & np.isfinite(d2)
    t, d2 = t[keep], d2[keep]
    if t.size < min_samples or not d2[0] > 0.0:
        return None
    G = d2 / d2[0]
    below = np.flatnonzero(G <= end)
    reached = below.size > 0
    n = below[0] + 1 if reached else t.size
    t, G = t[:n], G[:n]
    if t.size < min_samples or t[-1] <= t[0]:
        return None
    slopes = _local_slopes(t, G, 0.5 * window * (t[-1] - t[0]))
    a, b = _longest_plateau(slopes, level)
    if b - a < min_samples:
        return None
    ts, Gs = t[a:b], G[a:b]
    slope, intercept = np.polyfit(ts, Gs, 1)
    residual = float(np.abs(Gs - (slope * ts + intercept)).max())
    mean_radius = float(0.5 * np.sqrt(d2[0] * Gs).mean())
    return LinearStage(float(-slope * d2[0]), float(ts[0]), float(ts[-1]), float(Gs[0]), float(Gs[-1]), residual,
                       int(b - a), bool(reached), mean_radius, float(end), float(intercept), float(d2[0]))


def far_field_factor(radius: float, far_field_radius: float, axisymmetric: bool) -> float:
    """The quasi-steady sphere's rate in a far field at R_inf over its rate in an unbounded gas,
    1 / (1 - R/R_inf) (1 for an unbounded gas, R_inf = 0; planar drops have no unbounded
    quasi-steady state, so None there)."""
    if not axisymmetric:
        return None
    if not far_field_radius:
        return 1.0
    return 1.0 / (1.0 - radius / far_field_radius)


def report(cfg, t, d2) -> list[str]:
    """The lines a run or a 1D reference of ``cfg`` reports: its K over its linear stage and,
    for a sphere of named fluids, the quasi-steady estimate beside it
    (``cfg.quasi_steady_estimate()``, :func:`evapsph.fluids.quasi_steady.evaporation_constant`: the 1/3 rule at the wet bulb,
    without convection or radiation), for an unbounded gas and, in a finite far field, times
    :func:`far_field_factor` at the stage's mean radius."""
    stage = linear_stage(t, d2)
    if stage is None:
        return ["evaporation constant: no linear stage yet (d^2 has not fallen steadily over 8 history samples)"]
    lines = [stage.describe()]
    dom = cfg.domain
    axis = dom.geometry == "axisymmetric"
    try:
        est = cfg.quasi_steady_estimate() if axis else None
    except (ValueError, RuntimeError) as err:
        return lines + [f"quasi-steady estimate: none ({err})"]
    if est is None:
        if cfg.liquid.fluid and cfg.gas.fluid:  # named, but planar
            lines.append("quasi-steady estimate: none for a planar drop (a cylinder has no unbounded steady state)")
        return lines
    f = far_field_factor(stage.mean_radius, dom.far_field_radius, axis)
    line = (f"quasi-steady estimate (1/3 rule at the wet bulb {est.T_s:.1f} K, Y_s {est.Y_s:.3f}, no convection or "
            f"radiation): K = {est.K_mm2_s:.4g} mm^2/s in an unbounded gas")
    if dom.far_field_radius:
        line += (f", {est.K_mm2_s * f:.4g} mm^2/s in this far field (x 1/(1 - R/R_inf) = {f:.3f} at the stage's "
                 f"mean radius {stage.mean_radius * 1e3:.4g} mm)")
    return lines + [line + f"; measured/estimate {stage.K / (est.K * f):.3f}"]
