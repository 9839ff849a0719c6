"""Heat capacity that varies with temperature (physics/enthalpy.py): the enthalpy table,
its slope and inverse, and the energy budget of an evaporating drop whose c_p follows T in
every transport stepping, with merging."""
from __future__ import annotations

import numpy as np
import pytest

import evapsph
from evapsph.engine.state import BOUNDARY
from evapsph.physics.enthalpy import enthalpy, enthalpy_table, heat_capacity, temperature


def test_the_enthalpy_table_is_c_p_t_for_a_constant_c_p_and_its_inverse_is_exact():
    T = np.linspace(280.0, 420.0, 15)
    flat = enthalpy_table(T, np.full(T.size, 1000.0))
    for t in (250.0, 280.0, 333.3, 420.0, 470.0):  # the ends extrapolate linearly
        assert enthalpy(t, flat) == pytest.approx(1000.0 * t, rel=1e-14)
        assert heat_capacity(t, flat) == pytest.approx(1000.0, rel=1e-12)
    rising = enthalpy_table(T, 1000.0 + 2.0 * (T - 280.0))  # c_p from 1000 to 1280
    for t in (250.0, 281.0, 350.5, 419.9, 470.0):
        assert temperature(enthalpy(t, rising), rising) == pytest.approx(t, rel=1e-13)
    # c_p is the slope of h's segment: h(T + dT) - h(T) = c_p dT within one
    t, dT = 351.0, 0.5
    assert enthalpy(t + dT, rising) - enthalpy(t, rising) == pytest.approx(heat_capacity(t, rising) * dT, rel=1e-12)
    # int c_p dT between two grid points, exactly as the trapezoid of a linear c_p
    assert enthalpy(420.0, rising) - enthalpy(280.0, rising) == pytest.approx(1000.0 * 140 + 140.0 ** 2, rel=1e-12)


@pytest.mark.parametrize("stepping, extra", [("rkl2", []), ("euler", ["evaporation.vapour_enthalpy=true"])])
def test_an_evaporating_drop_with_c_p_of_t_keeps_its_energy(stepping, extra):
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "domain.dx=8e-5", "evaporation.acceleration=50",
                                                             "evaporation.acceleration_ramp=0",
                                                             f'evaporation.transport_stepping="{stepping}"', *extra])
    t = cfg.property_tables
    assert t["cp_liquid"][-1] > 1.1 * t["cp_liquid"][0]  # ethanol's c_p rises with T (2532 to 2926 J/(kg K))
    sim = evapsph.Simulation(cfg)
    assert sim.variable_cp
    for _ in range(60):
        sim.step()
    assert sim.substeps > 1 and sim.evaporated_mass > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12


def test_a_merge_keeps_the_enthalpy_not_the_mean_temperature():
    """A light liquid particle 30 K hotter than the one it merges into: sum m h(T) is kept
    to round-off (the merged particle takes the mean enthalpy; the mass-weighted mean T would
    not keep it, h not being linear in T)."""
    from evapsph.engine.state import LIQUID

    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true", "domain.dx=8e-5"])
    sim = evapsph.Simulation(cfg)
    sim.step()
    s = sim.state
    liquid = np.flatnonzero(s.phase == LIQUID)
    a = int(liquid[np.argmax(s.x[liquid, 0])])  # the rightmost liquid particle: on the surface
    s.m[a] *= 0.3
    s.T[a] += 30.0
    E = sim.energy_total()
    assert sim.merge_split() == 1
    assert sim.energy_total() == pytest.approx(E, rel=1e-14)


def test_a_typed_c_p_stays_the_constant_model():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "liquid.cp=2400", "gas.cp=1010"])
    sim = evapsph.Simulation(cfg)
    assert not sim.variable_cp
    assert np.all(cfg.property_tables["cp_liquid"] == 2400.0)
    s = sim.state
    f = s.phase != BOUNDARY
    assert sim.energy_total() == pytest.approx(float((s.m[f] * sim.props.cp[s.phase[f]] * s.T[f]).sum()), rel=1e-15)


def test_the_1d_reference_with_c_p_of_t_closes_its_energy_and_a_flat_table_is_the_constant_model():
    """The 1D reference (analysis/transient_drop.py) carries V h with c_p(T): the heptane
    sphere's energy holds to 1e-10 with c_p(T), and an enthalpy table of the constant c_p
    gives the constant model's history."""
    import sys
    from dataclasses import replace
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from test_properties import _heptane_sphere

    from evapsph.analysis.transient_drop import TransientDrop, problem_from_config
    from evapsph.physics.enthalpy import enthalpy_table

    times = np.linspace(0.0, 0.02, 3)
    var = problem_from_config(_heptane_sphere(True))
    assert var.enthalpy is not None
    a = TransientDrop(var).run(0.02, times)
    assert a["energy_error"][-1] < 1e-10 and a["vapour_error"][-1] < 1e-10
    grid = var.tables[0]
    flat = replace(var, enthalpy=(enthalpy_table(grid, np.full(grid.size, var.cp_g)),
                                  enthalpy_table(grid, np.full(grid.size, var.cp_l))))
    b = TransientDrop(flat).run(0.02, times)
    c = TransientDrop(replace(var, enthalpy=None)).run(0.02, times)
    np.testing.assert_allclose(b["liquid_T_mean"], c["liquid_T_mean"], rtol=1e-9)
    np.testing.assert_allclose(b["evaporated_mass"], c["evaporated_mass"], rtol=1e-6)
    assert a["liquid_T_mean"][-1] != pytest.approx(c["liquid_T_mean"][-1], abs=0.01)  # c_p(T) moves it
