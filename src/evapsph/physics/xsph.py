"""XSPH velocity correction, paper eq. (21), applied to positions only (docs/model.md
section 4):

    dr_i/dt = u_i + eps sum_j 2 m_j / (rho_i + rho_j) (u_j - u_i) W_ij,   eps = 0.05
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def xsph_pair(eps, m_j, rho_i, rho_j, w, uijx, uijy):
    """Contribution of j to the position-velocity correction of i (u_ij = u_i - u_j)."""
    c = -eps * 2.0 * m_j / (rho_i + rho_j) * w
    return c * uijx, c * uijy
