"""Continuum surface force (CSF) with a colour function, paper eqs. (13)-(16),
docs/model.md section 4.

    c_bar_i = sum_j V_j c_j W_ij                       (13)  all phases, self included
    n_i     = sum_j V_j (c_bar_j - c_bar_i) grad_i W_ij (14)  points into the liquid
    n^_i    = n_i/|n_i| if |n_i| > xi else 0,  xi = 1e-4/h (the paper's threshold)
    kappa_i = -sum_j V_j (n^_j - n^_i) . grad_i W_ij    (15)  = +1/R for a drop
    a_ST,i  = 2 sigma kappa_i n_i / (rho_l + rho_g)      (16)  Brackbill's density-scaled CSF

Eq. (16) is ambiguous as printed; the density-scaled reading gives the gas and liquid
particles of the interface band the same acceleration, and its integral across the
band is the Laplace jump sigma kappa.

Corrections, each an option with the paper's reading available:

* ``colour_normalised``: eq. (13) divided by sum_j V_j W_ij, so that c_bar is exactly
  1 in the liquid and 0 in the gas on any lattice (plain summation reads 1.065 at
  h = 1.3 dx and gives the bulk spurious normals);
* ``curvature = "corrected"``: the divergence of eq. (15) taken over the neighbours
  that have a normal and divided by its own first moment sum_j V_j r_ij^2 |g_ij| / d
  (Adami et al. 2010), exact for a linear normal field also where the band of normals
  ends inside the support;
* ``csf_gradient = "colour"`` (default): the n in the force of eq. (16) is eq. (14) taken
  on the raw colour c instead of c_bar, n_i = sum_j V_j (c_j - c_i) grad_i W_ij; the unit
  normals and the curvature still come from c_bar. This is the discrete balance with the
  pair pressure (``numerics.cross_phase_pressure = "balanced"``, :mod:`evapsph.physics.momentum`):
  there a liquid particle of the band at the uniform Laplace pressure p_g + sigma kappa
  feels the net pressure force 2 V^2 sigma kappa sum_{j gas} grad_i W_ij, and eq. (16)
  with the raw-colour n is exactly its opposite, particle by particle. With c_bar
  (smoothed twice) the force has the same integral but a wider profile: on the
  R/dx = 15 drop it reaches 3.4 dx into the liquid (the raw colour: 2.1 dx) and puts
  6.5 % of its total below 1.5 dx (1.1 %), where no pressure force answers it.

The CSF force is not pairwise, so it does not conserve momentum exactly; the solver
tallies its net impulse, which vanishes by symmetry on a symmetric drop.

The loops live in :mod:`evapsph.engine.rates` (fused with the other pair sums); the pair
functions are here.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def normal_pair(V_j, cbar_i, cbar_j, g, rx, ry):
    """Contribution of j to n_i, eq. (14)."""
    c = V_j * (cbar_j - cbar_i) * g
    return c * rx, c * ry


@njit(cache=True, inline="always")
def curvature_pair(V_j, g, rx, ry, nix, niy, njx, njy):
    """Contribution of j to kappa_i (eq. 15) and to its first-moment normaliser."""
    return -V_j * g * ((njx - nix) * rx + (njy - niy) * ry), -V_j * g * (rx * rx + ry * ry)


@njit(cache=True, inline="always")
def csf_acceleration(sigma, kappa, nx, ny, rho_liquid, rho_gas):
    """Eq. (16), density-scaled."""
    c = 2.0 * sigma * kappa / (rho_liquid + rho_gas)
    return c * nx, c * ny
