import math

import numpy as np
import pytest
from scipy import integrate

from evapsph.physics import kernels
from evapsph.physics.kernels import KERNEL_IDS, SUPPORT, kernel_values, normalisation


@pytest.mark.parametrize("name", ["hyperbolic", "cubic", "quintic"])
def test_kernel_integrates_to_one_in_2d(name):
    kid = KERNEL_IDS[name]
    h = 1.7e-5
    a = normalisation(kid, h, 2)
    f = lambda r: 2 * math.pi * r * kernel_values(kid, np.array([r]), h, a)[0][0]
    val, _ = integrate.quad(f, 0, SUPPORT[kid] * h, points=[h, 2 * h], limit=200)
    assert abs(val - 1.0) < 1e-10


@pytest.mark.parametrize("dim", [1, 3])
def test_hyperbolic_normalisation_other_dimensions(dim):
    h = 1.0
    a = normalisation(kernels.HYPERBOLIC, h, dim)
    if dim == 1:
        f = lambda r: 2 * kernel_values(0, np.array([r]), h, a)[0][0]
    else:
        f = lambda r: 4 * math.pi * r * r * kernel_values(0, np.array([r]), h, a)[0][0]
    val, _ = integrate.quad(f, 0, 2, points=[1], limit=200)
    assert abs(val - 1.0) < 1e-10


@pytest.mark.parametrize("name", ["hyperbolic", "cubic", "quintic"])
def test_derivative_matches_finite_difference(name):
    kid = KERNEL_IDS[name]
    h = 1.0
    a = normalisation(kid, h, 2)
    r = np.linspace(0.05, SUPPORT[kid] - 0.05, 200)
    w_p, _ = kernel_values(kid, r + 1e-6, h, a)
    w_m, _ = kernel_values(kid, r - 1e-6, h, a)
    _, dw = kernel_values(kid, r, h, a)
    assert np.max(np.abs((w_p - w_m) / 2e-6 - dw)) < 1e-6


def test_hyperbolic_has_no_inflection_and_a_cusp():
    a = normalisation(0, 1.0, 2)
    _, dw = kernel_values(0, np.array([0.0, 1e-9]), 1.0, a)
    assert dw[0] < 0  # W'(0) != 0: the cusp
    _, dw = kernel_values(0, np.linspace(0, 2, 401), 1.0, a)
    assert np.all(dw[:-1] < 0)  # monotone: no inflection inside the support where W' = 0


@pytest.mark.parametrize("name", ["hyperbolic", "cubic", "quintic"])
def test_zero_first_moment_on_a_lattice(name):
    kid = KERNEL_IDS[name]
    dx = 1.0
    h = 1.3 * dx
    a = normalisation(kid, h, 2)
    i = np.arange(-6, 7)
    X, Y = np.meshgrid(i * dx, i * dx)
    r = np.hypot(X, Y).ravel()
    w, _ = kernel_values(kid, r, h, a)
    assert abs((X.ravel() * w).sum()) < 1e-14
    assert abs((Y.ravel() * w).sum()) < 1e-14


@pytest.mark.parametrize("hdx,expected", [(1.2, 1.083), (1.3, 1.065), (1.5, 1.045)])
def test_lattice_summation_bias_of_the_hyperbolic_kernel(hdx, expected):
    """The reference lattice sums (docs/model.md section 1): sum_j V_j W_ij on a square lattice."""
    i = np.arange(-5, 6)
    X, Y = np.meshgrid(i * 1.0, i * 1.0)
    w, _ = kernel_values(0, np.hypot(X, Y).ravel(), hdx, normalisation(0, hdx, 2))
    assert abs(w.sum() - expected) < 5e-4
