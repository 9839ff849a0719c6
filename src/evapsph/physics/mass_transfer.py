"""Vapour transport and interfacial mass transfer, paper eqs. (6), (7), (9)-(12),
docs/model.md section 6.

Eq. (9) says a particle's mass changes at mdot = m/(1 - Y) dY/dt, with dY/dt from the
Fick term of eq. (6). Written pairwise, gas-liquid (eq. 10) and gas-gas (eq. 12) in one
form:

    mdot_{i<-j} = m_i m_j (rhoD_i + rhoD_j) / (rho_i rho_j (1 - Y*_ij)) (Y_i - Y_j) F_ij

* gas i, liquid j (eq. 10): rhoD_j := rho_i D_g (so the factor is 2 m_l D_g / rho_l),
  Y_j = Y_s(T_l); Y* is ``evaporation.stefan_Y``: the pair mean (default), the
  interface value Y_s, or the gas value Y_g (the paper);
* gas i, gas j (eq. 12): Y* = (Y_i + Y_j)/2, the pair mean. As printed, eq. (12) uses
  1/(1 - Y_i), which is not antisymmetric: its pair sum is <= 0 and it destroys mass;
* gas i, wall j: as gas-gas with the wall's Dirichlet Y; the wall absorbs the vapour.

Reservoirs (``evaporation.reservoir_exchange``). The liquid holds Y_s and the walls hold
T_inf, Y_inf: they are reservoirs, and all the resistance between a reservoir particle
and a gas particle lies on the gas side. The default "interface" doubles the pair
coefficient of gas-liquid and gas-wall pairs, which puts the imposed value at the
interface (as the harmonic conductivity 4 k_l k_g/(k_l + k_g) -> 4 k_g does for heat);
"centre" (eq. 10 as printed) puts it at the reservoir particles' centres, half a
spacing inside. Measured on the frozen drop against the 2D law: "centre" reads 8.1 /
5.7 / 4.3 % low at dx = 0.06 / 0.04 / 0.03 mm, "interface" 1.2 / 0.8 / 0.65 % high.

The expression is symmetric in (i, j) apart from the sign of (Y_i - Y_j), and F_ij is
computed from the same r_ij^2 on both sides, so mdot_{i<-j} = -mdot_{j<-i} exactly: a
liquid particle loses what its gas neighbours gain. The transferred mass is pure
vapour: a gas particle's vapour mass M changes with its mass, dM_i = dm_i, and
Y_i = M_i/m_i. This is eq. (6) in conservative form: d(M/m)/dt = (1 - Y) mdot/m, the
Fick rate of eq. (6) (exactly so with Y* = Y_i). A harmonic mean of rho D (D_l = 0)
would switch evaporation off, hence the arithmetic form.
"""
from __future__ import annotations

from numba import njit

STEFAN_Y = {"mean": 0, "interface": 1, "gas": 2}


@njit(cache=True, inline="always")
def stefan_Y(mode, Y_gas, Y_liquid):
    """Y* of the gas-liquid Stefan factor."""
    if mode == 0:
        return 0.5 * (Y_gas + Y_liquid)
    if mode == 1:
        return Y_liquid
    return Y_gas


@njit(cache=True, inline="always")
def transfer_pair(m_i, m_j, rho_i, rho_j, rhoD_sum, Y_i, Y_j, Y_star, F):
    """Mass gained by i from j per unit time (negative: i loses)."""
    return m_i * m_j * rhoD_sum / (rho_i * rho_j * (1.0 - Y_star)) * (Y_i - Y_j) * F
