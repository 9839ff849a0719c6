import numpy as np
import pytest
from scipy.spatial import cKDTree

from evapsph.config import load_config
from evapsph.engine.geometry import build_particles
from evapsph.physics.kernels import KERNEL_IDS, normalisation, support_radius
from evapsph.engine.neighbours import NeighbourList
from evapsph.engine.solver import Simulation


def brute_pairs(x, radius):
    d = np.hypot(x[:, None, 0] - x[None, :, 0], x[:, None, 1] - x[None, :, 1])
    i, j = np.nonzero((d < radius) & ~np.eye(len(x), dtype=bool))
    return set(zip(i.tolist(), j.tolist()))


def listed(nl):
    i, j = nl.pairs()
    return set(zip(i.tolist(), j.tolist()))


@pytest.mark.parametrize("kernel", ["hyperbolic", "quintic"])
def test_pairs_match_brute_force_including_walls(kernel):
    cfg = load_config("static-droplet", ["domain.width=6e-4", "domain.height=6e-4", "domain.dx=4e-5",
                                         "droplets.0.x=3e-4", "droplets.0.y=3e-4", "droplets.0.radius=1.5e-4",
                                         f'numerics.kernel="{kernel}"'])
    parts, layout = build_particles(cfg)
    rng = np.random.default_rng(1)
    parts.x[parts.phase != 2] += rng.uniform(-0.3, 0.3, (int((parts.phase != 2).sum()), 2)) * cfg.domain.dx
    kid = KERNEL_IDS[kernel]
    h = cfg.h
    nl = NeighbourList(layout.lo, layout.hi, support_radius(kid, h), kid, h, normalisation(kid, h), cfg.domain.dx)
    V = parts.volume
    out = np.empty(parts.n)
    nl.update(parts.x, V, np.ones(parts.n), True, out)
    assert listed(nl) == brute_pairs(parts.x, support_radius(kid, h))
    # the walls are in the list: corner wall particles have neighbours too
    corner = np.argmin(parts.x.sum(axis=1))
    assert nl.count[corner] > 0


def test_verlet_rows_stay_exact_as_particles_move():
    rng = np.random.default_rng(7)
    dx = 1.0
    x = np.column_stack([a.ravel() for a in np.meshgrid(np.arange(20) + 0.5, np.arange(20) + 0.5)])
    kid, h = 0, 1.3
    radius = support_radius(kid, h)
    nl = NeighbourList(np.zeros(2), np.full(2, 20.0), radius, kid, h, normalisation(kid, h), dx)
    out = np.empty(len(x))
    V = np.ones(len(x))
    for step in range(40):
        x += rng.normal(0, 0.03, x.shape)
        nl.update(x, V, V, False, out)
        assert listed(nl) == brute_pairs(x, radius), f"step {step}"
    assert 1 < nl.rebuilds < 40


def test_kernel_values_in_list_are_the_kernel():
    cfg = load_config("static-droplet", ["domain.width=6e-4", "domain.height=6e-4", "domain.dx=4e-5",
                                         "droplets.0.x=3e-4", "droplets.0.y=3e-4", "droplets.0.radius=1.5e-4"])
    sim = Simulation(cfg)
    sim.compute_rates()
    nl, x = sim.neighbours, sim.state.x
    tree = cKDTree(x)
    i = 100
    j = nl.nbr[nl.start[i]:nl.end[i]]
    w = nl.w[nl.start[i]:nl.end[i]]
    from evapsph.physics.kernels import kernel_values
    r = np.hypot(*(x[i] - x[j]).T)
    keep = w > 0
    ref, _ = kernel_values(0, r[keep], sim.h, sim.norm)
    assert np.allclose(w[keep], ref, rtol=1e-14)
    assert keep.sum() == len(tree.query_ball_point(x[i], sim.support * (1 - 1e-12))) - 1
