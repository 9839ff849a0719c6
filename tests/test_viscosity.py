"""The viscous pair terms (momentum.py): their dissipation against the continuum's, and
the viscous decay of a drop oscillation against Lamb's rate 2 n (n - 1) nu / R^2."""
import numpy as np
import pytest

from evapsph.verification import capillary as V
from evapsph.physics.kernels import HYPERBOLIC, kernel_values, normalisation, support_radius
from evapsph.theory.lattice import lattice_offsets
from evapsph.physics.momentum import pressure_viscous_pair

FLOWS = {  # velocity gradient G (u = G r) and 2 e:e, the dissipation of an incompressible flow / mu
    "strain": (np.array([[1.0, 0.0], [0.0, -1.0]]), 4.0),
    "shear": (np.array([[0.0, 1.0], [0.0, 0.0]]), 1.0),
    "rotation": (np.array([[0.0, -1.0], [1.0, 0.0]]), 0.0),
}


def _dissipation(G, full, h_over_dx=5.0, mu=1.0):
    """-(1/2) sum_j f_ij . u_ij / V_i at a lattice particle: its share of the dissipation
    rate per unit volume of the pair term, for the linear flow u = G r."""
    dx = 1.0
    h = h_over_dx * dx
    ij, _ = lattice_offsets("square", dx, support_radius(HYPERBOLIC, h) * 1.1)
    r = np.hypot(ij[:, 0], ij[:, 1])
    _, dw = kernel_values(HYPERBOLIC, r, h, normalisation(HYPERBOLIC, h))
    V2 = dx**4
    total = 0.0
    for (xj, yj), rj, dwj in zip(ij, r, dw):
        rx, ry = -xj, -yj                      # r_ij = r_i - r_j, particle i at the origin
        ux, uy = G @ np.array([rx, ry])        # u_ij = G r_ij
        fx, fy = pressure_viscous_pair(V2, V2, 1.0, 1.0, 0.0, 0.0, mu, dwj / rj, rx, ry, rx, ry, ux, uy,
                                       0.01 * h * h, False, full)
        total += fx * ux + fy * uy
    return -0.5 * total / dx**2


@pytest.mark.parametrize("flow", FLOWS)
def test_full_viscous_term_dissipates_two_mu_e_e(flow):
    """The "full" term dissipates 2 mu e:e for every linear incompressible flow (zero for a
    rigid rotation). Near the continuum (h = 5 dx) to within 2 %."""
    G, exact = FLOWS[flow]
    d = _dissipation(G, True)
    assert d == pytest.approx(exact, rel=0.02, abs=1e-12)


@pytest.mark.parametrize("flow", FLOWS)
def test_laplacian_viscous_term_dissipates_mu_grad_u_squared(flow):
    """Eq. 4's term dissipates mu |grad u|^2: right for a shear, half for a strain, and it
    damps a rigid rotation (what makes the drop's irrotational oscillation decay at half
    Lamb's rate). Near the continuum (h = 5 dx) to within 2 %."""
    G, _ = FLOWS[flow]
    assert _dissipation(G, False) == pytest.approx(float((G * G).sum()), rel=0.02)


def test_decay_rate_of_a_damped_cosine():
    t = np.linspace(0, 5e-3, 201)
    lam = 300.0
    assert V.decay_rate(t, np.exp(-lam * t) * np.cos(2 * np.pi * t / 1.5e-3 + 0.3)) == pytest.approx(lam, rel=0.01)


@pytest.mark.slow
def test_viscous_decay_of_mode2():
    """Mode 2 at R/dx = 10, mu_l = 0.01 Pa s, 4 ms, h = 1.3 dx. The two pair terms share the
    numerical damping, so their difference in decay rate should be half Lamb's rate
    (the Laplacian term misses half the dissipation, tests above): measured 0.99 x (4 ms;
    1.04 x over 5 ms). The full term's rate, numerical damping included, is 1.08 x Lamb's
    (478 1/s against 444); the Laplacian term's (the default) 0.58 x (258 1/s)."""
    full, laplacian, difference = V.viscous_decay(10, 4e-3)
    for c in (full, difference):
        assert c.passed, f"{c.name}: measured {c.measured:.4g}, reference {c.reference:.4g}"
    assert laplacian.measured < 0.75 * laplacian.reference


def test_fast_twin_viscous_decay_of_mode2():
    """Fast twin of test_viscous_decay_of_mode2: R/dx = 5, mu_l = 0.01 Pa s, 3 ms: the full
    term's rate (numerical damping included) within 20 % of Lamb's 444 1/s (measured 393),
    the Laplacian term's (the default) below 0.75 of it (measured 221: it misses half the
    dissipation, the tests above)."""
    full, laplacian, _ = V.viscous_decay(5, 3e-3)
    assert full.passed, f"{full.name}: measured {full.measured:.4g}, reference {full.reference:.4g}"
    assert laplacian.measured < 0.75 * laplacian.reference


def test_decay_rate_of_a_short_record_is_not_biased_by_its_mean():
    """A drop started round with the mode's flow gives a decaying sine, whose mean over
    3.5 periods is a few per cent of its first crest. Measured about zero the rate comes out
    right; about the mean it would be off by more than 5 % (on the mode-2 drop, R/dx = 10,
    mu_l = 0.01 Pa s, 5 ms: 539 and 267 1/s about the mean, 485 and 255 about zero)."""
    t = np.linspace(0, 5e-3, 201)
    lam = 450.0
    signal = np.exp(-lam * t) * np.sin(2 * np.pi * t / 1.4e-3)
    assert abs(signal.mean()) > 0.02
    assert V.decay_rate(t, signal) == pytest.approx(lam, rel=0.01)
    assert abs(V.decay_rate(t, signal - signal.mean()) / lam - 1) > 0.05
