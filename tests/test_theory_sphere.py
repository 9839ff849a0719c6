"""The sphere's references (theory/solutions.py, for the axisymmetric mode),
each checked against an independent derivation: an ODE integration, a known limit, or the
formula as the issue states it."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from evapsph.theory import solutions as th

RHO_L, RHO_G, D, Y_S, SIGMA = 1000.0, 1.2, 2.6e-5, 0.3545, 0.0728


def test_lamb_mode2_is_the_issue_formula_and_rayleigh_without_gas():
    R = 3e-4
    w = th.lamb_frequency_sphere(2, SIGMA, RHO_L, RHO_G, R)
    assert w**2 == pytest.approx(24 * SIGMA / (R**3 * (3 * RHO_L + 2 * RHO_G)), rel=1e-14)
    # no outer fluid: Rayleigh's omega^2 = n (n-1) (n+2) sigma / (rho R^3), 8 sigma/(rho R^3) for n = 2
    for n in (2, 3, 4):
        assert th.lamb_frequency_sphere(n, SIGMA, RHO_L, 0.0, R)**2 == pytest.approx(
            n * (n - 1) * (n + 2) * SIGMA / (RHO_L * R**3), rel=1e-14)
    assert th.lamb_period_sphere(2, SIGMA, RHO_L, RHO_G, R) == pytest.approx(2 * math.pi / w, rel=1e-15)
    # the sphere's mode 2 is slower than the planar drop's (omega^2 = 6 sigma/(rho R^3) in 2D)
    assert w**2 < 8 * SIGMA / (RHO_L * R**3) and w**2 > 6 * SIGMA / ((RHO_L + RHO_G) * R**3)
    assert th.lamb_decay_rate_sphere(2, 1e-6, R) == pytest.approx(5e-6 / R**2, rel=1e-15)
    assert th.laplace_jump_sphere(SIGMA, R) == pytest.approx(2 * SIGMA / R, rel=1e-15)


def test_sphere_lifetime_without_far_field_is_the_d2_law():
    R0 = 3e-4
    assert th.lifetime_sphere(R0, math.inf, RHO_L, RHO_G, D, Y_S) == pytest.approx(
        th.d2_law_lifetime(2 * R0, RHO_L, RHO_G, D, Y_S), rel=1e-14)
    assert th.rate_sphere(R0, math.inf, RHO_G, D, Y_S) == pytest.approx(
        2 * math.pi * RHO_G * D * 2 * R0 * math.log1p(th.spalding(Y_S)), rel=1e-14)
    # the paper's 3D lifetimes (4.2835 s at Y_s = 0.3545) come from this law
    assert th.lifetime_sphere(R0, math.inf, RHO_L, RHO_G, 2e-5, Y_S) == pytest.approx(4.2835, rel=2e-3)


def test_sphere_radius_and_lifetime_integrate_the_rate_in_a_finite_far_field():
    """rho_l 4 pi R^2 dR/dt = -rate_sphere(R) integrated numerically for R_inf = 10 R0: R(t)
    and the lifetime agree with the closed forms; the finite far field shortens the life."""
    R0, R_inf = 3e-4, 3e-3

    def rhs(t, y):
        return [-th.rate_sphere(y[0], R_inf, RHO_G, D, Y_S) / (RHO_L * 4 * math.pi * y[0] ** 2)]

    life = th.lifetime_sphere(R0, R_inf, RHO_L, RHO_G, D, Y_S)
    t = np.linspace(0, 0.95 * life, 20)
    sol = solve_ivp(rhs, (0, t[-1]), [R0], t_eval=t, rtol=1e-11, atol=1e-16)
    np.testing.assert_allclose(th.radius_sphere(t, R0, R_inf, RHO_L, RHO_G, D, Y_S), sol.y[0], rtol=1e-7)
    assert th.radius_sphere(0.0, R0, R_inf, RHO_L, RHO_G, D, Y_S) == pytest.approx(R0, rel=1e-12)
    assert th.radius_sphere(1.01 * life, R0, R_inf, RHO_L, RHO_G, D, Y_S) == 0.0
    assert th.radius_sphere(0.9999 * life, R0, R_inf, RHO_L, RHO_G, D, Y_S) < 0.05 * R0
    free = th.lifetime_sphere(R0, math.inf, RHO_L, RHO_G, D, Y_S)
    assert life == pytest.approx(free * (1 - 2 * R0 / (3 * R_inf)), rel=1e-14) and life < free


@pytest.mark.parametrize("C", [1.05, 1.5, 2.0, 3.0, 6.0, 10.0])
def test_two_sphere_rate_ratio_matches_the_bispherical_series(C):
    """Kelvin's images against the independent bispherical-coordinate solution for two
    equal spheres at one potential: rate ratio = sinh(b) sum_n (-1)^(n+1) / sinh(n b),
    cosh(b) = C."""
    b = math.acosh(C)
    series = math.sinh(b) * sum((-1) ** (n + 1) / math.sinh(n * b) for n in range(1, 4000) if n * b < 700)
    assert th.two_sphere_rate_ratio(C) == pytest.approx(series, rel=1e-10)


def test_two_touching_spheres_evaporate_at_ln2_each_and_far_ones_as_one():
    assert th.two_sphere_rate_ratio(1.0) == pytest.approx(math.log(2.0), abs=1e-4)
    assert th.two_sphere_rate_ratio(1e3) == pytest.approx(1.0 - 1.0 / 2e3, abs=1e-6)
    with pytest.raises(ValueError, match="overlap"):
        th.two_sphere_rate_ratio(0.9)
