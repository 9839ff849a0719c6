"""The common ground of the verification: :class:`Check` (a measured figure, its
reference and its pass criterion), the guard that turns an instability into a failed
check, and the signal tools that read periods and decay rates from a time series."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from evapsph.config import Domain
from evapsph.engine.solver import Simulation, SimulationUnstable


@dataclass
class Check:
    name: str
    measured: float
    reference: float
    tolerance: float
    unit: str = ""
    kind: str = "relative"  # relative error, "absolute" |measured - reference|, "max" (measured <= tolerance)
    #                         or "min" (measured >= tolerance)
    details: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)
    #: a known deficit, with its reason and where it is explained: the report marks the row
    #: "expected" instead of FAIL (it still counts as not passed)
    expected: str = ""

    @property
    def error(self) -> float:
        if self.kind == "relative":
            return abs(self.measured - self.reference) / abs(self.reference)
        if self.kind == "absolute":
            return abs(self.measured - self.reference)
        return self.measured

    @property
    def passed(self) -> bool:
        if self.kind == "min":
            return bool(self.measured >= self.tolerance)
        return bool(self.error <= self.tolerance)

    @property
    def result(self) -> str:
        """The report's verdict: pass, expected (a known deficit, with its reason) or FAIL."""
        if self.passed:
            return "pass"
        return f"expected: {self.expected}" if self.expected else "**FAIL**"


def variant_suffix(cfg, kernel: bool = True, h: bool = True) -> str:
    """Name suffix for a run off the default kernel (if ``kernel``), the default h of the
    hyperbolic kernel (if ``h``; a name that states h passes False), lattice or pair gradient."""
    tag = f", {cfg.numerics.kernel} kernel" if kernel and cfg.numerics.kernel != "hyperbolic" else ""
    if h and cfg.numerics.kernel == "hyperbolic" and cfg.domain.h_factor != Domain.model_fields["h_factor"].default:
        tag += f", h={cfg.domain.h_factor:g} dx"
    tag += f", {cfg.domain.lattice} lattice" if cfg.domain.lattice != "square" else ""
    return tag + (", gradient-corrected" if cfg.numerics.gradient_correction else "")


def advance_sampling(sim: Simulation, end: float, every: float, sample) -> list:
    out = [sample(sim)]
    k = 1
    while sim.t < end * (1 - 1e-12):
        sim.advance(min(k * every, end))
        sim.check()
        out.append(sample(sim))
        k += 1
    return out


def rayleigh_period(n: int, sigma: float, rho_l: float, rho_g: float, radius: float) -> float:
    """2D drop oscillation: omega_n^2 = n (n^2 - 1) sigma / ((rho_l + rho_g) R^3)."""
    return 2 * math.pi / math.sqrt(n * (n * n - 1) * sigma / ((rho_l + rho_g) * radius**3))


def _sign_changes(s: np.ndarray) -> np.ndarray:
    """Indices k with s[k] and s[k + 1] of opposite sign."""
    return np.flatnonzero(np.diff(np.sign(s)) != 0)


def oscillation_period(t: np.ndarray, signal: np.ndarray) -> float:
    """Mean period from the upward and downward zero crossings of a (mean-removed) signal."""
    s = signal - signal.mean()
    idx = _sign_changes(s)
    crossings = t[idx] - s[idx] * (t[idx + 1] - t[idx]) / (s[idx + 1] - s[idx])
    if crossings.size < 3:
        return float("nan")
    return float(2 * np.mean(np.diff(crossings)))


def damped_sine_fit(t: np.ndarray, signal: np.ndarray) -> dict:
    """Least-squares fit of c + A exp(-lambda t) sin(omega t + phi) to the whole record;
    returns the period 2 pi / omega, the decay rate lambda (negative: growing), the offset c
    and the amplitude A. Unlike :func:`oscillation_period` it is not biased by a decaying
    amplitude over a record that is not a whole number of periods. The crossings give the
    starting guess; nan if there are fewer than three or the fit does not converge."""
    from scipy.optimize import curve_fit

    t = np.asarray(t, dtype=float)
    s = np.asarray(signal, dtype=float)
    T0 = oscillation_period(t, s)
    nan = {"period": float("nan"), "decay_rate": float("nan"), "offset": float("nan"), "amplitude": float("nan")}
    if not np.isfinite(T0):
        return nan
    scale = float(np.abs(s - s.mean()).max()) or 1.0

    def model(tt, c, a, lam, w, ph):
        return c + a * np.exp(-lam * tt) * np.sin(w * tt + ph)

    w0 = 2 * np.pi / T0
    best = None
    for ph in (0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi):  # the phase is the one guess the crossings do not give
        try:
            p, _ = curve_fit(model, t - t[0], s / scale, p0=[0.0, 1.0, 0.0, w0, ph], maxfev=20000)
        except RuntimeError:
            continue
        res = float(np.sum((model(t - t[0], *p) - s / scale) ** 2))
        if best is None or res < best[0]:
            best = (res, p)
    if best is None:
        return nan
    c, a, lam, w, _ = best[1]
    return {"period": float(2 * np.pi / abs(w)), "decay_rate": float(lam), "offset": float(c * scale),
            "amplitude": float(abs(a) * scale)}


def decay_rate(t: np.ndarray, signal: np.ndarray) -> float:
    """Exponential decay rate (1/s) of a signal oscillating about zero (a mode moment about
    a round drop): least-squares slope of the log of its extreme |values| between successive
    zero crossings. The mean is not removed: over a decaying record it is not the level the
    signal oscillates about, and removing it makes alternate crests high and low."""
    s = np.asarray(signal)
    idx = _sign_changes(s)
    peaks = [(t[a + 1 + np.argmax(np.abs(s[a + 1:b + 1]))], np.abs(s[a + 1:b + 1]).max())
             for a, b in zip(idx[:-1], idx[1:])]
    if len(peaks) < 3:
        return float("nan")
    tp, ap = np.array(peaks).T
    return float(-np.polyfit(tp, np.log(ap), 1)[0])


def guard(name, fn, *args) -> list[Check]:
    """Run a check; an instability becomes a failed check that carries the message."""
    try:
        return fn(*args)
    except SimulationUnstable as err:
        return [Check(f"{name}: ran to the end", float("inf"), 0.0, 0.0, "", kind="max",
                      details={"message": str(err)})]
