"""Artificial viscosity (Monaghan 1992), an option not in the paper: ``[numerics]
artificial_viscosity`` = alpha (default 0, off).

Between two approaching particles of one phase (u_ij . r_ij < 0)

    Pi_ij = -alpha c h (u_ij . r_ij) / (rho_bar (r_ij^2 + eta^2)),   rho_bar = (rho_i + rho_j) / 2,

with c the phase's numerical sound speed, adds m_i m_j Pi_ij grad_i W_ij to the force on j
and its opposite to the force on i (antisymmetric: momentum is kept pair by pair; a rigid
translation or rotation has u_ij . r_ij = 0 and feels none). In the continuum it is a
viscosity nu ~ alpha h c / 8 (2D) acting on compression only, which damps the acoustic modes
that the weakly compressible fluid adds to an incompressible one: the breathing mode of a
drop whose sound speed is low (docs/model.md, "Strong evaporation"). It stays within each
phase (a gas-liquid pair has no common sound speed) and off the walls.

In the axisymmetric mode the pair term takes the pair's mid radius, as the physical
viscosity's does (:mod:`evapsph.physics.axisymmetric`).
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def artificial_viscosity_pair(alpha, c, h, eta2, rho_i, rho_j, V_i, V_j, g, rx, ry, uijx, uijy):
    """Force (times the ring weight in axisymmetric runs) on i from j: returns (fx, fy);
    grad_i W_ij = g r_ij."""
    vr = uijx * rx + uijy * ry
    if vr >= 0.0:
        return 0.0, 0.0
    pi_ij = -alpha * c * h * vr / ((rx * rx + ry * ry + eta2) * 0.5 * (rho_i + rho_j))
    f = -rho_i * rho_j * V_i * V_j * pi_ij * g
    return f * rx, f * ry
