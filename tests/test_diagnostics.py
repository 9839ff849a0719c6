import math

import numpy as np
import pytest

from evapsph.analysis import diagnostics as dg
from evapsph.engine.state import GAS, LIQUID


def disc(radius, dx, centre=(0.0, 0.0), square=False):
    n = int(3 * radius / dx)
    i = np.arange(-n, n + 1)
    X, Y = np.meshgrid(i * dx, i * dx)
    x = np.column_stack([X.ravel() + centre[0], Y.ravel() + centre[1]])
    d = x - centre
    inside = (np.abs(d).max(axis=1) < radius) if square else (np.hypot(*d.T) < radius)
    phase = np.where(inside, LIQUID, GAS)
    return x, phase, np.ones(len(x))


def ring_disc(radius, dx, stretch=0.0, seed=0):
    """A particle at the centre and concentric rings k dx (spacing dx, as a relaxed drop
    arranges them), liquid out to the ring at radius - dx/2, four gas rings outside, then the area-preserving map
    (x, y) -> (x (1 + stretch), y / (1 + stretch)): an ellipse of axis ratio (1 + stretch)^2."""
    rng = np.random.default_rng(seed)
    pts, ph = [], []
    for k in range(int(radius / dx) + 5):
        r = k * dx
        n = max(1, round(2 * math.pi * r / dx))
        a = rng.random() * 2 * math.pi + np.arange(n) * 2 * math.pi / n
        pts.append(np.column_stack([r * np.cos(a), r * np.sin(a)]))
        ph += [LIQUID if r + 0.5 * dx <= radius + 1e-9 * dx else GAS] * n
    x = np.vstack(pts)
    x[:, 0] *= 1 + stretch
    x[:, 1] /= 1 + stretch
    return x, np.array(ph), np.ones(len(x))


def test_contour_radius_reads_a_relaxed_disc_and_an_ellipse():
    """The colour-contour radius on ring-built shapes, R/dx = 8.5 (the square drop's):
    a disc reads round to 0.2 % (measured 0.016 %) at its radius (-0.5 %), an ellipse its
    axis ratio to 0.5 % (measured -0.07 % and -0.13 % at 1.1 and 1.21)."""
    x, ph, m = ring_disc(8.5, 1.0)
    r = dg.interface_radii(x, ph, m, 1.0)
    assert dg.roundness(x, ph, m, 1.0) < 1.002
    assert abs(np.nanmean(r) / 8.5 - 1) < 0.01
    for eps in (0.05, 0.1):
        x, ph, m = ring_disc(8.5, 1.0, stretch=eps, seed=1)
        a, b = 8.5 * (1 + eps), 8.5 / (1 + eps)
        th = -math.pi + (np.arange(36) + 0.5) * 2 * math.pi / 36
        exact = a * b / np.sqrt((b * np.cos(th)) ** 2 + (a * np.sin(th)) ** 2)
        assert abs(dg.roundness(x, ph, m, 1.0) / (exact.max() / exact.min()) - 1) < 0.005


def test_contour_radius_ignores_a_lone_particle_off_the_surface():
    """One liquid particle on the third gas ring (3 dx outside the last liquid ring) moves
    the outermost-particle measure by about 3 dx, the colour contour by less than 1 %
    (measured 0.57 %)."""
    x, ph, m = ring_disc(8.5, 1.0)
    before = dg.interface_radii(x, ph, m, 1.0)
    out = np.argmin(np.hypot(x[:, 0] - 11.5, x[:, 1]))
    ph[out] = LIQUID
    after = dg.interface_radii(x, ph, m, 1.0)
    assert np.nanmax(np.abs(after / before - 1)) < 0.01
    assert np.nanmax(dg.particle_radii(x, ph, m, 1.0)) > 8.5 + 2.5


def test_interface_radii_without_liquid_are_nan():
    x, ph, m = ring_disc(4.5, 1.0)
    ph[:] = GAS
    assert np.isnan(dg.interface_radii(x, ph, m, 1.0)).all()
    assert dg.gas_penetration(x, ph, m, 1.0) == 0.0


def test_roundness_of_a_lattice_disc_and_a_square():
    x, ph, m = disc(15.0, 1.0)
    assert dg.roundness(x, ph, m, 1.0, method="particles") < 1.08
    assert dg.roundness(x, ph, m, 1.0) < 1.05
    x, ph, m = disc(10.0, 1.0, square=True)
    assert abs(dg.roundness(x, ph, m, 1.0, method="particles") - math.sqrt(2)) < 0.1
    assert dg.roundness(x, ph, m, 1.0) > 1.3
    with pytest.raises(ValueError, match="method"):
        dg.roundness(x, ph, m, 1.0, method="outermost")


def test_gas_penetration_detects_a_gas_particle_inside():
    x, ph, m = disc(15.0, 1.0)
    assert dg.gas_penetration(x, ph, m, 1.0) == 0.0
    centre = np.argmin(np.hypot(*x.T))
    ph[centre] = GAS
    assert dg.gas_penetration(x, ph, m, 1.0) > 14


