"""The elasticity of a particle lattice under the pair pressure (evapsph.theory.lattice), and
the mode-2 period it predicts against the simulated one."""
import pytest

from evapsph.verification import capillary as V
from evapsph.config import load_config
from evapsph.theory.lattice import lattice_offsets, pair_pressure_stress, predicted_mode2_error, shear_modulus


@pytest.mark.parametrize("kind", ["square", "hexagonal"])
def test_the_continuum_has_no_shear_modulus(kind):
    """At h = 5 dx the lattice sum is near the continuum: stress -p to 1 %, |G| < 0.005 p."""
    offsets, area = lattice_offsets(kind, 1.0, 11.0)
    sig = pair_pressure_stress(offsets, area, "hyperbolic", 5.0)
    assert sig[0, 0] == pytest.approx(-1.0, abs=0.01) and sig[1, 1] == pytest.approx(-1.0, abs=0.01)
    assert abs(sig[0, 1]) < 1e-12
    for angle in (0, 30, 45):
        assert abs(shear_modulus(kind, "hyperbolic", 5.0, angle)) < 0.005


def test_hexagonal_lattice_is_isotropic_and_the_square_one_is_not():
    """Hyperbolic kernel, h = 1.3 dx: the hexagonal lattice's G/p is 0.030 in every
    direction; the square lattice's is 0.235 along its axes and 0.070 along its diagonals."""
    hexa = [shear_modulus("hexagonal", "hyperbolic", 1.3, a) for a in (0, 15, 30, 45)]
    assert max(hexa) - min(hexa) < 1e-6 * abs(hexa[0])
    square_axes = shear_modulus("square", "hyperbolic", 1.3, 0)
    square_diag = shear_modulus("square", "hyperbolic", 1.3, 45)
    assert square_axes > 3 * square_diag > 6 * hexa[0] > 0


def test_the_square_lattice_is_stable_up_to_about_h_1_37_dx():
    """Hyperbolic kernel: both of the square lattice's moduli (along its axes and its
    diagonals) are positive at h = 1.3 and 1.35 dx, the axes' one smaller at 1.35 (0.15 p
    against 0.235 p); the diagonal one turns negative, an unstable arrangement, between
    1.37 and 1.38 dx (docs/verification.md: why 1.35 dx is the option offered)."""
    for h in (1.3, 1.35, 1.37):
        assert shear_modulus("square", "hyperbolic", h, 0) > 0 and shear_modulus("square", "hyperbolic", h, 45) > 0
    assert shear_modulus("square", "hyperbolic", 1.35, 0) < 0.7 * shear_modulus("square", "hyperbolic", 1.3, 0)
    assert shear_modulus("square", "hyperbolic", 1.38, 45) < 0


def test_quintic_lattice_is_nearly_continuum():
    """The quintic spline (support 3h) at h = 1.0 dx: |G/p| < 0.01 on both lattices."""
    for kind in ("square", "hexagonal"):
        assert abs(shear_modulus(kind, "quintic", 1.0)) < 0.01


def _period_error(lattice="square", angle=0.0, p_ref=150.0, h_factor=1.3):
    """Mode-2 period error at R/dx = 7.5, 2.5 ms (h = 1.3 dx unless given); and the
    liquid-lattice prediction T/T_R - 1 = (1 + 2 G R / (3 sigma))^(-1/2) - 1,
    G = (G/p)(p_r + sigma/R)."""
    over = {"domain.lattice": f'"{lattice}"', "numerics.p_ref": p_ref, "domain.h_factor": h_factor}
    if p_ref > 150:
        over["numerics.sound_speed_gas"] = 30.0  # the gas's stability at this p_r (momentum.py)
    (c,) = V.oscillating_drop(7.5, 2.5e-3, angle=angle, **over)
    cfg = load_config("oscillating-droplet", [f"domain.h_factor={h_factor!r}"])
    return c.measured / c.reference - 1, predicted_mode2_error(cfg, 3e-4, angle, lattice, p_ref)


@pytest.fixture(scope="module")
def square_axes():
    """The square lattice strained along its axes: the base of the variants' changes."""
    return _period_error()


@pytest.mark.parametrize("variant", [{"angle": 45.0}, {"lattice": "hexagonal"}, {"p_ref": 300.0},
                                     {"h_factor": 1.35}])
