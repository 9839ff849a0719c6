"""Kernel gradient correction of the pair pressure (``numerics.gradient_correction``), an
option beside paper eq. (4); off by default.

    M_i = sum_j V_j r_ij (x) grad_i W_ij,   L_i = -M_i^{-1}          (Bonet & Lok 1999)
    grad~_i W_ij = 1/2 (L_i + L_j) grad_i W_ij

-M_i is the identity in the continuum; L_i makes sum_j V_j (f_j - f_i) L_i grad_i W_ij exact
for a linear f on any arrangement. The pair average keeps grad~_i W_ij = -grad~_j W_ji, so the
corrected pair pressure stays antisymmetric and momentum is conserved pair by pair.

Why it is here: a uniform pressure p gives a lattice particle the virial stress
p V sum_j r_ij (x) grad_i W_ij = p M_i (:mod:`evapsph.theory.lattice`), which depends on how the
lattice is strained: an elastic shear modulus G in proportion to p (0.235 p on the square
lattice at h = 1.3 dx), the mode-2 period deficit of the default. With the corrected
gradient the same stress is p M_i L_i^T = -p I under any homogeneous strain, so G = 0.

The correction applies to the pair pressure of eq. (4) and to the raw-colour gradient that
the CSF force uses (``numerics.csf_gradient = "colour"``), so that the particle-by-particle
balance of the two at a static interface (:mod:`evapsph.physics.surface_tension`) holds with the
same corrected gradient. Viscosity, artificial stress, continuity and transport keep the
plain gradient. A wall particle's support is cut off at the box edge, so a wall-fluid pair
uses the fluid member's L for both (still antisymmetric).

It is not energy-conserving: the corrected pair force is not the gradient of a pair
potential. Measured on a mode-2 drop, the oscillation grows at about 60-100 1/s, where eq.
(4) as printed decays at about 100 1/s (docs/verification.md).
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def corrected_offset(lxx, lxy, lyy, L, j, wall_i, wall_j, rx, ry):
    """1/2 (L_i + L_j) r_ij, L_i = (lxx, lxy, lyy) and L_j = L[j]; with g_ij = W'/r, g_ij times
    this is grad~_i W_ij. A wall-fluid pair takes the fluid member's L for both."""
    if wall_i and not wall_j:
        lxx, lxy, lyy = L[j, 0], L[j, 1], L[j, 2]
    if wall_j == wall_i:
        lxx = 0.5 * (lxx + L[j, 0])
        lxy = 0.5 * (lxy + L[j, 1])
        lyy = 0.5 * (lyy + L[j, 2])
    return lxx * rx + lxy * ry, lxy * rx + lyy * ry


@njit(cache=True, inline="always")
def correction_matrix(mxx, mxy, myy):
    """L = -M^{-1} of the moment matrix M = sum_j V_j r_ij (x) grad_i W_ij (symmetric, so
    (xx, xy, yy)), summed with the kernel refresh (:func:`evapsph.engine.neighbours.refresh_kernel`);
    the identity where M is singular (an isolated particle)."""
    det = mxx * myy - mxy * mxy
    if det > 0.0 and det > 1e-12 * (mxx * mxx + myy * myy):
        return -myy / det, mxy / det, -mxx / det
    return 1.0, 0.0, 1.0
