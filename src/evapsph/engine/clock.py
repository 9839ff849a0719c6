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
  surface at the initial liquid temperature: D ln(1+B) / (R ln(R_inf/R)) for the planar
  (2D) drop, D ln(1+B) / (R (1 - R/R_inf)) for the sphere of an axisymmetric run (2.6 x
  the 2D value at R_inf = 10 R): the flow the clock speeds up must stay nearly
  incompressible (density error ~ Ma^2); bound 0.1;
* the drop's lifetime in flow time, t_life / K (the 2D law, or the sphere's, at the
  initial surface state), over the capillary time sqrt(rho_l R^3 / sigma): the drop must
  relax its shape many times while it shrinks; bound 100.

R_inf is ``[domain] far_field_radius`` where it is set; otherwise the inner conformal
radius of the square box (planar) or the distance from the drop to the nearest wall
(axisymmetric).

Past either bound the run warns (it still runs). At K = 1 there is no clock to lower:
the lifetime is the drop's own, and only the Mach bound warns, naming the gas sound
speed that meets it. The accepted maximum is
:data:`evapsph.config.ACCELERATION_MAX`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from evapsph.analysis import theory
from evapsph.physics.saturation import Saturation

#: bounds of :func:`assess`
MACH_BOUND = 0.1
LIFETIME_BOUND = 100.0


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
        if self.stefan_mach > MACH_BOUND:
            bad.append(f"the Stefan flow's Mach number K u_s/c_g = {self.stefan_mach:.3g} exceeds {MACH_BOUND:g}")
        if self.lifetime_ratio < LIFETIME_BOUND:
            bad.append(f"the lifetime in flow time is {self.lifetime_ratio:.3g} capillary times, below "
                       f"{LIFETIME_BOUND:g}")
        if not bad:
            return None
        return (f"[evaporation] acceleration = {self.K:g}: " + " and ".join(bad)
                + "; the accelerated flow is no longer quasi-static, lower the acceleration")


def assess(cfg) -> ClockAssessment | None:
    """The clock's two bounds for this case (None without evaporation or drops)."""
    ev = cfg.evaporation
    if not ev.enabled or not cfg.droplets:
        return None
    K = float(ev.acceleration)
    liq, gas = cfg.liquid, cfg.gas
    R = min(d.equivalent_radius for d in cfg.droplets)
    dom = cfg.domain
    sphere = dom.geometry == "axisymmetric"
    if dom.far_field_radius:
        R_inf = dom.far_field_radius
    elif sphere:
        d = cfg.droplets[0]
        R_inf = min(dom.width, d.y, dom.height - d.y)
    else:
        R_inf = theory.conformal_radius_square(min(dom.width, dom.height))
    R_inf = max(R_inf, 1.5 * R)
    Y_s = float(Saturation.from_config(cfg)(liq.T0))
    Y_inf = gas.Y0
    if Y_s <= Y_inf or gas.D <= 0:
        return ClockAssessment(K, 0.0, math.inf, math.inf)
    lnB = math.log1p(theory.spalding(Y_s, Y_inf))
    if sphere:
        u_s = gas.D * lnB / (R * (1.0 - R / R_inf))
        life = theory.lifetime_sphere(R, R_inf, liq.rho, gas.rho, gas.D, Y_s, Y_inf)
    else:
        u_s = gas.D * lnB / (R * math.log(R_inf / R))
        life = theory.lifetime_2d(R, R_inf, liq.rho, gas.rho, gas.D, Y_s, Y_inf)
    mach = K * u_s / cfg.numerics.sound_speed_gas
    t_cap = math.sqrt(liq.rho * R**3 / liq.sigma) if liq.sigma > 0 else 0.0
    ratio = (life / K) / t_cap if t_cap > 0 else math.inf
    return ClockAssessment(K, mach, ratio, life, cfg.numerics.sound_speed_gas)