@pytest.mark.slow
@pytest.mark.xdist_group("lattice_square_axes")
def test_mode2_period_change_follows_the_lattice_modulus(square_axes, variant):
    """Changing the lattice's stiffness changes the mode-2 period as the liquid lattice's
    shear modulus predicts: against the square lattice strained along its axes at
    p_r = 150 Pa and h = 1.3 dx, the mode along its diagonal, the hexagonal lattice,
    p_r = 300 Pa and h = 1.35 dx (R/dx = 7.5, 2.5 ms; the change within 2 points of the
    predicted one). Measured changes +6.7, +8.5, -4.8 and +2.9 points against +7.1, +9.1,
    -3.3 and +3.4 predicted. At R/dx = 10 (3 ms)
    the periods themselves sit within 1.5 points of the prediction: -10.9 % (predicted
    -10.7 %), -5.0 % (-3.5 %), -2.2 % (-1.6 %), -15.5 % (-14.0 %); at R/dx = 7.5 all are
    about 3.5 points shorter still. This is the background-pressure dependence of the
    default's deficit, and why it does not converge with R/dx."""
    base_measured, base_predicted = square_axes
    measured, predicted = _period_error(**variant)
    change, expected = measured - base_measured, predicted - base_predicted
    assert change == pytest.approx(expected, abs=0.02), f"change {change:+.4f}, predicted {expected:+.4f}"


def test_fast_twin_the_mode2_deficit_and_its_change_follow_the_lattice():
    """Fast twin of test_mode2_period_change_follows_the_lattice_modulus and
    test_mode2_period_deficit_at_the_default_h_is_the_lattices: R/dx = 7.5 in a 1 mm box over
    2 ms, the square lattice at h = 1.3 dx is short by its modulus's prediction within 2.5
    points (measured -12.3 % against -10.7 %) and the hexagonal lattice's change from it is
    the predicted one within 2 points."""
    def error(lattice):
        (c,) = V.oscillating_drop(7.5, 2e-3, box=1e-3, **{"domain.lattice": f'"{lattice}"'})
        return c.measured / c.reference - 1, predicted_mode2_error(load_config("oscillating-droplet"), 3e-4, 0.0,
                                                                     lattice, 150.0)
    square, square_pred = error("square")
    hexa, hexa_pred = error("hexagonal")
    assert square == pytest.approx(square_pred, abs=0.025), (square, square_pred)
    assert hexa - square == pytest.approx(hexa_pred - square_pred, abs=0.02), (hexa - square, hexa_pred - square_pred)


def test_hexagonal_layout_fills_the_box_with_dx2_per_particle():
    """The hexagonal layout of a case: every particle carries about dx^2 (the fitted cell,
    within 3 %), the nearest neighbours are 1.075 dx apart all through the box and its walls
    (within 2 %), the walls are at least as deep as on the square lattice, and the drop's
    particles hold its area to 2 %."""
    import numpy as np
    from scipy.spatial import cKDTree

    from evapsph.engine.geometry import build_particles

    cfg = load_config("static-droplet", ['domain.lattice="hexagonal"'])
    dx, W, H = cfg.domain.dx, cfg.domain.width, cfg.domain.height
    parts, layout = build_particles(cfg)
    assert layout.cell_area == pytest.approx(dx * dx, rel=0.03)
    fluid = parts.phase != 2
    assert np.allclose(parts.m[fluid] / parts.rho[fluid], layout.cell_area)
    d, _ = cKDTree(parts.x).query(parts.x, k=2)
    assert np.allclose(d[:, 1], 1.0746 * dx, rtol=0.02)
    x = parts.x[fluid]
    assert x[:, 0].min() > 0 and x[:, 0].max() < W and x[:, 1].min() > 0 and x[:, 1].max() < H
    walls = parts.x[~fluid]
    depth = min(-walls[:, 0].min(), walls[:, 0].max() - W, -walls[:, 1].min(), walls[:, 1].max() - H)
    square, _ = build_particles(load_config("static-droplet"))
    square_depth = -square.x[square.phase == 2][:, 0].min()
    assert depth >= square_depth - 1e-12
    R = cfg.droplets[0].radius
    liquid_area = (parts.phase == 1).sum() * layout.cell_area
    assert liquid_area == pytest.approx(np.pi * R * R, rel=0.02)
    assert np.all(layout.lo < parts.x.min(axis=0)) and np.all(layout.hi > parts.x.max(axis=0))


