"""Surface tension that varies with temperature, and the Marangoni (tangential) stress of
the CSF force (not in the paper, whose sigma is one number; docs/model.md section 4).

sigma_i is each particle's surface tension at its temperature: the linear law

    sigma(T) = sigma + sigma_T (T - T0_l)          ([liquid] sigma_T, N/(m K))

or, with ``[evaporation] variable_properties`` and the liquid named, the library's sigma of
the saturated liquid, tabulated (:mod:`evapsph.fluids.resolve`). Its gradient on the
interface band is the difference form of the SPH gradient,

    grad sigma_i = sum_j V_j (sigma_j - sigma_i) grad_i W_ij,

over every neighbour (the walls at their own temperatures), with the corrected gradient
``L`` where ``numerics.gradient_correction`` is on. The CSF force of eq. (16) becomes the
continuum surface stress of Brackbill et al. (1992) with a variable sigma,

    a_ST,i = 2 (sigma_i kappa_i n_i + |n_i| (I - n^_i n^_i) . grad sigma_i) / (rho_l + rho_g),

n_i the colour gradient that distributes the force (``csf_gradient``; in axisymmetric runs a
liquid ring's whole, not the half its normal force takes) and n^_i the unit normal: the
tangential part of grad sigma, spread over the band as the normal force is. The normal part
takes each particle's sigma_i, as does the Laplace jump of the gas-liquid pair pressure.
Like the normal force it is not pairwise; the solver tallies its net impulse with the
CSF's. It pulls the surface toward higher sigma (for sigma_T < 0, toward the cold side).
The band's loop is :func:`evapsph.engine.rates` ``marangoni_pass``; the laws and the pair
function are here. Verified against the parallel thermocapillary flow of two layers in a closed channel
(:func:`evapsph.theory.solutions.thermocapillary_layers`; tests/test_marangoni.py).
"""
from __future__ import annotations

from numba import njit, prange

from evapsph.physics.properties import table_value


@njit(cache=True, parallel=True)
def linear_surface_tension(T, sigma, sigma_T, T0, out):
    """``out_i`` = sigma + sigma_T (T_i - T0)."""
    for i in prange(T.size):
        out[i] = sigma + sigma_T * (T[i] - T0)


@njit(cache=True, parallel=True)
def tabulated_surface_tension(T, table, out):
    """``out_i``: sigma at T_i from ``table`` (:func:`evapsph.physics.saturation.make_table`),
    held at the grid's ends."""
    for i in prange(T.size):
        out[i] = table_value(T[i], table)


@njit(cache=True, inline="always")
def marangoni_acceleration(gsx, gsy, nix, niy, delta, rho_sum):
    """The tangential part of the surface stress: 2 delta (I - n^ n^) . grad sigma / (rho_l + rho_g),
    with ``delta`` = |n| of the force's colour gradient and n^ = (nix, niy) the unit normal."""
    c = 2.0 * delta / rho_sum
    gn = gsx * nix + gsy * niy
    return c * (gsx - gn * nix), c * (gsy - gn * niy)
