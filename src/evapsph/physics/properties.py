"""Temperature-dependent transport properties (``[evaporation] variable_properties``; not in
the paper, which holds every property at one temperature).

Each particle carries its own conductivity k_i, viscosity mu_i and, in the gas,
diffusivity D_i, read at its temperature from tables the named fluids give
(:mod:`evapsph.fluids.resolve`: k and mu of the liquid and of the carrier gas from the
property library, D from Fuller's correlation at (T, p), on a uniform grid of T; linear
between the points, held at the grid's ends). The walls take the gas's. The gas is the
carrier's k, mu and D at its temperature, mixed with the vapour's k and mu at its vapour
mole fraction x_v = (Y/M_v) / (Y/M_v + (1 - Y)/M_a) where the library has the vapour's
(:func:`mixture_property`; Poling, Prausnitz & O'Connell 2001, sections 9-5 and 10-6):

    mu_mix = sum_i x_i mu_i / sum_j x_j Phi_ij            (Wilke 1950)
    k_mix  = sum_i x_i k_i / sum_j x_j Phi_ij             (Wassiljewa, with Mason & Saxena's
                                                            A_ij = Phi_ij, epsilon = 1)
    Phi_ij = [1 + (mu_i/mu_j)^(1/2) (M_j/M_i)^(1/4)]^2 / [8 (1 + M_i/M_j)]^(1/2)

The binary diffusivity D does not depend on the composition (an ideal gas).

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
from evapsph.physics.saturation import tabulated_held


@njit(cache=True, inline="always")
def table_value(T, table):
    """``table`` = [T_0, 1/dT, f_0, f_1, ...] (:func:`evapsph.physics.saturation.make_table`)
    at T, held at the grid's ends (:func:`evapsph.physics.saturation.tabulated_held`)."""
    return tabulated_held(T, table)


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


@njit(cache=True, inline="always")
def wilke_phi(mu_i, mu_j, M_i, M_j):
    """Wilke's interaction parameter Phi_ij of species i with j."""
    return (1.0 + (mu_i / mu_j) ** 0.5 * (M_j / M_i) ** 0.25) ** 2 / (8.0 * (1.0 + M_i / M_j)) ** 0.5


@njit(cache=True, inline="always")
def mixture_value(f_v, f_a, mu_v, mu_a, Y, M_v, M_a):
    """A property f (mu: Wilke; k: Wassiljewa-Mason-Saxena) of the vapour-carrier mixture of
    vapour mass fraction Y, from the pure species' f and mu; exactly the carrier's at Y = 0."""
    if Y <= 0.0:
        return f_a
    n_v = Y / M_v
    x_v = n_v / (n_v + (1.0 - Y) / M_a)
    x_a = 1.0 - x_v
    if x_a <= 0.0:
        return f_v
    return (x_v * f_v / (x_v + x_a * wilke_phi(mu_v, mu_a, M_v, M_a))
            + x_a * f_a / (x_a + x_v * wilke_phi(mu_a, mu_v, M_a, M_v)))


@njit(cache=True, parallel=True)
def mixture_property(T, Y, phase, liquid, carrier, vapour, mu_carrier, mu_vapour, M_v, M_a, out):
    """``out_i``: a property (k or mu) at each particle's temperature: the ``liquid`` table's for
    a liquid particle, the mixture of the ``carrier`` and ``vapour`` tables' at its Y for a gas
    or wall particle (:func:`mixture_value`, with the viscosity tables ``mu_carrier``, ``mu_vapour``)."""
    for i in prange(T.size):
        t = T[i]
        if phase[i] == LIQUID:
            out[i] = table_value(t, liquid)
        else:
            out[i] = mixture_value(table_value(t, vapour), table_value(t, carrier), table_value(t, mu_vapour),
                                   table_value(t, mu_carrier), Y[i], M_v, M_a)


@njit(cache=True)
def mixture_values(f_v, f_a, mu_v, mu_a, Y, M_v, M_a, out):
    """:func:`mixture_value` over arrays (the 1D reference's faces)."""
    for i in range(Y.size):
        out[i] = mixture_value(f_v[i], f_a[i], mu_v[i], mu_a[i], Y[i], M_v, M_a)
