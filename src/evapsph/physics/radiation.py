"""Radiation from hot surroundings absorbed at the drop's surface (not in the paper).

A grey body of emissivity eps at temperature T_s under surroundings at T_w (the gas's far
temperature ``[gas] T0``) absorbs the net flux

    q'' = eps sigma_SB (T_w^4 - T_s^4)        [W/m^2]

(``[liquid] emissivity``, default 0: off). The gas is transparent. In SPH the surface is
the colour band, whose |grad c| integrates to the interface's length (planar, per unit
depth) or, axisymmetric, its area per radian. Each fluid particle holds V_i |grad c|_i of
it (two-sided colour gradient; axisymmetric, V_i the volume per radian and V_j in the
gradient the meridian areas). A gas particle hands its part over to its liquid neighbours
in proportion to V_l W_jl, so that the liquid particles carry the whole band as their
surface areas a_i, and absorb q''(T_i) a_i: dT_i/dt += q''(T_i) a_i / (m_i c_p,l). The
areas sum to the drop's perimeter within 1.7, 1.4 and 0.5 % at R/dx = 5, 10 and 15
(planar), and to its surface within 3.2 % at R/dx = 7.5 and 0.8 and 0.3 % at R/dx = 10 and
15 (axisymmetric; tests/test_radiation.py asserts R/dx = 10 in both). Handing the whole band to the liquid matters:
the liquid's own half, doubled, falls short by 4 % (planar) and 14 % (sphere) at R/dx = 10
and 7.5, because the inner half of a curved band is the smaller. The heat enters from outside; the energy budget adds it
(``Simulation.radiation_heat``).
"""
from __future__ import annotations

from numba import njit

SIGMA_SB = 5.670374419e-8  # W/(m^2 K^4), CODATA 2018 (exact in the 2019 SI)


@njit(cache=True, inline="always")
def net_flux(eps, T_w, T_s):
    """Absorbed grey-body flux q'' [W/m^2] at a surface temperature T_s."""
    return eps * SIGMA_SB * (T_w ** 4 - T_s ** 4)
