"""Weakly-compressible equation of state, paper eq. (8).

p_i = c_phase^2 (rho_i - rho_ref,phase) + p_r, with p_r = 150 Pa by default, which keeps
the pressure positive. Wall particles keep p = p_r (docs/model.md section 8).
"""
from __future__ import annotations

from numba import njit

from evapsph.physics.phases import BOUNDARY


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
