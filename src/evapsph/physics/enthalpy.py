"""Heat capacity that varies with temperature (``[evaporation] variable_properties``, not in
the paper, whose c_p is one number per phase): the energy of eq. 5 carried as enthalpy.

With c_p(T), m c_p T is no longer the energy a particle holds, and integrating
dT/dt = q / (m c_p(T)) does not keep sum m h(T) to round-off. Each phase has instead a
specific enthalpy table on the variable properties' grid,

    h(T_0) = c_p(T_0) T_0,   h(T_k+1) = h(T_k) + (c_p(T_k) + c_p(T_k+1)) / 2 (T_k+1 - T_k),

linear between the points and extrapolated linearly from the end intervals: h is exactly
c_p T for a constant c_p, and c_p(T) is the slope of h's segment at T (:func:`heat_capacity`),
so that h(T + dT) - h(T) = c_p dT within a segment. The transport integrates h,
h += dt c_p(T) dT/dt, and takes T = h^-1 (:func:`temperature`, exact within round-off); the
energy audit, the transferred mass's sensible heat and the merges of two particles (which
average h, not T) take h(T) (:func:`enthalpy`). The tables are ``enthalpy_tables``: one
row per phase (gas, liquid, the walls the gas's), in the format of
:func:`evapsph.physics.saturation.make_table`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from evapsph.physics.saturation import make_table, tabulated


def enthalpy_table(T, cp) -> np.ndarray:
    """h on the uniform grid T from c_p on it (trapezoids from h(T_0) = c_p(T_0) T_0)."""
    T, cp = np.asarray(T, dtype=np.float64), np.asarray(cp, dtype=np.float64)
    h = np.empty(T.size)
    h[0] = cp[0] * T[0]
    for k in range(1, T.size):
        h[k] = h[k - 1] + 0.5 * (cp[k - 1] + cp[k]) * (T[k] - T[k - 1])
    return make_table(T, h)


def enthalpy_tables(T, cp_gas, cp_liquid) -> np.ndarray:
    """The rows (gas, liquid, walls: the gas's) of the phases' enthalpy tables."""
    gas = enthalpy_table(T, cp_gas)
    return np.stack([gas, enthalpy_table(T, cp_liquid), gas])


@njit(cache=True, inline="always")
def enthalpy(T, table):
    """h(T)."""
    return tabulated(T, table)


@njit(cache=True, inline="always")
def heat_capacity(T, table):
    """c_p(T): the slope of h's segment at T."""
    n = table.size - 2
    k = min(max(int(math.floor((T - table[0]) * table[1])), 0), n - 2)
    return (table[3 + k] - table[2 + k]) * table[1]


@njit(cache=True, inline="always")
def temperature(h, table):
    """T(h), the inverse of :func:`enthalpy` (h rises with T)."""
    n = table.size - 2
    lo = 0
    hi = n - 2
    while lo < hi:  # the last segment whose start lies at or below h (the first or the last beyond the ends)
        mid = (lo + hi + 1) // 2
        if table[2 + mid] <= h:
            lo = mid
        else:
            hi = mid - 1
    return table[0] + (lo + (h - table[2 + lo]) / (table[3 + lo] - table[2 + lo])) / table[1]


@njit(cache=True, parallel=True)
def enthalpies(m, T, phase, tables, out):
    """``out_i`` = m_i h(T_i) of each particle with its phase's table."""
    for i in prange(m.size):
        out[i] = m[i] * enthalpy(T[i], tables[phase[i]])


@njit(cache=True, parallel=True)
def heat_capacities(T, phase, tables, out):
    """``out_i`` = c_p(T_i) of each particle with its phase's table."""
    for i in prange(T.size):
        out[i] = heat_capacity(T[i], tables[phase[i]])
