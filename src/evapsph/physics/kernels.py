"""Smoothing kernels W(r, h) and their radial derivatives.

* ``hyperbolic`` -- the paper's eq. (2) (Yang & Kong 2017), support 2h::

      W = a_d * { s^3 - 6 s + 6     0 <= s < 1
                { (2 - s)^3         1 <= s < 2      s = r / h
      a_1D = 1/(7h), a_2D = 1/(3 pi h^2), a_3D = 15/(62 pi h^3)

  Its derivative does not vanish at s = 0 (a cusp): there is no inflection point
  and hence no pairing instability (docs/model.md section 1).
* ``cubic`` -- the M4 cubic spline, 1 - 1.5 q^2 + 0.75 q^3 form, support 2h.
* ``quintic`` -- Morris' quintic spline, support 3h (the paper's Fig. 4).

All functions are Numba ``njit`` so that the particle loops can call them; the kernel
is selected by an integer id (``KERNEL_IDS``) to keep the loops monomorphic.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

HYPERBOLIC = 0
CUBIC = 1
QUINTIC = 2

KERNEL_IDS = {"hyperbolic": HYPERBOLIC, "cubic": CUBIC, "quintic": QUINTIC}
#: support radius in units of h
SUPPORT = {HYPERBOLIC: 2.0, CUBIC: 2.0, QUINTIC: 3.0}

# normalisation constants a_d * h^d, indexed [kernel][dim - 1]
_NORM = np.array(
    [
        [1.0 / 7.0, 1.0 / (3.0 * math.pi), 15.0 / (62.0 * math.pi)],
        [2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi],
        [1.0 / 120.0, 7.0 / (478.0 * math.pi), 3.0 / (359.0 * math.pi)],
    ]
)


def normalisation(kernel_id: int, h: float, dim: int = 2) -> float:
    """Normalisation a_d of the kernel in ``dim`` dimensions for smoothing length h."""
    return float(_NORM[kernel_id, dim - 1]) / h**dim


def support_radius(kernel_id: int, h: float) -> float:
    """Radius beyond which W vanishes."""
    return SUPPORT[kernel_id] * h


@njit(cache=True, inline="always")
def shape(kernel_id, s):
    """Unnormalised kernel f(s) and df/ds at s = r/h."""
    if kernel_id == HYPERBOLIC:
        if s < 1.0:
            return s * s * s - 6.0 * s + 6.0, 3.0 * s * s - 6.0
        if s < 2.0:
            t = 2.0 - s
            return t * t * t, -3.0 * t * t
        return 0.0, 0.0
    if kernel_id == CUBIC:
        if s < 1.0:
            return 1.0 - 1.5 * s * s + 0.75 * s * s * s, -3.0 * s + 2.25 * s * s
        if s < 2.0:
            t = 2.0 - s
            return 0.25 * t * t * t, -0.75 * t * t
        return 0.0, 0.0
    # quintic
    if s >= 3.0:
        return 0.0, 0.0
    t3 = 3.0 - s
    f = t3**5
    df = -5.0 * t3**4
    if s < 2.0:
        t2 = 2.0 - s
        f -= 6.0 * t2**5
        df += 30.0 * t2**4
        if s < 1.0:
            t1 = 1.0 - s
            f += 15.0 * t1**5
            df -= 75.0 * t1**4
    return f, df


@njit(cache=True, inline="always")
def w_and_dwdr(kernel_id, r, h, norm):
    """W(r, h) and dW/dr, with ``norm`` = a_d from :func:`normalisation`."""
    f, df = shape(kernel_id, r / h)
    return norm * f, norm * df / h


@njit(cache=True)
def kernel_values(kernel_id, r, h, norm):
    """Vectorised W and dW/dr for an array of distances (used by tests and tools)."""
    w = np.empty_like(r)
    dw = np.empty_like(r)
    for k in range(r.size):
        w[k], dw[k] = w_and_dwdr(kernel_id, r[k], h, norm)
    return w, dw
