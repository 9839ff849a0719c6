"""Ring refinement of the axisymmetric mode: split rings the flow has spread thin, merge
rings it has crowded (not in the paper; the paper has no axisymmetric mode; this module
is our addition, docs/axisymmetric.md "Ring refinement").

A ring keeps its mass per radian m as it moves, so its area in the meridian plane,
A = m / (rho r), goes as 1/r: a flow toward the axis spreads the rings apart in the
meridian plane (in two spheres merging head-on, the gas beyond the retreating poles
reached 5 times its lattice areal mass by 1.25 ms) and a flow away from it crowds them
(0.3 times at the spreading neck). A spread ring has too few neighbours in the direction it was stretched, and the
run broke at the first such rings. Refinement is the remedy of adaptive SPH (the splitting
and merging of Feldman & Bonet 2007 and Vacondio et al. 2013), applied to the ring's
areal mass gamma = m / (r rho_ref dx^2) (1 on the initial lattice), in both phases:

* a ring with gamma > ``split_above`` splits in two, at r_s +- (dx/2) e with e the
  direction in which its neighbours stand farthest apart (the eigenvector of the smaller
  eigenvalue of sum_j W_ij r_ij r_ij^T, mirror images across the axis included); the
  daughters share the mass per radian in proportion to their radii (the same areal mass,
  half the parent's), and take its velocity, density, T and Y, so the ring's mass,
  momentum, vapour mass and energy are conserved exactly. Where a daughter would stand
  within 0.4 dx of another particle or at less than half the parent's radius, e along
  the axis is tried instead, and failing that the ring does not split;
* a ring with gamma < ``merge_below`` merges into its nearest neighbour of its own phase
  (not one already refined in this pass), if the merged ring's areal mass stays below
  ``split_above``: mass, vapour mass and volume add, position and velocity are mass
  weighted (momentum conserved), T is mass weighted (sum m c_p T conserved in a phase).

The particle count changes (the engine reallocates its arrays,
``Simulation.refine_rings``). Planar runs refine only with an open far field
(:mod:`evapsph.physics.open_far_field`), whose mass exchange makes gas particles heavy or
light; elsewhere a planar particle's area changes only with its density. There gamma is
m / (rho_ref dx^2), daughters take half the mass each and the axis tests drop out.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from evapsph.physics.axisymmetric import image
from evapsph.physics.enthalpy import enthalpy, temperature
from evapsph.physics.merge_split import nearest
from evapsph.physics.phases import BOUNDARY


@njit(cache=True)
def _sparse_direction(i, start, end, nbr, w, x):
    """Unit vector along which i's neighbours stand farthest apart (the smaller
    eigenvalue's eigenvector of sum_j W_ij r_ij r_ij^T; mirror images included)."""
    sxx = 0.0
    sxy = 0.0
    syy = 0.0
    for k in range(start[i], end[i]):
        j, sj = image(nbr[k])
        if w[k] <= 0.0:
            continue
        dx = sj * x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        sxx += w[k] * dx * dx
        sxy += w[k] * dx * dy
        syy += w[k] * dy * dy
    # smaller eigenvalue of [[sxx, sxy], [sxy, syy]] and its eigenvector
    half_tr = 0.5 * (sxx + syy)
    disc = math.sqrt(max(0.25 * (sxx - syy) ** 2 + sxy * sxy, 0.0))
    lam = half_tr - disc
    if abs(sxy) > 1e-30 * (sxx + syy + 1e-300):
        ex, ey = lam - syy, sxy
    elif sxx <= syy:
        ex, ey = 1.0, 0.0
    else:
        ex, ey = 0.0, 1.0
    n = math.sqrt(ex * ex + ey * ey)
    return ex / n, ey / n


@njit(cache=True)
def _crowded(px, py, skip, start, end, nbr, x, dmin2):
    """True if (px, py) stands within sqrt(dmin2) of a neighbour of ``skip`` (not itself)."""
    for k in range(start[skip], end[skip]):
        j, sj = image(nbr[k])
        if sj > 0.0 and j == skip:
            continue
        dx = sj * x[j, 0] - px
        dy = x[j, 1] - py
        if dx * dx + dy * dy < dmin2:
            return True
    return False


