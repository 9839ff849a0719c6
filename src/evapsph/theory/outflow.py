"""The quasi-steady Stefan outflow of a case at its start (:func:`stefan_outflow`).

u_s = D ln(1 + B) / (R ln(R_inf / R)) at the surface of a cylinder (R (1 - R / R_inf) for
a sphere), at the liquid's initial temperature: the speed that the drop's vapour pushes
the gas away with; ``u_top`` the same at the largest surface mass fraction the run can reach
(:func:`surface_bound`: a drop colder than its wet bulb heats towards it, and its outflow
grows with it). The sound speeds (:mod:`evapsph.theory.sound_speeds`), the clock's
check (:mod:`evapsph.engine.clock`) and the surface's start-up
(:mod:`evapsph.theory.start_up`) read it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from evapsph.theory import solutions as theory
from evapsph.physics.saturation import Saturation


@dataclass(frozen=True)
class Outflow:
    """The quasi-steady Stefan outflow of a case's smallest drop, without the clock."""
    u_s: float       # surface outflow D ln(1+B) / (R ln(R_inf/R)) (planar) or / (R (1 - R/R_inf)) [m/s]
    R: float         # the drop's equivalent radius [m]
    R_inf: float     # the outer radius the laws use [m]
    Y_s: float       # the surface mass fraction at the liquid's initial temperature
    lifetime: float  # the quasi-steady lifetime (2D law or sphere) [s]
    #: the outflow at the largest surface Y the run reaches (:func:`surface_bound`: a cold drop
    #: heats to its wet bulb), which the sound speeds must carry [m/s]
    u_top: float = 0.0


def stefan_outflow(cfg) -> Outflow | None:
    """The outflow at the initial surface state (None without evaporation or drops).

    R_inf is ``[domain] far_field_radius`` where it is set; otherwise the inner conformal
    radius of the square box (planar) or the distance from the drop to the nearest wall
    (axisymmetric)."""
    ev = cfg.evaporation
    if not ev.enabled or not cfg.droplets:
        return None
    liq, gas, dom = cfg.liquid, cfg.gas, cfg.domain
    R = min(d.equivalent_radius for d in cfg.droplets)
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
        return Outflow(0.0, R, R_inf, Y_s, math.inf)
    length = R * (1.0 - R / R_inf) if sphere else R * math.log(R_inf / R)

    def outflow(Y):
        return gas.D * math.log1p(theory.spalding(Y, Y_inf)) / length

    if sphere:
        life = theory.lifetime_sphere(R, R_inf, liq.rho, gas.rho, gas.D, Y_s, Y_inf)
    else:
        life = theory.lifetime_2d(R, R_inf, liq.rho, gas.rho, gas.D, Y_s, Y_inf)
    u_s = outflow(Y_s)
    top = surface_bound(cfg, ev.heat_transfer and ev.mass_transfer)
    return Outflow(u_s, R, R_inf, Y_s, life, outflow(top) if top > Y_s else u_s)


def case_wet_bulb(cfg) -> tuple[float, float] | None:
    """(T_wb, Y_s(T_wb)) of the case (:func:`evapsph.theory.solutions.wet_bulb` with the gas's
    T0, c_p, Y0 and Lewis number k / (rho c_p D), the liquid's latent heat and saturation law);
    None where the gas is saturated (no wet bulb)."""
    liq, gas = cfg.liquid, cfg.gas
    try:
        return theory.wet_bulb(gas.T0, gas.cp, liq.latent_heat, gas.k / (gas.rho * gas.cp * gas.D),
                               Saturation.from_config(cfg), gas.Y0)
    except ValueError:
        return None


def surface_bound(cfg, heat: bool) -> float:
    """The largest vapour mass fraction the gas can hold in a run: the saturation at the
    liquid's initial temperature, at its wet bulb (with heat transfer, where a cold drop
    heats to) and the gas's own Y0. It sets the Stefan factor of the diffusion limit."""
    top = max(float(Saturation.from_config(cfg)(cfg.liquid.T0)), cfg.gas.Y0)
    wb = case_wet_bulb(cfg) if heat else None
    return max(top, wb[1]) if wb is not None else top

