"""The state checks of every step: what must hold before merging, splitting or ring
refinement may copy a particle.

:func:`first_bad_particle` is one gather pass over the particles after each step's
integration. It finds the first fluid particle whose position, velocity, density, mass,
temperature or vapour fields are not finite, whose mass is not positive, or which stands
outside the domain. The solver then stops the run as unstable in the step where the value
appeared. Were the check left to the history times, a time step shrunk by a blow-up could
keep the next check from ever coming while refinement split the non-finite rings.

:func:`particle_bound` is the largest particle count a run may reach (``numerics.
max_particle_growth`` times its initial count); past it the run stops, rather than
filling the memory with split rings.
"""
from __future__ import annotations

import math

from numba import njit, prange

from evapsph.physics.phases import BOUNDARY

class SimulationUnstable(RuntimeError):
    """The state went non-finite or left its physical range; the message names where."""


#: what :func:`first_bad_particle` found wrong, by its code
PROBLEMS = {1: "a non-finite value", 2: "a mass that is not positive", 3: "a place outside the domain"}


@njit(cache=True, parallel=True)
def first_bad_particle(x, v, rho, m, T, Y, M, phase, x_lo, y_lo, x_hi, y_hi):
    """(index, code) of the first fluid particle that fails a check (code 1: a field is not
    finite, 2: m <= 0, 3: outside [lo, hi]); (-1, 0) when every particle passes.
    The index is the smallest failing one, so the answer does not depend on the threads."""
    n = m.size
    first = n
    for i in prange(n):
        if phase[i] == BOUNDARY:
            continue
        total = x[i, 0] + x[i, 1] + v[i, 0] + v[i, 1] + rho[i] + m[i] + T[i] + Y[i] + M[i]
        bad = (not math.isfinite(total)) or m[i] <= 0.0
        bad = bad or x[i, 0] < x_lo or x[i, 0] > x_hi or x[i, 1] < y_lo or x[i, 1] > y_hi
        if bad:
            first = min(first, i)
    if first == n:
        return -1, 0
    i = first
    total = x[i, 0] + x[i, 1] + v[i, 0] + v[i, 1] + rho[i] + m[i] + T[i] + Y[i] + M[i]
    if not math.isfinite(total):
        return i, 1
    if m[i] <= 0.0:
        return i, 2
    return i, 3


def particle_bound(n_initial: int, growth: float) -> int:
    """The most particles a run that started with ``n_initial`` may hold."""
    return int(math.ceil(growth * n_initial))
