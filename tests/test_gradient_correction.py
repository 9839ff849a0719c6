"""Kernel gradient correction of the pair pressure (evapsph.physics.gradient_correction): exact
gradients of linear fields, no lattice shear modulus, and the mode-2 period it restores."""
import numpy as np
import pytest

from evapsph.verification import capillary as V
from evapsph.physics.gradient_correction import corrected_offset
from evapsph.physics.kernels import KERNEL_IDS, normalisation, support_radius
from evapsph.engine.neighbours import NeighbourList

H = 1.3


def _cloud(F=np.eye(2), jitter=0.0, n=16, seed=3):
    """An n x n square lattice (dx = 1) mapped by F, optionally jittered; its neighbour
    list at h = 1.3 (hyperbolic kernel), the volumes (dx^2 det F) and the correction L."""
    g = np.arange(n) - (n - 1) / 2
    x = np.column_stack([a.ravel() for a in np.meshgrid(g, g)]) @ np.asarray(F).T
    x += np.random.default_rng(seed).uniform(-jitter, jitter, x.shape)
    kid = KERNEL_IDS["hyperbolic"]
    nl = NeighbourList(x.min(axis=0) - 1, x.max(axis=0) + 1, support_radius(kid, H), kid, H,
                       normalisation(kid, H), 1.0)
    V = np.full(len(x), abs(np.linalg.det(F)))
    L = np.empty((len(x), 3))
    nl.update(x, V, np.ones(len(x)), False, np.empty(len(x)), grad_corr=L)
    return x, nl, V, L


def _interior(x, margin):
    lo, hi = x.min(axis=0) + margin, x.max(axis=0) - margin
    return np.flatnonzero(((x > lo) & (x < hi)).all(axis=1))


def test_corrected_gradient_of_a_linear_field_is_exact_on_a_disordered_cloud():
    """sum_j V_j (f_j - f_i) L_i grad_i W_ij = grad f to round-off on a lattice jittered by
    +-0.3 dx, where the plain gradient is off by several percent."""
    x, nl, V, L = _cloud(jitter=0.3)
    grad = np.array([0.7, -1.9])
    f = x @ grad
    worst_plain = worst = 0.0
    for i in _interior(x, 3.0):
        j = nl.nbr[nl.start[i]:nl.end[i]]
        gk = nl.g[nl.start[i]:nl.end[i]]
        r = x[i] - x[j]
        plain = ((V[j] * (f[j] - f[i]) * gk)[:, None] * r).sum(axis=0)
        Li = np.array([[L[i, 0], L[i, 1]], [L[i, 1], L[i, 2]]])
        worst = max(worst, np.abs(Li @ plain - grad).max())
        worst_plain = max(worst_plain, np.abs(plain - grad).max())
    assert worst < 1e-10 * np.abs(grad).max()
    assert worst_plain > 0.02 * np.abs(grad).max()


def _virial(x, nl, V, L, i, corrected):
    """sigma / p of particle i under a uniform p: V sum_j r_ij (x) grad~_i W_ij, with the
    solver's pair gradient (corrected_offset) or the plain one."""
    s = np.zeros((2, 2))
    for k in range(nl.start[i], nl.end[i]):
        j = nl.nbr[k]
        r = x[i] - x[j]
        q = np.array(corrected_offset(L[i, 0], L[i, 1], L[i, 2], L, j, False, False, r[0], r[1])) if corrected else r
        s += V[j] * nl.g[k] * np.outer(r, q)
    return s


@pytest.mark.parametrize("angle", [0.0, 45.0])
def test_corrected_pair_pressure_has_no_lattice_shear_modulus(angle):
    """Under a homogeneous pure shear (strain 0.5 %) the square lattice's pair-pressure virial
    changes as G = 0.235 p (axes) / 0.070 p (diagonals) (evapsph.theory.lattice); with the corrected
    pair gradient it stays -p I to round-off: G = 0 on the lattice the solver builds."""
    from evapsph.theory.lattice import shear_modulus

    c, s = np.cos(np.radians(angle)), np.sin(np.radians(angle))
    R = np.array([[c, -s], [s, c]])
    n, t = R[:, 0], R[:, 1]
    dev = {}
    for e in (-0.005, 0.005):
        F = R @ np.diag([1 + e, 1 / (1 + e)]) @ R.T
        x, nl, V, L = _cloud(F)
        i = int(np.argmin(np.hypot(*x.T)))
        for corrected in (False, True):
            sig = _virial(x, nl, V, L, i, corrected)
            dev[corrected, e] = 0.5 * (n @ sig @ n - t @ sig @ t)
            if corrected:
                assert np.abs(sig + np.eye(2)).max() < 1e-12
    G_plain = (dev[False, 0.005] - dev[False, -0.005]) / 0.01
    assert G_plain == pytest.approx(shear_modulus("square", "hyperbolic", H, angle), rel=0.01)
    assert abs(dev[True, 0.005] - dev[True, -0.005]) < 1e-12


@pytest.mark.slow
def test_corrected_pair_pressure_restores_the_mode2_period():
    """The default square lattice at h = 1.3 dx, R/dx = 10, 3 ms: the period within 5 % of
    the 2D Rayleigh value with the correction (measured -1.9 %; -2.0 % at R/dx = 15 over
    5 ms, the report), where eq. 4 as printed is short by the lattice's elasticity
    (-10.9 %; tests/test_lattice.py). The corrected pair force is not the gradient of a
    pair potential, and the oscillation grows instead of decaying (README): the damped-sine
    fit's rate is negative (measured -106 1/s; eq. 4 as printed decays at +102 1/s)."""
    (corrected,) = V.oscillating_drop(10, 3e-3, **{"numerics.gradient_correction": "true"})
    assert abs(corrected.measured / corrected.reference - 1) < 0.05, corrected.measured / corrected.reference - 1
    assert corrected.details["fit_decay_rate"] < 0, corrected.details["fit_decay_rate"]


def test_fast_twin_corrected_pair_pressure_mode2_period():
    """Fast twin of test_corrected_pair_pressure_restores_the_mode2_period: R/dx = 7.5 in a
    1 mm box over 2 ms, the corrected pair pressure's period within 7 % of Rayleigh's
    (measured -4.5 %), where eq. 4 as printed is short by 12.3 % on the same run
    (tests/test_lattice.py's twin)."""
    (corrected,) = V.oscillating_drop(7.5, 2e-3, box=1e-3, **{"numerics.gradient_correction": "true"})
    assert abs(corrected.measured / corrected.reference - 1) < 0.07, corrected.measured / corrected.reference - 1
