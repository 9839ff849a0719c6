"""Particle shifting (not in the paper; after Xu, Stansby & Laurence 2009 and Lind et al.
2012): each step a particle moves down the gradient of the particle concentration,

    C_i = sum_j V_j W_ij,    delta r_i = -beta h^2 (dt / dt_a) grad C_i = -beta h^2 (dt / dt_a) sum_j V_j grad_i W_ij,

with dt_a = cfl h / c_max the acoustic step: beta h^2 per acoustic step, less in a shorter
one, so that the rate of shifting does not depend on where the steps land. Particles
drift into room where the volume is short and out of crowds. ``numerics.shifting`` is beta
(0, the default, is off); ``numerics.shifting_phases`` picks whom it moves: ``"liquid"``
(the liquid's particles; C over every neighbour) or ``"fluid"`` (both fluids). A move is at
most ``SHIFT_MAX`` dx, and a particle with a wall in its support is not moved (an open far
field lets out the gas that moves into its walls; shifted there, the gas drained out of
the box).

In strong evaporation it closes the gap that the gas leaves before a receding surface
(1.3-1.5 dx instead of the lattice's 1, docs/model.md, "Strong evaporation"). Only
positions move: masses, velocities, T and Y stay with their particles, so every budget is
kept to round-off (a Taylor correction of the fields would not conserve). The particles
carry their vapour along the shift, an advection the flow does not have; where the gas is
quiet its disorder then mixes the vapour (measured in docs/model.md).
"""
from __future__ import annotations

import math

from numba import njit, prange

#: the largest move of one step, in dx
SHIFT_MAX = 0.1

#: ``numerics.shifting_phases`` as the kinematic pass takes it: 1 the liquid only, 2 both fluids (0: off)
SHIFT_PHASES = {"liquid": 1, "fluid": 2}


@njit(cache=True, inline="always")
def concentration_gradient_pair(V_j, g, rx, ry):
    """Contribution of j to grad C_i (grad_i W_ij = g r_ij)."""
    return V_j * g * rx, V_j * g * ry


@njit(cache=True, inline="always")
def capped_shift(coef, gx, gy, max_move):
    """delta r = -coef grad C (coef = beta h^2 dt / dt_a), its length capped at ``max_move``."""
    sx = -coef * gx
    sy = -coef * gy
    mag = math.sqrt(sx * sx + sy * sy)
    if mag > max_move:
        sx *= max_move / mag
        sy *= max_move / mag
    return sx, sy


@njit(cache=True, parallel=True)
def shift_positions(x, grad_c, coef, max_move):
    """Move each particle by :func:`capped_shift` of its grad C (zero where it is not moved;
    the gradient comes from the kinematic pass, engine/rates.py)."""
    for i in prange(x.shape[0]):
        sx, sy = capped_shift(coef, grad_c[i, 0], grad_c[i, 1], max_move)
        x[i, 0] += sx
        x[i, 1] += sy
