"""Mass and momentum are conserved to round-off (pair forces are antisymmetric; the
walls' share is tallied as the wall impulse, the CSF's as the CSF impulse)."""
import numpy as np
import pytest

from evapsph.engine.solver import Simulation
from evapsph.engine.state import BOUNDARY


def moving_drop(make, *extra):
    return Simulation(make("droplets.0.velocity=[0.3, -0.2]", "droplets.0.mode=2", "droplets.0.amplitude=0.2",
                           *extra))


def test_momentum_without_surface_tension_is_conserved_to_round_off(small_drop_config):
    sim = moving_drop(small_drop_config, "numerics.surface_tension=false")
    p0 = sim.fluid_momentum().copy()
    scale = np.abs(sim.state.m * np.hypot(*sim.state.v.T)).sum()
    for _ in range(300):
        sim.step()
    assert np.abs(sim.fluid_momentum() - p0).max() > 1e-6 * scale  # the walls did push
    assert np.abs(sim.momentum_error()).max() < 1e-12 * scale
    assert np.array_equal(sim.csf_impulse, np.zeros(2))


@pytest.mark.parametrize("viscosity, corrected", [("laplacian", False), ("full", False), ("laplacian", True)])
def test_momentum_balance_with_surface_tension(small_drop_config, viscosity, corrected):
    """Also with the corrected pair pressure (numerics.gradient_correction), whose pair
    gradient 1/2 (L_i + L_j) grad_i W_ij is antisymmetric."""
    sim = moving_drop(small_drop_config, f'numerics.viscosity="{viscosity}"', "liquid.mu=0.01",
                      f"numerics.gradient_correction={str(corrected).lower()}")
    scale = np.abs(sim.state.m * np.hypot(*sim.state.v.T)).sum()
    for _ in range(300):
        sim.step()
    assert np.abs(sim.momentum_error()).max() < 1e-12 * scale


def test_net_csf_force_on_a_symmetric_drop_is_small(small_drop_config):
    sim = Simulation(small_drop_config())
    sim.compute_rates()
    s = sim.state
    f = s.phase != BOUNDARY
    net = (s.m[f, None] * sim.acc_st[f]).sum(axis=0)
    gross = (s.m[f] * np.hypot(*sim.acc_st[f].T)).sum()
    assert gross > 0
    assert np.abs(net).max() < 1e-10 * gross


def test_mass_and_particle_count_are_constant(small_drop_config):
    sim = moving_drop(small_drop_config)
    m0 = sim.state.m.sum()
    n0 = sim.state.n
    for _ in range(200):
        sim.step()
    assert sim.state.n == n0
    assert abs(sim.state.m.sum() - m0) <= 1e-14 * m0


def test_rest_state_stays_at_rest_without_surface_tension(small_drop_config):
    sim = Simulation(small_drop_config("numerics.surface_tension=false", 'numerics.initial_pressure="reference"'))
    for _ in range(200):
        sim.step()
    assert np.abs(sim.state.v).max() < 1e-9


def test_advance_in_chunks_ends(small_drop_config):
    """A loop ``while sim.t < end: sim.advance(min(sim.t + end / 13, end))`` ends: where
    the chunks' sum falls a round-off short of ``end`` (here by 4e-20 s after 13 calls),
    the next call lands on it (before the fix that call did nothing, for ever)."""
    from evapsph.engine.solver import Simulation

    sim = Simulation(small_drop_config())
    end, calls = 1e-4, 0
    while sim.t < end and calls < 100:
        sim.advance(min(sim.t + end / 13, end))
        calls += 1
    assert calls <= 14 and sim.t == end
