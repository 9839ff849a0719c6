"""The start-up of the surface mass fraction (``[evaporation] surface_ramp``).

At t = 0 the gas next to a drop holds Y0 and the liquid Y_s: a jump across one spacing.
The first gas particles fill with vapour within about dx^2 / D, and as the particle model
keeps each gas particle's air (:mod:`evapsph.physics.mass_transfer`), a particle that fills
from Y0 to Y_s grows by (1 - Y0) / (1 - Y_s): it has to push its neighbours out by

    delta = dx (Y_s - Y0) / (1 - Y_s)

within that time. Near boiling, in a light or a fast-diffusing gas that is faster than
the weakly compressible gas can follow, and the gas is crushed: a drop at Y_s = 0.667 in a
gas ten times lighter than its liquid with D = 2e-3 m^2/s had a gas particle 54 % over
its density after the first step at c_g = 80 m/s, and stopped at 50 % within 1.7 us even
at c_g = 2000 m/s.

The remedy: the surface value rises from Y0 to Y_s(T) linearly over a start-up time t_r
in which the fill's outflow delta / t_r stays at Mach 0.1 of the gas,

    t_r = K_0 delta / (0.1 c_g)   where that exceeds the fill time dx^2 / D, else 0,

with K_0 the evaporation clock's factor at t = 0 (1 when the clock ramps, the default) and
c_g the gas's sound speed (:mod:`evapsph.theory.sound_speeds`). It goes to zero with dx,
so a resolution study converges to the model without it, and the 1D reference
(:mod:`evapsph.analysis.transient_drop`) takes the same ramp, so the two solve the same
problem. The paper's drops fill slower than that by diffusion, and get none.
"""
from __future__ import annotations

from dataclasses import dataclass

from evapsph.theory.outflow import stefan_outflow
from evapsph.theory.sound_speeds import MACH, sound_speeds


@dataclass(frozen=True)
class Ramp:
    """The surface mass fraction's start-up: its time (0: none) and why."""
    time: float
    why: str

    @property
    def note(self) -> str:
        """The line ``run.log`` gets."""
        return f"surface start-up: {self.time:.3g} s ({self.why})" if self.time else f"surface start-up: none ({self.why})"


def surface_ramp(cfg) -> Ramp:
    """The start-up time of the surface mass fraction: a number as given, "auto" as above."""
    ev = cfg.evaporation
    given = ev.surface_ramp
    if given != "auto":
        return Ramp(float(given), "given")
    out = stefan_outflow(cfg)
    if out is None or ev.frozen or not ev.mass_transfer or not out.Y_s > cfg.gas.Y0:
        return Ramp(0.0, "no evaporation to start")
    dx, D = cfg.domain.dx, cfg.gas.D
    delta = dx * (out.Y_s - cfg.gas.Y0) / (1.0 - out.Y_s)
    K0 = 1.0 if ev.acceleration_ramp > 0 else float(ev.acceleration)
    c_g = sound_speeds(cfg).gas
    t_r = K0 * delta / (MACH * c_g)
    t_fill = dx * dx / D if D > 0 else float("inf")
    if t_r <= t_fill:
        return Ramp(0.0, f"diffusion fills the first gas layer in {t_fill:.3g} s, slower than Mach {MACH:g} needs")
    return Ramp(t_r, f"the first gas layer grows by {delta:.3g} m; at Mach {MACH:g} of c_g = {c_g:.3g} m/s")
