"""Every option that no case sets: its non-default branch runs, changes the result, and
keeps what the model conserves (mass, vapour, energy, momentum to round-off)."""
import numpy as np
import pytest

import evapsph
from evapsph.physics.phases import BOUNDARY, LIQUID

#: the capillary engine's options, on the static drop at dx = 0.08 mm (R/dx = 3.75)
CAPILLARY = ["domain.dx=8e-5", "droplets.0.radius=3e-4"]
CAPILLARY_OPTIONS = [
    'numerics.pressure_average="density"',
    "numerics.colour_normalised=false",
    "numerics.curvature_smoothing=false",
    "numerics.normal_threshold=0.01",
    'numerics.artificial_stress_pressure="absolute"',
    "numerics.artificial_stress_n=2",
    "numerics.artificial_viscosity=0.5",
    "domain.boundary_layers=5",
]
#: the evaporation's options, on the paper's drop at dx = 0.08 mm, K = 300 (super-steps), merging early
EVAPORATION = ["domain.dx=8e-5", "evaporation.acceleration=300", "evaporation.acceleration_ramp=0",
               "evaporation.merge_ratio=0.999"]
EVAPORATION_OPTIONS = [
    'evaporation.stefan_Y="interface"',
    'evaporation.stefan_Y="gas"',
    "evaporation.saturation_cap=0.2",
    "evaporation.laplacian_correction=false",
    'evaporation.reservoir_exchange="centre"',
    "evaporation.vapour_enthalpy=true",
    'evaporation.phase_change_volume="removed"',
    "evaporation.split_distance=0.9",
    "evaporation.split_distance=0.9 evaporation.split_min_distance=0.7",  # binds on the lattice: 1 - 0.45 < 0.7
]


def _run(case, sets, steps):
    sim = evapsph.Simulation(evapsph.load_config(case, sets))
    for _ in range(steps):
        sim.step()
    return sim


def _fluid(sim):
    s = sim.state
    f = s.phase != BOUNDARY
    return np.concatenate([s.x[f].ravel(), s.v[f].ravel(), s.rho[f], s.T[f], s.Y[f]])


@pytest.fixture(scope="module")
def capillary_default():
    return _run("static-droplet", CAPILLARY, 40)


@pytest.mark.parametrize("option", CAPILLARY_OPTIONS)
def test_a_capillary_option_runs_its_branch_and_conserves(option, capillary_default):
    sim = _run("static-droplet", CAPILLARY + [option], 40)
    a, b = _fluid(sim), _fluid(capillary_default)
    assert a.shape != b.shape or not np.array_equal(a, b), f"{option} changed nothing"
    assert np.isfinite(a).all()
    m = sim.state.m[sim.state.phase != BOUNDARY]
    assert np.hypot(*sim.momentum_error()) < 1e-12 * float((m * np.abs(sim.state.v[sim.state.phase != BOUNDARY]).sum(1)).sum() + 1e-30)
    assert abs(sim.mass_error()) < 1e-14


@pytest.fixture(scope="module")
def evaporation_default():
    return _run("single-evaporation", EVAPORATION, 120)


@pytest.mark.parametrize("option", EVAPORATION_OPTIONS)
def test_an_evaporation_option_runs_its_branch_and_keeps_every_budget(option, evaporation_default):
    sim = _run("single-evaporation", EVAPORATION + option.split(), 120)
    a, b = _fluid(sim), _fluid(evaporation_default)
    assert a.shape != b.shape or not np.array_equal(a, b), f"{option} changed nothing"
    assert sim.evaporated_mass > 0
    if "split" in option:
        assert sim.merges > 0  # the daughters were placed by the option
    if "split_min_distance" in option:  # the minimum distance itself moved a daughter
        alone = _run("single-evaporation", EVAPORATION + ["evaporation.split_distance=0.9"], 120)
        assert not np.array_equal(_fluid(alone), a)
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    if option.startswith("evaporation.saturation_cap"):
        liquid = sim.state.phase == LIQUID
        assert sim.state.Y[liquid].max() == 0.2  # Y_s(353 K) = 0.354, capped
