"""Artificial stress, paper eqs. (17)-(19) (Qiang et al.; Monaghan's form), docs/model.md
section 4. Applied between particles of the same phase:

    a_AS,i = -(1/m_i) sum_j (V_i^2 + V_j^2) f_ij^n R~_ij grad_i W_ij
    f_ij   = W(r_ij) / W(dx)          (the paper's "Delta p" is the initial spacing)
    R~_ij  = (rho_i S_j + rho_j S_i) / (rho_i + rho_j)
    S_k    = -eps1 p_k  (p_k < 0),  eps2 p_k  (p_k > 0),   n = 4

eps1 = 0.3 (``artificial_stress_eps``) acts in tension, where the tensile instability is.
eps2 (``artificial_stress_eps2``) defaults to 0, Monaghan's (2000) form for fluids, not to
the 0.3 of eqs. 17-19 read with both coefficients: applied between same-phase particles only, a compressive S_k pushes the
liquid's interface band outwards by about 0.3 x the Laplace gauge pressure that nothing on
the gas side answers. Measured with the balanced pair pressure: eps2 = 0.3 takes the static
drop's jump from +2.7 % to -6.9 % at R/dx = 15 and leaves the square drop at max/min radius
1.148 (outermost-particle measure) with a liquid particle 3 h out of the surface at 5 ms; with eps2 = 0 1.114 and none.

The pressure in S_k is the gauge pressure p - p_r by default
(``numerics.artificial_stress_pressure = "gauge"``). With the absolute pressure (the
paper's reading) S_k = 0.3 p is never zero, since p_r = 150 Pa keeps p > 0: every
interface particle is pushed towards the other phase by 0.3 p_r = 45 Pa that nothing
balances, and the static drop's gas reaches 5 m/s within 0.5 ms (measured).
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def stress_coefficient(p, eps1, eps2):
    """S_k of eq. (19)."""
    return -eps1 * p if p < 0.0 else eps2 * p


@njit(cache=True, inline="always")
def int_power(f, n):
    r = 1.0
    for _ in range(n):
        r *= f
    return r


@njit(cache=True, inline="always")
def artificial_stress_pair(Vi2, Vj2, rho_i, rho_j, S_i, S_j, w, inv_w_dx, n_exp, g, rx, ry):
    """Force (times m_i) on i from same-phase neighbour j: returns (fx, fy)."""
    f = int_power(w * inv_w_dx, n_exp)
    R = (rho_i * S_j + rho_j * S_i) / (rho_i + rho_j)
    c = -(Vi2 + Vj2) * f * R * g
    return c * rx, c * ry
