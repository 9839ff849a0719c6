"""Radiation from hot surroundings (physics/radiation.py): the surface area the liquid's
particles carry, the absorbed heat against eps sigma_SB (T_w^4 - T_s^4) A t, and the energy
budget with it."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.physics.phases import LIQUID
from evapsph.physics.radiation import SIGMA_SB, net_flux

#: a frozen drop that only heats: no vapour, no conduction from the gas, surroundings at 1500 K
HEATING = ["evaporation.frozen=true", "evaporation.mass_transfer=false", "evaporation.heat_transfer=true",
           "liquid.emissivity=1", "gas.T0=1500", "gas.k=1e-8", "evaporation.acceleration=1",
           "evaporation.acceleration_ramp=0"]


def test_the_grey_body_flux():
    assert net_flux(0.93, 741.0, 300.0) == pytest.approx(0.93 * 5.670374419e-8 * (741.0 ** 4 - 300.0 ** 4), rel=1e-15)
    assert net_flux(1.0, 300.0, 300.0) == 0.0 and net_flux(0.5, 300.0, 400.0) < 0.0


@pytest.mark.parametrize("case, A, bound", [
    ("single-evaporation", lambda R: 2 * math.pi * R, 0.02),          # measured -1.4 %
    ("frozen-evaporation-axisymmetric", lambda R: 2 * R * R, 0.015),  # measured -0.8 % (4 pi R^2 per 2 pi)
])
def test_the_absorbed_heat_is_the_flux_times_the_surface(case, A, bound):
    """R/dx = 10: the liquid's surface areas sum to the drop's surface, the absorbed heat is
    q'' A t, and the energy (sensible + radiated in) is conserved to round-off."""
    cfg = evapsph.load_config(case, ["domain.dx=3e-5", *HEATING])
    sim = evapsph.Simulation(cfg)
    sim.advance(2e-3)
    R = cfg.droplets[0].radius
    liquid = sim.state.phase == LIQUID
    assert abs(sim.surface_area[liquid].sum() / A(R) - 1) < bound
    q = SIGMA_SB * (1500.0 ** 4 - cfg.liquid.T0 ** 4)
    assert abs(sim.radiation_heat / (q * A(R) * sim.t) - 1) < bound
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert sim.state.T[liquid].max() > cfg.liquid.T0  # it heats


@pytest.mark.parametrize("stepping", ["euler", "rkl2"])
def test_radiation_keeps_the_budgets_of_an_evaporating_drop(stepping):
    cfg = evapsph.load_config("single-evaporation", [
        "domain.dx=8e-5", "liquid.emissivity=0.93", "gas.T0=741", "evaporation.acceleration=300",
        "evaporation.acceleration_ramp=0", f"evaporation.transport_stepping={stepping}"])
    sim = evapsph.Simulation(cfg)
    for _ in range(60):
        sim.step()
    assert sim.substeps > 1 and sim.radiation_heat > 0 and sim.evaporated_mass > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert abs(sim.mass_error()) < 1e-12


def test_no_emissivity_no_radiation():
    sim = evapsph.Simulation(evapsph.load_config("single-evaporation", ["domain.dx=8e-5"]))
    for _ in range(5):
        sim.step()
    assert sim.radiation_heat == 0.0 and not np.any(sim.qrad)
