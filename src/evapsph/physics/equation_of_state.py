"""Weakly-compressible equation of state, paper eq. (8).

p_i = c_phase^2 (rho_i - rho_ref,phase) + p_r, with p_r = 150 Pa by default, which keeps
the pressure positive. Wall particles keep p = p_r (docs/model.md section 8).

The liquid's thermal expansion (``[liquid] expansion_coefficient`` beta, not in the paper;
off by default): a liquid particle's reference density is rho_l / (1 + beta (T_i - T0_l)),
so that a heated liquid expands at the pressure it had (:func:`update_pressure_expanding`).
"""
from __future__ import annotations

from numba import njit

from evapsph.physics.phases import BOUNDARY, LIQUID


@njit(cache=True, inline="always")
def pressure(rho, rho_ref, c, p_ref):
    """Eq. (8)."""
    return c * c * (rho - rho_ref) + p_ref


def density_for_pressure(p, rho_ref, c, p_ref):
    """Inverse of eq. (8): the density at which a phase has pressure p."""
    return rho_ref + (p - p_ref) / (c * c)


@njit(cache=True)
def update_pressure(rho, phase, rho_ref, c, p_ref, p):
    for i in range(rho.size):
        ph = phase[i]
        if ph == BOUNDARY:
            p[i] = p_ref
        else:
            p[i] = pressure(rho[i], rho_ref[ph], c[ph], p_ref)


@njit(cache=True, inline="always")
def expanded_density(rho_l, beta, T, T0):
    """The liquid's reference density at T: rho_l / (1 + beta (T - T0))."""
    return rho_l / (1.0 + beta * (T - T0))


@njit(cache=True)
def update_pressure_expanding(rho, phase, T, rho_ref, c, p_ref, beta, T0, p):
    """Eq. (8) with the liquid's reference density at each particle's temperature."""
    for i in range(rho.size):
        ph = phase[i]
        if ph == BOUNDARY:
            p[i] = p_ref
        elif ph == LIQUID:
            p[i] = pressure(rho[i], expanded_density(rho_ref[ph], beta, T[i], T0), c[ph], p_ref)
        else:
            p[i] = pressure(rho[i], rho_ref[ph], c[ph], p_ref)
