"""Same-phase Shepard density filter, paper eq. (20), docs/model.md section 2.

    rho_i <- sum_{j same phase} m_j W_ij / sum_{j same phase} V_j W_ij   (self included)

Applied every ``shepard_every`` steps. The ratio form reproduces a uniform phase's
density exactly on any lattice, so the filter does not shift the 1.065 lattice bias of
plain summation into the density.
"""
from __future__ import annotations

from numba import njit, prange

from evapsph.physics.axisymmetric import image
from evapsph.physics.phases import BOUNDARY


@njit(cache=True, parallel=True)
def shepard_filter(start, end, nbr, w, m, rho, phase, w0, out):
    for i in prange(rho.size):
        ph = phase[i]
        if ph == BOUNDARY:
            out[i] = rho[i]
            continue
        num = m[i] * w0
        den = m[i] / rho[i] * w0
        for k in range(start[i], end[i]):
            j = image(nbr[k])[0]  # a mirror image across the axis (axisymmetric runs) has j's scalars
            if phase[j] == ph:
                num += m[j] * w[k]
                den += m[j] / rho[j] * w[k]
        out[i] = num / den
