"""Particle shifting (``[numerics] shifting``, physics/shifting.py): each step a particle
moves by -beta h^2 grad C, C = sum_j V_j W_ij, at most 0.1 dx; none on a uniform lattice,
toward the room a shrunken particle leaves, only the phases asked for, and no budget moves."""
import numpy as np
import pytest

import evapsph
from evapsph.engine.neighbours import entry
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.physics.shifting import SHIFT_MAX, SHIFT_PHASES, shift_positions
from evapsph.verification import evaporation as ve


def _shift(case, beta, phases="liquid", shrink=None, sets=()):
    """A case's kinematic pass with shifting on (``shrink``: a particle that gave up 90 % of
    its volume first, as with phase_change_volume "removed"); its moves by :func:`moves`."""
    sim = evapsph.Simulation(evapsph.load_config(case, [f"numerics.shifting={beta}",
                                                        f'numerics.shifting_phases="{phases}"', *sets]))
    sim.refresh_neighbours()
    if shrink is not None:
        sim.V[shrink] *= 0.1
    assert sim.shifting == SHIFT_PHASES[phases]
    sim._kinematics()
    return sim


def moves(sim):
    """The move of each particle in a full acoustic step (coefficient beta h^2), as the drift
    applies it (physics.shifting.shift_positions)."""
    coef = sim.shift_coefficient(sim.limits["acoustic"])
    assert coef == pytest.approx(sim.cfg.numerics.shifting * sim.h ** 2, rel=1e-15)
    x = np.zeros_like(sim.grad_c)
    shift_positions(x, sim.grad_c, coef, SHIFT_MAX * sim.cfg.domain.dx)
    return x


def _centre_liquid(sim):
    s = sim.state
    liq = np.flatnonzero(s.phase == LIQUID)
    c = s.x[liq].mean(axis=0)
    return liq[np.argmin(np.hypot(*(s.x[liq] - c).T))]


def test_a_uniform_lattice_does_not_shift_and_the_shift_is_minus_beta_h2_grad_c():
    sim = _shift("static-droplet", 0.1, "fluid")
    dx = sim.cfg.domain.dx
    # the drop, the gas and the walls fill one lattice: grad C vanishes (to round-off of dx)
    assert np.abs(moves(sim)).max() < 1e-12 * dx
    # by a shrunken particle: the pass is -beta h^2 sum_j V_j grad W_ij, summed here in Python
    i = _centre_liquid(sim)
    sim = _shift("static-droplet", 0.1, "fluid", shrink=i)
    s, rows = sim.state, sim.neighbours.rows
    moved = np.flatnonzero(np.abs(moves(sim)).max(axis=1) > 1e-6 * dx)
    assert moved.size >= 8 and i not in moved  # its neighbours move, it does not (symmetry)
    for k in moved:
        grad = np.zeros(2)
        for e in range(rows.start[k], rows.end[k]):
            j, _ = entry(rows.nbr[e], False)
            grad += sim.V[j] * rows.g[e] * (s.x[k] - s.x[j])
        assert moves(sim)[k] == pytest.approx(-0.1 * sim.h ** 2 * grad, rel=1e-9, abs=1e-12 * dx)
    assert np.all(moves(sim)[s.phase == BOUNDARY] == 0.0)


def test_a_particle_by_a_wall_is_not_moved():
    """An open far field lets out the gas that crosses into its walls: the gas by a wall
    stays put even where the room next to it is short (a wall particle shrunk here)."""
    base = _shift("static-droplet", 0.1, "fluid")
    s, rows, dx = base.state, base.neighbours.rows, base.cfg.domain.dx
    walled = np.zeros(s.n, bool)
    for k in np.flatnonzero(s.phase != BOUNDARY):
        js = [entry(rows.nbr[e], False)[0] for e in range(rows.start[k], rows.end[k]) if rows.g[e] != 0.0]
        walled[k] = any(s.phase[j] == BOUNDARY for j in js)
    # the wall particle nearest the fluid, shrunk: only fluid particles by walls could see it
    wall = np.flatnonzero(s.phase == BOUNDARY)
    fluid_x = s.x[s.phase != BOUNDARY]
    w = wall[np.argmin([np.hypot(*(fluid_x - s.x[i]).T).min() for i in wall])]
    sim = _shift("static-droplet", 0.1, "fluid", shrink=w)
    assert walled.sum() > 10
    assert np.all(moves(sim)[walled] == 0.0) and np.abs(moves(sim)).max() < 1e-12 * dx


@pytest.mark.parametrize("case", ["static-droplet", "static-droplet-axisymmetric"])
def test_the_neighbours_of_a_shrunken_particle_move_into_its_room_by_at_most_a_tenth_of_dx(case):
    base = _shift(case, 0.1, "fluid")
    i = _centre_liquid(base)
    sim = _shift(case, 0.1, "fluid", shrink=i)
    s, dx = sim.state, sim.cfg.domain.dx
    moved = moves(sim) - moves(base)
    r = s.x[i] - s.x
    d = np.hypot(*r.T)
    near = (d > 0.5 * dx) & (d < 1.5 * dx) & (s.phase != BOUNDARY)
    assert near.sum() >= 4
    toward = (moved[near] * r[near]).sum(axis=1) / d[near]
    assert np.all(toward > 0.0)  # each nearest neighbour moves toward the room
    assert np.hypot(*moves(sim).T).max() <= SHIFT_MAX * dx * (1 + 1e-12)
    # five times the beta: five times the move, up to the cap
    big = _shift(case, 0.5, "fluid", shrink=i)
    five = np.minimum(5.0 * np.hypot(*moves(sim).T), SHIFT_MAX * dx)
    assert np.hypot(*moves(big).T) == pytest.approx(five, rel=1e-9, abs=1e-12 * dx)


def test_liquid_shifting_moves_no_gas_particle():
    sim = _shift("static-droplet", 0.1, "liquid")
    s = sim.state
    assert np.all(moves(sim)[s.phase != LIQUID] == 0.0)
    i = _centre_liquid(sim)
    sim = _shift("static-droplet", 0.1, "liquid", shrink=i)
    assert np.abs(moves(sim)[s.phase == LIQUID]).max() > 0.0
    fluid = _shift("static-droplet", 0.1, "fluid", shrink=i)
    liq = s.phase == LIQUID
    assert np.array_equal(moves(sim)[liq], moves(fluid)[liq])


def test_off_it_moves_nothing_and_on_it_keeps_the_budgets_of_a_strong_drop():
    """Shifting moves positions only: the strong drop at R/dx 5 with it keeps its mass,
    vapour and momentum budgets at round-off, and it changes where the particles are."""
    sets = [*ve.STRONG_DROP, "domain.dx=4e-5", *ve.strong_cell("planar", 0.9, 10.0)]
    runs = {}
    for beta in (0.0, 0.1):
        sim = evapsph.Simulation(evapsph.load_config("single-evaporation", sets + [f"numerics.shifting={beta}"]))
        sim.advance(5e-6)
        runs[beta] = sim
    off, on = runs[0.0], runs[0.1]
    assert off.grad_c.shape == (1, 2) and off.shifting == 0
    assert not np.array_equal(off.state.x, on.state.x)
    assert abs(on.mass_error()) < 1e-12 and abs(on.vapour_error()) < 1e-12
    s = on.state
    scale = float(np.abs(s.m[:, None] * s.v).sum())
    assert np.abs(on.momentum_error()).max() < 1e-12 * scale
