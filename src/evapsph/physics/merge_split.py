"""Particle merging and splitting, paper section 3.2, docs/model.md section 7.

With m_ref = rho_ref dx^2 per phase and gamma = m / m_ref:

* a liquid particle a with gamma < ``merge_ratio`` (0.5) merges into its nearest liquid
  neighbour b: m = m_a + m_b, position and velocity mass-weighted (momentum conserved),
  T mass-weighted (sum m c_p T conserved), V = V_a + V_b, rho = m / V;
* then as many gas particles split as merged, largest gamma first: the two daughters
  get m/2, V/2 (so the same rho), M/2 and the same u, T, Y, at r +- (d/2) t^, t^
  perpendicular to the line to the parent's nearest neighbour, d = ``split_distance``
  dx (the paper's sqrt(V)/2 read as the separation). A daughter is never placed closer
  than ``split_min_distance`` dx to another particle: such a parent is skipped for the
  next heaviest. A merge waits for a split partner, so the particle count never
  changes: the freed slot of a becomes the second daughter.

Mass, momentum, vapour mass and energy are conserved to round-off.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from evapsph.physics.axisymmetric import image
from evapsph.physics.enthalpy import enthalpy, temperature
from evapsph.physics.phases import GAS, LIQUID


#: no particle excluded (the ``used`` argument of :func:`nearest`)
NONE_USED = np.zeros(0, np.bool_)


@njit(cache=True)
def nearest(i, start, end, nbr, x, phase, want, used):
    """Nearest neighbour of i in its list row (of phase ``want``; -1 = any phase), leaving
    out the particles marked in ``used`` (a boolean array, or NONE_USED)."""
    best = -1
    d2best = math.inf
    for k in range(start[i], end[i]):
        j = nbr[k]
        if j < 0:
            continue  # a mirror image across the axis is no merge partner
        if (want >= 0 and phase[j] != want) or (used.size and used[j]):
            continue
        dx = x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        d2 = dx * dx + dy * dy
        if d2 < d2best:
            d2best = d2
            best = j
    return best


@njit(cache=True)
def _split_site(s, start, end, nbr, x, phase, half, dmin2, axis):
    """Daughter positions of parent s, or (nan, ...) if one would crowd a neighbour (or,
    with ``axis``, stand closer to the axis than half the minimum distance)."""
    nb = nearest(s, start, end, nbr, x, phase, -1, NONE_USED)
    if nb < 0:
        tx, ty = 1.0, 0.0
    else:
        lx = x[nb, 0] - x[s, 0]
        ly = x[nb, 1] - x[s, 1]
        ln = math.sqrt(lx * lx + ly * ly)
        tx, ty = (-ly / ln, lx / ln) if ln > 0 else (1.0, 0.0)
    ax, ay = x[s, 0] + half * tx, x[s, 1] + half * ty
    bx, by = x[s, 0] - half * tx, x[s, 1] - half * ty
    if axis and min(ax, bx) < 2.0 * half:
        return math.nan, math.nan, math.nan, math.nan
    for k in range(start[s], end[s]):
        j, sj = image(nbr[k])  # sj = -1: the mirror image of j across the axis
        for px, py in ((ax, ay), (bx, by)):
            dx = sj * x[j, 0] - px
            dy = x[j, 1] - py
            if dx * dx + dy * dy < dmin2:
                return math.nan, math.nan, math.nan, math.nan
    return ax, ay, bx, by


@njit(cache=True)
def merge_and_split(fl, rows, merge_below, split_order, half, dmin2, axis, vcp, ht):
    """Merge every light liquid particle that finds a split partner; returns the count.
    ``fl``: the particle fields (:class:`evapsph.engine.records.Fields`; x, v, rho, m, T, Y, M
    and phase are read and written), ``rows`` the neighbour rows.

    With ``axis`` (axisymmetric runs, m the ring's mass per radian) "light" compares the
    areal mass m / r with ``merge_below``, and a split keeps its daughters off the axis;
    the merged ring's mass, volume m / rho, momentum and m c_p T are conserved as in
    the planar case, and the split shares the ring's mass per radian between its daughters
    in proportion to their radii (the same density and areal mass m / r for both).

    ``split_order``: gas particle indices, heaviest first. Rows (start, end, nbr) are
    the current neighbour list; positions are the current ones. ``vcp``: c_p(T), the merged
    particle's T from the mean of the two enthalpies in the tables ``ht`` (physics/enthalpy.py)."""
    x = fl.x
    v = fl.v
    rho = fl.rho
    m = fl.m
    T = fl.T
    Y = fl.Y
    M = fl.M
    phase = fl.phase
    start = rows.start
    end = rows.end
    nbr = rows.nbr
    n_done = 0
    next_split = 0
    for a in range(m.size):
        if phase[a] != LIQUID or (m[a] / x[a, 0] if axis else m[a]) >= merge_below:
            continue
        b = nearest(a, start, end, nbr, x, phase, LIQUID, NONE_USED)
        if b < 0:
            continue
        # find the next gas particle that can split
        s = -1
        while next_split < split_order.size:
            c = split_order[next_split]
            next_split += 1
            if phase[c] != GAS:
                continue
            ax, ay, bx, by = _split_site(c, start, end, nbr, x, phase, half, dmin2, axis)
            if not math.isnan(ax):
                s = c
                break
        if s < 0:
            break
        # merge a into b
        ma = m[a]
        mb = m[b]
        mt = ma + mb
        Vt = ma / rho[a] + mb / rho[b]
        for d in range(2):
            x[b, d] = (ma * x[a, d] + mb * x[b, d]) / mt
            v[b, d] = (ma * v[a, d] + mb * v[b, d]) / mt
        if vcp:  # c_p(T): the merged particle holds the two enthalpies (physics/enthalpy.py)
            T[b] = temperature((ma * enthalpy(T[a], ht[LIQUID]) + mb * enthalpy(T[b], ht[LIQUID])) / mt, ht[LIQUID])
        else:
            T[b] = (ma * T[a] + mb * T[b]) / mt
        m[b] = mt
        rho[b] = mt / Vt
        # split s into s and a
        if axis:
            # rings at r_a and r_b: each takes the share of the mass per radian that gives
            # both the same areal mass m / r (half the parent's), as a planar split does
            ms, Ms = m[s], M[s]
            m[s] = ms * (ax / (ax + bx))
            M[s] = Ms * (ax / (ax + bx))
            m[a] = ms - m[s]
            M[a] = Ms - M[s]
        else:
            m[s] *= 0.5
            M[s] *= 0.5
            m[a] = m[s]
            M[a] = M[s]
        rho[a] = rho[s]
        T[a] = T[s]
        Y[a] = Y[s]
        phase[a] = GAS
        for d in range(2):
            v[a, d] = v[s, d]
        x[s, 0], x[s, 1] = ax, ay
        x[a, 0], x[a, 1] = bx, by
        n_done += 1
    return n_done


def split_candidates(m, phase, m_ref_gas, count):
    """The ``count`` heaviest gas particles (a few spare), heaviest first."""
    gas = np.flatnonzero(phase == GAS)
    k = min(gas.size, 4 * count + 8)
    if k == 0:
        return gas
    top = gas[np.argpartition(-m[gas], k - 1)[:k]]
    return top[np.argsort(-m[top] / m_ref_gas, kind="stable")]
