"""Cell-linked-list neighbour search and the per-step pair list.

Every step the particles are binned into square cells of side = kernel support
(counting sort by cell index, so the order is deterministic), and one pass builds the
neighbour list with a fixed row stride ``K`` per particle: particle i's neighbours are
the entries ``start[i] <= k < end[i]`` (``start[i] = i K``) of the flat arrays
(rows are Verlet lists, see :class:`NeighbourList`)

* ``nbr`` the neighbour index j (j != i, r_ij < support),
* ``w``   W(r_ij, h),
* ``g``   (1/r) dW/dr, so that grad_i W_ij = g * r_ij.

r_ij itself is recomputed from the positions in each pass: storing it would double the
list's memory traffic, which is what bounds these loops (measured: the fill pass took
1.1 ms for 84k pairs with r_ij stored, on 2 cores).

The neighbours of i are listed in cell order, then in particle order within a cell, so
every sum over them is deterministic. All later passes (colour, normals, curvature,
forces, continuity, Shepard) read this list instead of recomputing distances. Loops are
gather-style: particle i only writes its own entries, so they run in parallel without
atomics and give the same result with any number of threads. If a row overflows, the
stride grows and the list is rebuilt.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from evapsph.physics.axisymmetric import image
from evapsph.physics.gradient_correction import correction_matrix
from evapsph.physics.kernels import w_and_dwdr
from evapsph.engine.guard import SimulationUnstable
from evapsph.engine.records import Rows

#: the longest row a rebuild accepts, as a multiple of the first stride (1.6 times the
#: lattice's count): past it particles have crowded together and the run stops, rather
#: than growing the list without bound
ROW_GROWTH_MAX = 8


class Cells(NamedTuple):
    """The particles binned into cells (:func:`bin_particles`): the sorted order, each
    cell's first sorted index, each particle's cell, the sorted positions; the grid's
    shape, its origin's x and the cell side."""
    order: np.ndarray
    cell_start: np.ndarray
    cell_of: np.ndarray
    xs: np.ndarray
    ncx: int
    ncy: int
    origin_x: float
    side: float


class Kernel(NamedTuple):
    """The kernel a refresh evaluates: its id, h, normalisation, support radius and W(0)."""
    kernel_id: int
    h: float
    norm: float
    support: float
    w0: float


@njit(cache=True)
def bin_particles(x, origin_x, origin_y, cell, ncx, ncy):
    """Counting sort of particles by cell. Returns (order, cell_start, cell_of, xs), xs
    the positions in sorted order, so that the candidate scans read memory in sequence."""
    n = x.shape[0]
    ncell = ncx * ncy
    cell_of = np.empty(n, np.int64)
    counts = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        cx = int((x[i, 0] - origin_x) / cell)
        cy = int((x[i, 1] - origin_y) / cell)
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
        c = cy * ncx + cx
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(ncell):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    order = np.empty(n, np.int64)
    xs = np.empty((n, 2))
    for i in range(n):
        c = cell_of[i]
        a = fill[c]
        order[a] = i
        xs[a, 0] = x[i, 0]
        xs[a, 1] = x[i, 1]
        fill[c] += 1
    return order, counts, cell_of, xs


@njit(cache=True, inline="always")
def entry(code, axis):
    """A neighbour entry as (j, s): :func:`image` in axisymmetric runs, (code, 1.0) in
    planar ones. ``axis`` is a compile-time constant where the passes are built
    (engine.rates.passes), so the planar loops carry no decode and no sign."""
    if axis:
        return image(code)
    return code, 1.0


@njit(cache=True, inline="always")
def _scan_cells(px, py, cx, cy, skip, mirrored, cells, r2max, k, kmax, nbr):
    """Append to nbr[k:kmax] the particles of the 3 x 3 cells around (cx, cy) within the
    radius of (px, py) (sorted index ``skip`` left out), as j or, ``mirrored``, -(j + 1);
    returns the new count (past kmax: overflow)."""
    xs = cells.xs
    order = cells.order
    cell_start = cells.cell_start
    ncx = cells.ncx
    ncy = cells.ncy
    for ny in range(max(cy - 1, 0), min(cy + 2, ncy)):
        for nx in range(max(cx - 1, 0), min(cx + 2, ncx)):
            c = ny * ncx + nx
            for a in range(cell_start[c], cell_start[c + 1]):
                dx = px - xs[a, 0]
                dy = py - xs[a, 1]
                if dx * dx + dy * dy < r2max and a != skip:
                    if k < kmax:
                        nbr[k] = -order[a] - 1 if mirrored else order[a]
                    k += 1
    return k


