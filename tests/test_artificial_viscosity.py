"""Monaghan's artificial viscosity (``[numerics] artificial_viscosity``,
physics/artificial_viscosity.py): a pair force only between approaching particles of one
phase, antisymmetric, none on a rigid motion, and a damping of compression."""
import numpy as np
import pytest

import evapsph
from evapsph.physics.artificial_viscosity import artificial_viscosity_pair
from evapsph.physics.phases import BOUNDARY


def test_the_pair_force_acts_on_approach_only_and_is_antisymmetric():
    args = (0.5, 20.0, 1e-5, 1e-12, 1000.0, 990.0, 1e-10, 1.1e-10, -3e8)
    fx, fy = artificial_viscosity_pair(*args, 0.6e-5, 0.8e-5, -0.3, -0.1)  # approaching
    assert fx != 0.0 and fy != 0.0
    gx, gy = artificial_viscosity_pair(0.5, 20.0, 1e-5, 1e-12, 990.0, 1000.0, 1.1e-10, 1e-10, -3e8,
                                       -0.6e-5, -0.8e-5, 0.3, 0.1)  # the same pair seen from j
    assert (gx, gy) == pytest.approx((-fx, -fy), rel=1e-15)
    # it pushes the two apart: along r_ij on i
    assert fx * 0.6e-5 + fy * 0.8e-5 > 0.0
    assert artificial_viscosity_pair(*args, 0.6e-5, 0.8e-5, 0.3, 0.1) == (0.0, 0.0)   # separating
    assert artificial_viscosity_pair(*args, 0.6e-5, 0.8e-5, 0.8, -0.6) == (0.0, 0.0)  # u_ij normal to r_ij


def _accelerations(case, alpha, velocity):
    sim = evapsph.Simulation(evapsph.load_config(case, [f"numerics.artificial_viscosity={alpha}"]))
    s = sim.state
    fluid = s.phase != BOUNDARY
    s.v[fluid] = velocity(s.x[fluid], s.x[fluid].mean(axis=0))
    sim.compute_rates()
    return sim, sim.acc.copy()


@pytest.mark.parametrize("case", ["static-droplet", "static-droplet-axisymmetric"])
def test_a_rigid_motion_feels_none_and_a_compression_is_resisted_with_momentum_kept(case):
    axis = "axisymmetric" in case
    translate = (lambda x, c: np.tile([0.0, 0.3], (len(x), 1)))
    rotate = (lambda x, c: np.stack([-(x[:, 1] - c[1]), x[:, 0] - c[0]], axis=1) * 300.0)
    _, a0 = _accelerations(case, 0.0, translate)
    _, a1 = _accelerations(case, 1.0, translate)
    assert np.array_equal(a0, a1)  # u_ij = 0
    squeeze = (lambda x, c: -(x - c) * 300.0 * (np.array([0.0, 1.0]) if axis else 1.0))
    sim, a0 = _accelerations(case, 0.0, squeeze)
    _, a1 = _accelerations(case, 1.0, squeeze)
    s = sim.state
    fluid = s.phase != BOUNDARY
    da = (a1 - a0)[fluid]
    if not axis:  # a rigid rotation: u_ij . r_ij = 0 up to round-off (no swirl in the axisymmetric mode)
        _, r0 = _accelerations(case, 0.0, rotate)
        _, r1 = _accelerations(case, 1.0, rotate)
        assert np.abs(r1 - r0).max() < 1e-9 * np.abs(da).max()
    x = s.x[fluid] - s.x[fluid].mean(axis=0)
    assert np.abs(da).max() > 0.0
    # against the squeeze: outward where the flow is inward
    assert float((da * x).sum()) > 0.0
    if not axis:  # the pair force is antisymmetric: it sums to nothing over the fluid
        m = s.m[fluid][:, None]
        assert np.abs((m * da).sum(axis=0)).max() < 1e-12 * np.abs(m * da).sum()