@njit(cache=True)
def plan(fl, rows, rho_ref, area, split_above, merge_below, half, dmin2, axis):
    """Which rings split (and where) and which merge, in one sequential, deterministic pass,
    from the particle fields ``fl`` (x, m, phase) and the neighbour rows ``rows``
    (:mod:`evapsph.engine.records`).

    Returns (splits, sites, merges): ``splits`` the indices of the rings that split,
    ``sites`` their daughters' positions (k, 4) = (r1, z1, r2, z2), ``merges`` (k, 2) rows
    (a, b): ring a merges into ring b. No ring takes part twice. ``axis`` False: planar
    particles, whose areal mass is m / (rho_ref area) (the open far field's refinement)."""
    x = fl.x
    m = fl.m
    phase = fl.phase
    start = rows.start
    end = rows.end
    nbr = rows.nbr
    w = rows.w
    n = m.size
    gamma = np.empty(n)
    for i in range(n):
        r = x[i, 0] if axis else 1.0
        gamma[i] = m[i] / (r * rho_ref[phase[i]] * area) if phase[i] != BOUNDARY and r > 0 else 1.0
    used = np.zeros(n, np.bool_)
    order = np.argsort(-gamma)
    splits = np.empty(n, np.int64)
    sites = np.empty((n, 4))
    ns = 0
    for q in range(n):
        s = order[q]
        if gamma[s] <= split_above:
            break
        ex, ey = _sparse_direction(s, start, end, nbr, w, x)
        for attempt in range(2):
            if attempt == 1:
                if ex == 0.0:
                    break
                ex, ey = 0.0, 1.0  # along the axis
            r1, z1 = x[s, 0] + half * ex, x[s, 1] + half * ey
            r2, z2 = x[s, 0] - half * ex, x[s, 1] - half * ey
            if axis and min(r1, r2) < 0.5 * x[s, 0]:
                continue
            if _crowded(r1, z1, s, start, end, nbr, x, dmin2) or _crowded(r2, z2, s, start, end, nbr, x, dmin2):
                continue
            splits[ns] = s
            sites[ns, 0], sites[ns, 1], sites[ns, 2], sites[ns, 3] = r1, z1, r2, z2
            ns += 1
            used[s] = True
            break
    merges = np.empty((n, 2), np.int64)
    nm = 0
    for q in range(n - 1, -1, -1):
        a = order[q]
        if gamma[a] >= merge_below:
            break
        if used[a]:
            continue
        best = nearest(a, start, end, nbr, x, phase, phase[a], used)
        if best < 0:
            continue
        mt = m[a] + m[best]
        if not mt > 0.0:
            continue  # massless rings (the step's check stops the run on them) have no mean radius
        r = (m[a] * x[a, 0] + m[best] * x[best, 0]) / mt if axis else 1.0
        if not r > 0.0 or mt / (r * rho_ref[phase[a]] * area) >= split_above:
            continue
        merges[nm, 0] = a
        merges[nm, 1] = best
        nm += 1
        used[a] = True
        used[best] = True
    return splits[:ns], sites[:ns], merges[:nm]


def apply(state, splits, sites, merges, axis=True, h_tables=None):
    """The refined particle arrays and, for each new particle, the old index it came from
    (a daughter: its parent; the rest: themselves). Conserves mass, momentum, vapour mass,
    volume and, within a phase, sum m c_p T to round-off (with ``h_tables``, c_p(T): sum m h(T),
    physics/enthalpy.py)."""
    x, v, rho, m, T, Y, M = (a.copy() for a in (state.x, state.v, state.rho, state.m, state.T, state.Y, state.M))
    keep = np.ones(m.size, bool)
    for a, b in merges:
        ma, mb = m[a], m[b]
        mt = ma + mb
        vol = ma / rho[a] + mb / rho[b]
        x[b] = (ma * x[a] + mb * x[b]) / mt
        v[b] = (ma * v[a] + mb * v[b]) / mt
        if h_tables is not None:
            ht = h_tables[state.phase[b]]
            T[b] = temperature((ma * enthalpy(T[a], ht) + mb * enthalpy(T[b], ht)) / mt, ht)
        else:
            T[b] = (ma * T[a] + mb * T[b]) / mt
        m[b] = mt
        M[b] = M[a] + M[b]
        Y[b] = M[b] / mt if M[b] else Y[b]
        rho[b] = mt / vol
        keep[a] = False
    # the first daughter's part of the mass (per radian: in proportion to the radii)
    share = sites[:, 0] / (sites[:, 0] + sites[:, 2]) if axis else np.full(splits.size, 0.5)
    m2, M2 = m[splits] * (1.0 - share), M[splits] * (1.0 - share)
    m[splits] *= share
    M[splits] *= share
    x2 = sites[:, 2:4].copy()
    x[splits] = sites[:, 0:2]
    src = np.concatenate([np.flatnonzero(keep), splits])
    fields = {"x": (x, x2), "v": (v, v[splits]), "rho": (rho, rho[splits]), "m": (m, m2), "p": (state.p, state.p[splits]),
              "phase": (state.phase, state.phase[splits]), "T": (T, T[splits]), "Y": (Y, Y[splits]), "M": (M, M2)}
    return {k: np.concatenate([a[keep], b]) for k, (a, b) in fields.items()}, src