@njit(cache=True, parallel=True)
def fill_neighbours(cells, radius, stride, end, nbr, axis):
    """Fill each particle's row with the candidates within ``radius`` (support + skin);
    returns the largest count (> stride: overflow, rebuild with a larger stride). With
    ``axis``, a particle within ``radius`` of x = 0 also lists the mirror images of the
    particles near its own image (-x_i, y_i), its own image included, as -(j + 1):
    |x_i - image(a)| = |(-x_i, y_i) - x_a|, so the cells scanned are those around i's image."""
    xs = cells.xs
    order = cells.order
    cell_of = cells.cell_of
    ncx = cells.ncx
    origin_x = cells.origin_x
    side = cells.side
    n = xs.shape[0]
    r2max = radius * radius
    counts = np.zeros(n, np.int64)
    for ai in prange(n):
        i = order[ai]
        ci = cell_of[i]
        cx = ci % ncx
        cy = ci // ncx
        xi = xs[ai, 0]
        yi = xs[ai, 1]
        k0 = i * stride
        kmax = k0 + stride
        k = _scan_cells(xi, yi, cx, cy, ai, False, cells, r2max, k0, kmax, nbr)
        if axis and xi < radius:
            cxm = min(max(int((-xi - origin_x) / side), 0), ncx - 1)
            k = _scan_cells(-xi, yi, cxm, cy, -1, True, cells, r2max, k, kmax, nbr)
        counts[i] = k - k0
        end[i] = min(k, kmax)
    return counts.max()


