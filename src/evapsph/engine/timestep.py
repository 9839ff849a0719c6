"""Time-step limits, docs/model.md section 9.

dt = min( CFL h / c_max,                       acoustic (the paper's only limit)
          0.125 h^2 / nu_max,                  viscous
          h / (alpha c_max),                   artificial viscosity (alpha > 0)
          0.125 h^2 / alpha_max,               conduction  (when heat transfer is on)
          0.125 h^2 (1 - Y_top) / D,           vapour diffusion (when transfer is on; Y_top the
                                               largest surface Y: the Stefan factor 1/(1 - Y);
                                               here the start's, lowered each step to the
                                               liquid's Y_s by Transport.update_transport_limit)
          0.25 sqrt(rho_bar h^3 / (2 pi sigma)),  capillary, rho_bar = (rho_l + rho_g)/2
          0.25 sqrt(h / |a|_max) )             body force
"""
from __future__ import annotations

import math

from numba import njit

from evapsph.theory.outflow import case_wet_bulb, surface_bound
from evapsph.theory.sound_speeds import sound_speeds

from evapsph.physics.phases import BOUNDARY


#: the limits of the transport (they bound K dt under the evaporation clock)
TRANSPORT_LIMITS = ("conduction", "diffusion")


def fixed_limits(cfg, h: float, heat: bool = False, mass: bool = False) -> dict[str, float]:
    """The limits that do not change during a run, by name (with variable properties, at
    the largest k and D of their tables)."""
    liq, gas, num = cfg.liquid, cfg.gas, cfg.numerics
    speeds = sound_speeds(cfg)
    c_max = max(speeds.liquid, speeds.gas)
    lim = {"acoustic": num.cfl * h / c_max}
    k_l, k_g, D, mu_l, mu_g = liq.k, gas.k, gas.D, liq.mu, gas.mu
    tables = cfg.property_tables
    if tables:  # the largest each takes over the run's temperatures (physics/properties.py)
        k_l, k_g, D, mu_l, mu_g = (float(max(tables[key])) for key in ("k_liquid", "k_gas", "D", "mu_liquid", "mu_gas"))
        if "k_vapour" in tables:  # the gas mixed with the vapour: the larger of the two species'
            k_g, mu_g = max(k_g, float(max(tables["k_vapour"]))), max(mu_g, float(max(tables["mu_vapour"])))
    nu = max(mu_l / liq.rho, mu_g / gas.rho)
    if nu > 0:
        lim["viscous"] = 0.125 * h * h / nu
    if num.artificial_viscosity > 0:  # its viscosity alpha h c / 8 (physics/artificial_viscosity.py)
        lim["artificial viscosity"] = h / (num.artificial_viscosity * c_max)
    cp_l, cp_g = liq.cp, gas.cp
    if tables:  # the smallest c_p of each phase's table (physics/enthalpy.py)
        cp_l, cp_g = float(min(tables["cp_liquid"])), float(min(tables["cp_gas"]))
    if heat:
        alpha = max(k_l / (liq.rho * cp_l), k_g / (gas.rho * cp_g))
        lim["conduction"] = 0.125 * h * h / alpha
    if mass:
        if D > 0:
            # the Stefan factor 1/(1 - Y) of eqs. 10, 12 multiplies the diffusivity
            lim["diffusion"] = 0.125 * h * h * (1.0 - surface_bound(cfg, heat)) / D
    if num.surface_tension and liq.sigma > 0:
        rho_bar = 0.5 * (liq.rho + gas.rho)
        lim["capillary"] = 0.25 * math.sqrt(rho_bar * h**3 / (2 * math.pi * largest_sigma(cfg, heat)))
    return lim


def largest_sigma(cfg, heat: bool = False) -> float:
    """The largest sigma of the run: the typed one; with sigma_T's linear law
    (physics/marangoni.py) its largest over the temperatures the run starts with and, with
    heat transfer, the wet bulb its surface cools toward; with the liquid's sigma(T) table,
    the table's largest."""
    liq, gas, tables = cfg.liquid, cfg.gas, cfg.property_tables
    if liq.sigma_T != 0.0:
        temps = [liq.T0, gas.T0]
        wb = case_wet_bulb(cfg) if heat else None
        if wb is not None:
            temps.append(wb[0])
        return max(liq.sigma + liq.sigma_T * (T - liq.T0) for T in temps)
    if tables is not None:
        return max(liq.sigma, float(max(tables["sigma"])))
    return liq.sigma


@njit(cache=True)
def max_acceleration(acc, acc_st, phase, gx, gy):
    a2 = 0.0
    for i in range(phase.size):
        if phase[i] != BOUNDARY:
            ax = acc[i, 0] + acc_st[i, 0] + gx
            ay = acc[i, 1] + acc_st[i, 1] + gy
            a2 = max(a2, ax * ax + ay * ay)
    return math.sqrt(a2)


def force_limit(a_max: float, h: float) -> float:
    return 0.25 * math.sqrt(h / a_max) if a_max > 0 else math.inf
