"""Continuity, paper eq. (3), in the volume form of docs/model.md section 2.

    d rho_i/dt = rho_i sum_j V_j u_ij . grad_i W_ij  +  rho_i mdot_i / m_i

The first term is valid across the density jump (each particle's volume follows the
flow); the second is the mass source of interfacial transfer (zero without evaporation).
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def density_rate_pair(rho_i, V_j, g, rx, ry, uijx, uijy):
    """Contribution of neighbour j to d rho_i/dt (grad_i W_ij = g r_ij)."""
    return rho_i * V_j * g * (uijx * rx + uijy * ry)


@njit(cache=True, inline="always")
def density_source(rho_i, m_i, mdot_i):
    """Mass-source term rho_i mdot_i / m_i of eq. (3)."""
    return rho_i * mdot_i / m_i
