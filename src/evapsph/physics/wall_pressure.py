"""The wall particles' pressure in the momentum equation (eq. 4's pair with a wall).

* ``"reference"`` (default, docs/model.md section 8): every wall particle holds p = p_r.
* ``"fluid"``: each wall particle takes the pressure of the fluid next to it, extrapolated
  as in Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057, their eq. 27, walls at rest):
  p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf over the fluid
  neighbours f (mirror images across the axis included); a wall with no fluid neighbour
  keeps p_r. The wall's density follows from its equation of state (Adami et al.'s eq. 28),
  so its volume matches. Evaluated in each step after the kernel refresh, before the
  forces (the refresh's smoothed colour sees the walls' volumes of the step before). The
  frames show the walls at p_r, as the equation of state leaves them after the step. A wall then pushes back with the pressure the fluid has at it, so a fluid
  whose pressure rises above p_r (the vapour in an evaporating run, a gas jet along the
  axis of two merging spheres) is not drawn through the wall by the difference p_r - p
  of the pair's ring form (docs/axisymmetric.md).
"""
from __future__ import annotations

from numba import njit, prange

from evapsph.physics.axisymmetric import image
from evapsph.physics.phases import BOUNDARY


@njit(cache=True, parallel=True)
def fluid_wall_pressure(rows, fl, rho_w, c_w, p_ref, gx, gy):
    """Overwrite the walls' entries of ``fl.p`` with the fluid's extrapolated pressure, and
    their density ``fl.rho`` with the one the walls' equation of state gives it (rho_w + (p - p_r) /
    c_w^2), so that a wall's volume m / rho matches its pressure as the fluid's does.
    ``rows``: the neighbour rows (:class:`evapsph.engine.records.Rows`), ``fl`` the
    particle fields (:class:`evapsph.engine.records.Fields`)."""
    start = rows.start
    end = rows.end
    nbr = rows.nbr
    w = rows.w
    x = fl.x
    rho = fl.rho
    phase = fl.phase
    p = fl.p
    for i in prange(p.size):
        if phase[i] != BOUNDARY:
            continue
        num = 0.0
        den = 0.0
        for k in range(start[i], end[i]):
            j, sj = image(nbr[k])  # sj = -1: the mirror image of j across the axis
            if phase[j] == BOUNDARY or w[k] <= 0.0:
                continue
            num += w[k] * (p[j] + rho[j] * (gx * (x[i, 0] - sj * x[j, 0]) + gy * (x[i, 1] - x[j, 1])))
            den += w[k]
        p[i] = num / den if den > 0.0 else p_ref
        rho[i] = rho_w + (p[i] - p_ref) / (c_w * c_w)
