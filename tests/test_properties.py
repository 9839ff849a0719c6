"""Temperature-dependent conductivity and diffusivity (``[evaporation] variable_properties``,
physics/properties.py): the tables, steady conduction through a gas whose k doubles across
it against its exact (Kirchhoff) solution, the budgets, and the refusals."""
from __future__ import annotations

import numpy as np
import pytest

import evapsph
from evapsph.fluids import library
from evapsph.physics.properties import pair_conductivity, table_value
from evapsph.physics.saturation import make_table
from evapsph.verification.evaporation import _column_profile, strip

FLUIDS = ['liquid.fluid="n-heptane"', 'gas.fluid="nitrogen"', "evaporation.variable_properties=true"]


def test_the_tables_are_the_librarys_and_a_typed_value_stays_constant():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true", "gas.D=2e-5"])
    t = cfg.property_tables
    assert t["T"][0] == pytest.approx(310.0) and t["T"][-1] == pytest.approx(393.0)
    i = int(np.argmin(np.abs(t["T"] - 373.0)))
    assert t["k_gas"][i] == pytest.approx(library.transport("k", "Air", t["T"][i], 101325.0, "gas", False))
    assert np.all(t["D"] == 2e-5)  # typed: constant
    assert "as k(T) from 310 to 393 K" in cfg.sources[("gas", "k")]
    assert t["k_gas"][-1] > 1.2 * t["k_gas"][0]  # air's k rises with T
    assert t["mu_liquid"][0] > 1.5 * t["mu_liquid"][-1]  # ethanol's viscosity falls with T
    assert t["mu_liquid"][-1] == pytest.approx(library.transport("mu", "Ethanol", 351.0, 101325.0, "liquid", True),
                                               rel=0.05)  # held 0.5 K below the boiling point


def test_table_value_interpolates_and_holds_the_ends():
    table = make_table(np.array([300.0, 400.0, 500.0]), np.array([1.0, 3.0, 4.0]))
    assert table_value(350.0, table) == pytest.approx(2.0)
    assert table_value(450.0, table) == pytest.approx(3.5)
    assert table_value(100.0, table) == 1.0 and table_value(900.0, table) == 4.0


def test_the_pair_conductivity_is_the_constant_models_table():
    k_l, k_g = 0.6, 0.026
    assert pair_conductivity(k_l, k_g, False, False, 2.0) == pytest.approx(4 * k_l * k_g / (k_l + k_g))
    assert pair_conductivity(k_g, k_g, False, True, 2.0) == pytest.approx(4 * k_g)   # interface reservoir
    assert pair_conductivity(k_l, k_g, False, True, 1.0) == pytest.approx(4 * k_l * k_g / (k_l + k_g))


def test_steady_conduction_follows_the_kirchhoff_solution():
    """Nitrogen between walls at 300 and 700 K (k from 0.025 to 0.052 W/(m K) over the
    table's 280-720 K): at steady state the heat flux k dT/dy is uniform, so Phi(T) = int k dT
    is linear in y while T is not. Measured at dx = 0.1 mm, 20 rows, 0.2 s (steady: the same
    at 0.4 s): Phi's largest residual from a line 0.22 % of its span, T's 20.1 K from its
    line. The same strip with constant k: Phi 5.0 % off a line, T 0.8 K."""
    sim = strip(8, 10, 10, 1e-4, heat=True, mass=False, T_l=300.0, T_g=700.0, liquid=False, extra=FLUIDS)
    assert sim.variable_properties
    sim.advance(0.2)
    y, T = _column_profile(sim, sim.state.T)
    table = sim.property_tables[1]
    grid = np.linspace(290.0, 710.0, 4201)
    k = np.array([table_value(t, table) for t in grid])
    phi_grid = np.concatenate(([0.0], np.cumsum(0.5 * (k[1:] + k[:-1]) * np.diff(grid))))
    phi = np.interp(T, grid, phi_grid)

    def residual(f):
        return float(np.abs(f - np.polyval(np.polyfit(y, f, 1), y)).max())

    assert residual(phi) < 0.01 * (phi.max() - phi.min())
    assert residual(T) > 5.0  # the profile is curved: k(T) mattered


def test_variable_properties_keep_the_budgets_of_an_evaporating_drop():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "domain.dx=8e-5", "evaporation.acceleration=50",
                                                             "evaporation.acceleration_ramp=0"])
    sim = evapsph.Simulation(cfg)
    for _ in range(40):
        sim.step()
    gas = sim.state.phase == evapsph.engine.state.GAS
    assert sim.substeps > 1 and sim.evaporated_mass > 0
    liquid = sim.state.phase == evapsph.engine.state.LIQUID
    assert np.ptp(sim.k_local[gas]) > 0 and np.ptp(sim.D_local[gas]) > 0 and np.ptp(sim.mu_local[liquid]) > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    assert np.abs(sim.momentum_error()).max() < 1e-12


def test_variable_properties_need_both_fluids_by_name():
    with pytest.raises(evapsph.ConfigError, match=r"variable_properties needs both fluids by name"):
        evapsph.load_config("single-evaporation", ["evaporation.variable_properties=true"])