def test_gas_depths_count_enclosed_gas_and_not_an_open_dimple():
    """The region measure on a lattice disc, R/dx = 15: a lone gas particle 6 dx inside
    reads its distance to the contour (within 0.3 dx); a slot 3 dx wide
    cut 5 dx into the surface (gas, open to the outside) reads 0 where the radial
    measure counts its bottom as inside; a bubble of 3 x 3 gas particles whose centre
    is 6 dx inside is enclosed, and reads about its distance to the surface."""
    x, ph, m = disc(15.0, 1.0)
    assert dg.gas_depths(x, ph, m, 1.0).max() == 0.0
    lone = ph.copy()
    k = np.flatnonzero((np.abs(x[:, 1]) < 0.1) & (np.abs(x[:, 0] - 9.0) < 0.1))[0]
    lone[k] = GAS
    depth = dg.gas_depths(x, lone, m, 1.0)[np.flatnonzero(lone == GAS) == k][0]
    # the nearest surface is along the axis, where the contour lies midway between the
    # last liquid site (x = 14) and the first gas site: 5.5 from the particle
    assert abs(depth - 5.5) < 0.3, depth
    slot = ph.copy()
    slot[(np.abs(x[:, 1]) <= 1.0) & (x[:, 0] >= 10.0)] = GAS
    assert dg.gas_penetration(x, slot, m, 1.0) > 3.5  # rays along the slot see its bottom as inside
    assert dg.gas_depths(x, slot, m, 1.0).max() == 0.0
    bubble = ph.copy()
    bubble[(np.abs(x[:, 1]) <= 1.0) & (np.abs(x[:, 0] - 9.0) <= 1.0)] = GAS
    d = dg.gas_depths(x, bubble, m, 1.0)
    assert 3.0 < d.max() < 7.0 and np.count_nonzero(d > 0) == 9, (d.max(), np.count_nonzero(d > 0))


def test_pressure_jump_and_second_moment():
    """The mode-2 moment is I_xx - I_yy about the liquid's centroid."""
    x, ph, m = disc(15.0, 1.0)
    p = np.where(ph == LIQUID, 392.7, 150.0)
    assert abs(dg.pressure_jump(x, ph, p, (0, 0), 15.0, 3.0) - 242.7) < 1e-9
    assert abs(dg.mode_moment(x, ph, m, 2)) < 1e-9
    x[:, 0] *= 1.1
    assert dg.mode_moment(x, ph, m, 2) > 0
    liq = ph == LIQUID
    d = x[liq] - x[liq].mean(axis=0)
    assert abs(dg.mode_moment(x, ph, m, 2) / (d[:, 0] ** 2 - d[:, 1] ** 2).mean() - 1) < 1e-12


def test_mode_moment_picks_its_mode():
    """sum m r^n cos(n theta): a ring-built disc perturbed by r -> r (1 + 0.05 cos 4 theta)
    has a mode-4 moment near 4 (0.05) / 2 = 0.1 of the mean r^4 (first order) and none in
    mode 2."""
    x, ph, m = ring_disc(8.5, 1.0)
    th = np.arctan2(x[:, 1], x[:, 0])
    x4 = x * (1 + 0.05 * np.cos(4 * th))[:, None]
    liq = ph == LIQUID
    r4 = (np.hypot(*x[liq].T) ** 4).mean()
    assert abs(dg.mode_moment(x, ph, m, 4)) < 1e-3 * r4
    assert 0.08 * r4 < dg.mode_moment(x4, ph, m, 4) < 0.12 * r4
    assert abs(dg.mode_moment(x4, ph, m, 2)) < 1e-3 * abs(dg.mode_moment(x4, ph, m, 4))


def test_nonaffine_displacement_is_zero_for_an_affine_map_and_reads_a_lone_displacement():
    """D^2_min (Falk & Langer) vanishes under any affine map of a lattice (a strain and a
    rotation here) and is |delta|^2 / dx^2 for a particle moved by delta off that map: its
    neighbourhood is symmetric, so no affine map absorbs a uniform offset of its neighbours."""
    dx = 1e-5
    g = np.arange(12) * dx
    x0 = np.array(np.meshgrid(g, g)).reshape(2, -1).T
    c, s = math.cos(0.3), math.sin(0.3)
    F = np.array([[c, -s], [s, c]]) @ np.diag([1.08, 1 / 1.08])
    x = x0 @ F.T + 3e-5
    inner = np.all((x0 > 1.5 * dx) & (x0 < 9.5 * dx), axis=1)
    d2 = dg.nonaffine_displacement(x0, x, inner, dx)
    assert d2.size == inner.sum() and np.max(d2) < 1e-20
    i = 6 * 12 + 5
    delta = np.array([0.2, -0.1]) * dx
    x[i] += delta
    sel = np.zeros(len(x0), bool)
    sel[i] = True
    (d2i,) = dg.nonaffine_displacement(x0, x, sel, dx)
    assert d2i == pytest.approx(0.05, rel=1e-9)
