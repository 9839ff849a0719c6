"""Temperature-dependent transport properties (``[evaporation] variable_properties``; not in
the paper, which holds every property at one temperature).

Each particle carries its own conductivity k_i, viscosity mu_i and, in the gas,
diffusivity D_i, read at its temperature from tables the named fluids give
(:mod:`evapsph.fluids.resolve`: k and mu of the liquid and of the carrier gas from the
property library, D from Fuller's correlation at (T, p), on a uniform grid of T; linear
between the points, held at the grid's ends). The walls take the gas's. The gas is the
carrier's k, mu and D at its temperature: the vapour fraction does not enter them yet.

The pairs of eqs. 4, 5, 10 and 12 then take

    k_ij = 4 k_i k_j / (k_i + k_j)          (twice the harmonic mean, as the constant model's table)
    mu_ij = 2 mu_i mu_j / (mu_i + mu_j)     (the harmonic mean, as the constant model's table)
    (rho D)_ij = rho_i D_i + rho_j D_j      (gas-gas and gas-wall, eq. 12)
    2 rho_g D_g                             (gas-liquid, eq. 10, the gas member's D)

which stay symmetric in i and j, so heat and vapour are exchanged pair by pair and the
budgets close to round-off as with constant properties. With ``reservoir_exchange =
"interface"`` a pair with a wall takes 2 x 2 k of its fluid member, as the constant table does.
"""
from __future__ import annotations

from numba import njit, prange

from evapsph.physics.phases import LIQUID
from evapsph.physics.saturation import tabulated


@njit(cache=True, inline="always")
def table_value(T, table):
    """``table`` = [T_0, 1/dT, f_0, f_1, ...] (:func:`evapsph.physics.saturation.make_table`)
    at T: :func:`evapsph.physics.saturation.tabulated`, held at the grid's ends."""
    top = table[0] + (table.size - 3) / table[1]
    return tabulated(min(max(T, table[0]), top), table)


@njit(cache=True, parallel=True)
def local_property(T, phase, liquid, gas, out):
    """``out_i``: a property at each particle's temperature, from the ``liquid`` table for a
    liquid particle and the ``gas`` table for a gas or wall particle."""
    for i in prange(T.size):
        out[i] = table_value(T[i], liquid if phase[i] == LIQUID else gas)


@njit(cache=True, inline="always")
def pair_viscosity(mu_i, mu_j):
    """mu_ij of eq. 4: the harmonic mean 2 mu_i mu_j / (mu_i + mu_j), 0 if both vanish."""
    return 2.0 * mu_i * mu_j / (mu_i + mu_j) if mu_i + mu_j > 0.0 else 0.0


@njit(cache=True, inline="always")
def pair_conductivity(k_i, k_j, wall_i, wall_j, reservoir):
    """k_ij of eq. 5 from the two members' k: 4 k_i k_j / (k_i + k_j); a pair with a wall
    under ``reservoir`` != 1 takes 2 reservoir k of its fluid member."""
    if reservoir != 1.0 and wall_i != wall_j:
        return 2.0 * reservoir * (k_j if wall_i else k_i)
    return 4.0 * k_i * k_j / (k_i + k_j)