def _refresh_kernel(AXIS):
    @njit(cache=True, parallel=True)
    def refresh_kernel(x, rows, kernel, V, field, normalise, smoothed, eta2, lap_corr, grad_corr):
        """W_ij and g_ij = W'/r of ``kernel`` into ``rows`` for every listed pair at the current positions (zero beyond
        the support), and, while W_ij is at hand, the kernel sum of a particle field (the
        smoothed colour of eq. 13): smoothed_i = sum_j V_j f_j W_ij (self included),
        divided by sum_j V_j W_ij if ``normalise``. If ``lap_corr`` has an entry per
        particle, it also gets the Laplacian normalisation of the transport pass,
        c_i = -2 / sum_j V_j r_ij^2 F_ij, F_ij = g r^2 / (r^2 + eta2): 1 in the continuum,
        1.037 on the h/dx = 1.3 lattice, where the Cleary Laplacian with F_ij reads 3.6 % low
        (2.6 % without eta, docs/theory.md; both measured in the tests). If ``grad_corr`` has a
        row per particle, it gets the gradient correction L_i = -M_i^{-1} of
        :mod:`evapsph.physics.gradient_correction`, M_i = sum_j V_j r_ij (x) grad_i W_ij."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        g = rows.g
        kernel_id = kernel.kernel_id
        h = kernel.h
        norm = kernel.norm
        support = kernel.support
        w0 = kernel.w0
        r2max = support * support
        want = lap_corr.size == x.shape[0]
        want_L = grad_corr.shape[0] == x.shape[0]
        for i in prange(x.shape[0]):
            xi = x[i, 0]
            yi = x[i, 1]
            sf = V[i] * field[i] * w0
            sv = V[i] * w0
            mom = 0.0
            mxx = 0.0
            mxy = 0.0
            myy = 0.0
            for k in range(start[i], end[i]):
                j, sj = entry(nbr[k], AXIS)
                dx = xi - sj * x[j, 0]
                dy = yi - x[j, 1]
                r2 = dx * dx + dy * dy
                if r2 < r2max:
                    r = math.sqrt(r2)
                    wij, dwij = w_and_dwdr(kernel_id, r, h, norm)
                    w[k] = wij
                    g[k] = dwij / r if r > 0.0 else 0.0
                    sf += V[j] * field[j] * wij
                    sv += V[j] * wij
                    if want:
                        gk = g[k]
                        mom += V[j] * r2 * (gk * r2 / (r2 + eta2))
                    if want_L:
                        c = V[j] * g[k]
                        mxx += c * dx * dx
                        mxy += c * dx * dy
                        myy += c * dy * dy
                else:
                    w[k] = 0.0
                    g[k] = 0.0
            smoothed[i] = sf / sv if normalise else sf
            if want:
                lap_corr[i] = -2.0 / mom if mom < 0.0 else 1.0
            if want_L:
                grad_corr[i, 0], grad_corr[i, 1], grad_corr[i, 2] = correction_matrix(mxx, mxy, myy)
    return refresh_kernel


#: planar and axisymmetric variants (AXIS a compile-time constant: engine.rates.passes)
REFRESH_KERNEL = (_refresh_kernel(False), _refresh_kernel(True))


@njit(cache=True)
def max_displacement2(x, x_ref):
    d2 = 0.0
    for i in range(x.shape[0]):
        dx = x[i, 0] - x_ref[i, 0]
        dy = x[i, 1] - x_ref[i, 1]
        d2 = max(d2, dx * dx + dy * dy)
    return d2


_NONE = np.zeros(0)
_NONE_ROWS = np.zeros((0, 3))


class NeighbourList:
    """Verlet pair list over a fixed bounding box.

    The candidate rows (all pairs within support + skin) are rebuilt by the cell search
    only when some particle has moved more than skin/2 since the last rebuild; every
    step :meth:`update` recomputes W and g for the listed pairs (entries beyond the
    support get W = g = 0 and contribute nothing). With skin = 0.25 dx the list carries
    ~20 % more entries but the cell search runs every ~10-50 steps instead of every step.

    Parameters
    ----------
    lo, hi : bounding box (2-vectors) that contains every particle, walls included.
    radius : kernel support radius.
    dx : initial spacing (first guess of the row stride, and the unit of ``skin``).
    """

    def __init__(self, lo, hi, radius, kernel_id, h, norm, dx, skin=0.25, axis=False):
        self.axis = bool(axis)  # list the mirror images across x = 0 (axisymmetric runs)
        self.radius = float(radius)
        self.skin = float(skin) * dx
        self.list_radius = self.radius + self.skin
        self.kernel_id = int(kernel_id)
        self.h = float(h)
        self.norm = float(norm)
        self.origin = np.asarray(lo, dtype=np.float64) - self.list_radius
        span = np.asarray(hi, dtype=np.float64) + self.list_radius - self.origin
        self.ncx = max(int(np.ceil(span[0] / self.list_radius)), 1)
        self.ncy = max(int(np.ceil(span[1] / self.list_radius)), 1)
        self.stride = int(1.6 * math.pi * (self.list_radius / dx) ** 2) + 8
        self.stride0 = self.stride
        self.stride_max = ROW_GROWTH_MAX * self.stride
        self.n = -1
        self.rebuilds = 0
        self.w0 = w_and_dwdr(self.kernel_id, 0.0, self.h, self.norm)[0]
        self.kernel = Kernel(self.kernel_id, self.h, self.norm, self.radius, self.w0)

    def _allocate(self, n):
        size = n * self.stride
        self.nbr = np.empty(size, np.int32)
        self.w = np.empty(size)
        self.g = np.empty(size)
        self.start = np.arange(n, dtype=np.int64) * self.stride
        self.end = np.empty(n, np.int64)
        self.n = n

    def rebuild(self, x):
        """Cell search for the candidate rows."""
        n = x.shape[0]
        if n != self.n:
            self._allocate(n)
        cells = Cells(*bin_particles(x, self.origin[0], self.origin[1], self.list_radius, self.ncx, self.ncy),
                      self.ncx, self.ncy, float(self.origin[0]), self.list_radius)
        while True:
            most = fill_neighbours(cells, self.list_radius, self.stride, self.end, self.nbr, self.axis)
            if most <= self.stride:
                break
            if most > self.stride_max:
                raise SimulationUnstable(
                    f"a particle has {most} neighbours within the list radius, over {ROW_GROWTH_MAX} times the "
                    f"{self.stride0} of the initial lattice: the particles crowded together; reduce numerics.cfl")
            self.stride = int(most * 1.25) + 4
            self._allocate(n)
        self.x_ref = x.copy()
        self.rebuilds += 1

    def needs_rebuild(self, x) -> bool:
        return self.n != x.shape[0] or 4.0 * max_displacement2(x, self.x_ref) >= self.skin * self.skin

    def update(self, x, V, field, normalise, smoothed, eta2=0.0, lap_corr=None, grad_corr=None):
        """Kernel values at positions x (rebuilding the rows if needed); fills ``smoothed``
        and, if given, ``lap_corr`` and ``grad_corr`` (see :func:`_refresh_kernel`)."""
        if self.needs_rebuild(x):
            self.rebuild(x)
        REFRESH_KERNEL[self.axis](x, self.rows, self.kernel, V, field, normalise, smoothed, eta2,
                                  lap_corr if lap_corr is not None else _NONE,
                                  grad_corr if grad_corr is not None else _NONE_ROWS)
        return self

    def invalidate(self):
        """Force a cell search at the next update (after particles were added or moved)."""
        self.n = -1

    @property
    def rows(self) -> Rows:
        """The rows as the pair loops take them (:class:`evapsph.engine.records.Rows`)."""
        return Rows(self.start, self.end, self.nbr, self.w, self.g)

    @property
    def count(self) -> np.ndarray:
        return self.end - self.start

    def pairs(self):
        """(i, j) arrays of every pair of particles within the support (for tests and
        tools; mirror images across the axis are left out)."""
        i_all = np.repeat(np.arange(self.n), self.count)
        sel = np.concatenate([np.arange(s, e) for s, e in zip(self.start, self.end)]) if self.n else np.empty(0, np.int64)
        keep = (self.w[sel] > 0) & (self.nbr[sel] >= 0)
        return i_all[keep], self.nbr[sel][keep].astype(np.int64)

    @property
    def n_pairs(self) -> int:
        return int(self.pairs()[0].size)