@pytest.mark.slow
def test_the_lattice_yields_at_large_amplitude_and_the_period_returns_to_rayleighs():
    """The deficit is the elasticity of an arrangement that keeps its neighbours: started at
    0.025 m/s (surface strain 0.02) the liquid's non-affine displacement D^2_min stays far
    below dx^2 (measured 5.7e-4) and the period sits within 2 points of the prediction
    (-11.9 % against -10.7 %, R/dx = 10, 3 ms). Started at 0.2 m/s without liquid viscosity
    the arrangement rearranges (D^2_min 1.3 dx^2) and the period comes within 3 % of
    Rayleigh's (-0.2 %): the yielding releases the lattice's stress. That viscosity holds
    the rearrangement back (0.1 m/s: D^2_min 0.0018 with water's viscosity, 0.17 without)
    is the report's amplitude table, not asserted here."""
    (small,) = V.amplitude_study(10, 3e-3, (0.025,))
    (large,) = V.amplitude_study(10, 3e-3, (0.2,), {"inviscid": {"liquid.mu": 0.0}})
    predicted = predicted_mode2_error(load_config("oscillating-droplet"), 3e-4)
    assert small["d2"] < 0.01, small
    assert small["crossings"] == pytest.approx(predicted, abs=0.02), (small, predicted)
    assert large["d2"] > 0.3, large
    assert abs(large["crossings"]) < 0.03, large


def test_the_sphere_prediction_rests_on_the_strained_spheroid():
    """The two pieces of mode2_period_ratio_sphere, checked independently: (1) the
    volume-preserving strain z (1 + e), r / sqrt(1 + e) raises a sphere's area by
    (8/5) pi R^2 e^2 (the exact prolate-spheroid area, e = 1e-3); (2) the meridian lattice
    (square, hyperbolic, h = 1.3 dx) strained by diag(1 / sqrt(1 + e), 1 + e) answers with
    the deviatoric stress of a pure shear of 3e/4 (G (3e/4)), its area change adding none;
    and the prediction for the axisymmetric oscillating case is -11.9 %."""
    import math

    import numpy as np

    from evapsph.theory.lattice import mode2_period_ratio_sphere

    e, R = 1e-3, 1.0
    a, b = R * (1 + e), R / math.sqrt(1 + e)
    ecc = math.sqrt(1 - b * b / (a * a))
    area = 2 * math.pi * b * b * (1 + a / (b * ecc) * math.asin(ecc))
    assert (area - 4 * math.pi * R * R) / (math.pi * R * R * e * e) == pytest.approx(1.6, rel=0.01)
    from evapsph.physics.kernels import KERNEL_IDS, support_radius

    offsets, cell = lattice_offsets("square", 1.0, support_radius(KERNEL_IDS["hyperbolic"], 1.3) * 1.1)
    dev = []
    for s in (e, -e):
        sig = pair_pressure_stress(offsets, cell, "hyperbolic", 1.3, np.diag([1 / math.sqrt(1 + s), 1 + s]))
        dev.append(0.5 * (sig[1, 1] - sig[0, 0]))
    G = shear_modulus("square", "hyperbolic", 1.3, 0)
    assert (dev[0] - dev[1]) / (2 * 0.75 * e) == pytest.approx(G, rel=0.02)
    cfg = load_config("oscillating-droplet-axisymmetric")
    Gp = G * (cfg.numerics.p_ref + 2 * cfg.liquid.sigma / cfg.droplets[0].radius)
    energy_ratio = 0.75 * math.pi * Gp * R ** 3 / (1.6 * math.pi * cfg.liquid.sigma * R ** 2)
    R0 = cfg.droplets[0].radius
    assert mode2_period_ratio_sphere(Gp, R0, cfg.liquid.sigma) == pytest.approx(
        (1 + energy_ratio * R0) ** -0.5, rel=1e-12)
    assert predicted_mode2_error(cfg, R0) == pytest.approx(-0.119, abs=0.001)
