"""The evaporation clock: ``[evaporation] acceleration = K`` and where it holds.

The evaporation is quasi-steady and diffusion-controlled: its time scales (the liquid's
cooling R^2/alpha_l ~ 0.6 s, the vapour field R_inf^2/D ~ 0.1 s, the lifetime 8-47 s)
are 10^2-10^4 times those of the flow (sound crossing ~0.1 ms, capillary relaxation
~1 ms). The solver multiplies every transport rate by K (conduction and the latent-heat
sink, eq. 5; the gas-liquid and gas-gas vapour transfer, eqs. 6, 10, 12; the walls'
uptake; the mass source of eq. 3), so one unit of flow time carries K units of transport
time. This is the morphological acceleration factor of coastal models (Roelvink 2006,
Coastal Engineering 53, 277): with no flow the state at transport time K t is the K = 1
state at that time exactly; with flow it holds while the flow stays quasi-static against
the transport. Every time the user sees is transport (physical) time.

Where K breaks the physics, two numbers say it (:func:`assess`):

* the Stefan flow's Mach number K u_s / c_g, with u_s the quasi-steady outflow at the
  surface at the initial liquid temperature, or at the wet bulb for a drop that heats to it
  (``Outflow.u_top``): D ln(1+B) / (R ln(R_inf/R)) for the planar
  (2D) drop, D ln(1+B) / (R (1 - R/R_inf)) for the sphere of an axisymmetric run (2.6 x
  the 2D value at R_inf = 10 R): the flow the clock speeds up must stay nearly
  incompressible (density error ~ Ma^2); bound 0.17 under a clock (measured, below), 0.1 at K = 1;
* the drop's lifetime in flow time, t_life / K (the 2D law, or the sphere's, at the
  initial surface state), over the capillary time sqrt(rho_l R^3 / sigma): the drop must
  relax its shape many times while it shrinks; bound 50 (measured, :data:`LIFETIME_BOUND`).

R_inf is as :func:`evapsph.theory.outflow.stefan_outflow` takes it.

Past either bound the run warns (it still runs). At K = 1 there is no clock to lower:
the lifetime is the drop's own, and only the Mach bound warns, naming the gas sound
speed that meets it. The accepted maximum is
:data:`evapsph.config.ACCELERATION_MAX`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from evapsph.theory.outflow import stefan_outflow
from evapsph.theory.sound_speeds import sound_speeds

#: bounds of :func:`assess`: the Stefan Mach number of the gas at K = 1 (its sound speed), and
#: under a clock (K > 1) the accelerated Stefan Mach number and the lifetime in capillary times.
#: The clock's were 0.1 and 100 and flagged the sphere cases at K = 100, which measured equal
#: to the same runs at K = 25 (inside both bounds there) within the clock study's acceptance
#: over 0.1 s: interacting-evaporation-axisymmetric (Mach 0.16, 54 capillary times) d^2 within
#: 2.2e-4 of d0^2, liquid and interface T within 0.16 and 0.17 K; single-evaporation-axisymmetric
#: (0.108, 65.7) within 1e-5, 0.03 and 0.09 K. The bounds sit at those measured edges.
MACH_BOUND = 0.1
CLOCK_MACH_BOUND = 0.17
LIFETIME_BOUND = 50.0


@dataclass(frozen=True)
class ClockAssessment:
    K: float
    stefan_mach: float        # K u_s / c_g
    lifetime_ratio: float     # (t_life / K) / t_capillary
    lifetime: float           # quasi-steady lifetime at the initial state (2D or sphere) [s]

    sound_speed_gas: float = math.inf  # c_g the assessment used [m/s]

    @property
    def warning(self) -> str | None:
        if self.K == 1.0:
            # no clock: the lifetime is the physical one; only the gas's compressibility can be wrong
            if self.stefan_mach <= MACH_BOUND:
                return None
            return (f"the Stefan flow's Mach number u_s/c_g = {self.stefan_mach:.3g} exceeds {MACH_BOUND:g}: "
                    f"raise numerics.sound_speed_gas to at least "
                    f"{self.sound_speed_gas * self.stefan_mach / MACH_BOUND:.3g} m/s")
        bad = []
        if self.stefan_mach > CLOCK_MACH_BOUND:
            bad.append(f"the Stefan flow's Mach number K u_s/c_g = {self.stefan_mach:.3g} exceeds {CLOCK_MACH_BOUND:g}")
        if self.lifetime_ratio < LIFETIME_BOUND:
            bad.append(f"the lifetime in flow time is {self.lifetime_ratio:.3g} capillary times, below "
                       f"{LIFETIME_BOUND:g}")
        if not bad:
            return None
        return (f"[evaporation] acceleration = {self.K:g}: " + " and ".join(bad)
                + "; the accelerated flow is no longer quasi-static, lower the acceleration")


def assess(cfg) -> ClockAssessment | None:
    """The clock's two bounds for this case (None without evaporation or drops)."""
    out = stefan_outflow(cfg)
    if out is None:
        return None
    K = float(cfg.evaporation.acceleration)
    c_g = sound_speeds(cfg).gas
    if out.u_top == 0.0:
        return ClockAssessment(K, 0.0, math.inf, math.inf, c_g)
    liq = cfg.liquid
    mach = K * out.u_top / c_g
    t_cap = math.sqrt(liq.rho * out.R**3 / liq.sigma) if liq.sigma > 0 else 0.0
    ratio = (out.lifetime / K) / t_cap if t_cap > 0 else math.inf
    return ClockAssessment(K, mach, ratio, out.lifetime, c_g)
