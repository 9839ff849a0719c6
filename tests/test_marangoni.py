"""Surface tension that varies with temperature and its Marangoni stress
(physics/marangoni.py): the stress is tangential, the thermocapillary flow of two layers
against its exact parallel flow, sigma(T) from the library, the budgets, and the paper's
constant sigma untouched."""
from __future__ import annotations

import numpy as np
import pytest

import evapsph
from evapsph.engine.state import BOUNDARY, LIQUID
from evapsph.physics.marangoni import marangoni_acceleration
from evapsph.theory.solutions import thermocapillary_layers as theory
from evapsph.verification.capillary import thermocapillary_layers


def test_the_marangoni_acceleration_is_the_tangential_part_of_grad_sigma():
    ax, ay = marangoni_acceleration(3.0, 4.0, 0.0, 1.0, 2.0, 1100.0)  # normal along y
    assert ay == 0.0 and ax == pytest.approx(2 * 2.0 * 3.0 / 1100.0)
    n = np.array([0.6, 0.8])
    ax, ay = marangoni_acceleration(5.0, -1.0, n[0], n[1], 1.0, 2.0)
    assert ax * n[0] + ay * n[1] == pytest.approx(0.0, abs=1e-15)
    assert np.hypot(ax, ay) == pytest.approx(abs(5.0 * n[1] + 1.0 * n[0]))  # |t . grad sigma|


def test_the_two_layer_theory_has_no_net_flux_and_the_stress_jump():
    H_l, H_g, mu_l, mu_g, tau = 2e-4, 3e-4, 1.0, 0.2, -5.0
    s_l, s_g = np.linspace(-H_l, 0, 2001), np.linspace(0, H_g, 2001)
    u_l, u_g = theory(s_l, H_l, H_g, mu_l, mu_g, tau), theory(s_g, H_l, H_g, mu_l, mu_g, tau)
    assert u_l[0] == pytest.approx(0, abs=1e-18) and u_g[-1] == pytest.approx(0, abs=1e-18)
    assert abs(np.trapezoid(u_l, s_l)) < 1e-6 * abs(u_l[-1]) * H_l
    assert abs(np.trapezoid(u_g, s_g)) < 1e-6 * abs(u_g[0]) * H_g
    du_l = np.gradient(u_l, s_l)[-1]
    du_g = np.gradient(u_g, s_g)[0]
    assert mu_g * du_g - mu_l * du_l + tau == pytest.approx(0.0, abs=1e-3 * abs(tau))
    assert u_l[-1] < 0  # toward lower x: the higher sigma for tau < 0


def test_the_thermocapillary_layers_follow_their_parallel_flow_coarse():
    """H/dx = 5 (the validate report has 10 and 15): the interface runs toward the cold end
    at the theory's speed, within 35 % at this resolution (measured 28.9 %), and without
    sigma_T nothing flows."""
    speed, profile = thermocapillary_layers(5)
    assert speed.measured < 0 and speed.error < 0.35 and profile.measured < 0.4
    y, u, u_th, H = (profile.details[k] for k in ("y", "u", "u_theory", "H"))
    gas = y > H
    # the gas's return flow against its parabola, within a sixth of u_s
    assert np.max(np.abs(u[gas] - u_th[gas])) < abs(speed.details["u_s"]) / 6
    still, _ = thermocapillary_layers(5, 2e-4, **{"liquid.sigma_T": 0.0})
    assert abs(still.measured) < 0.01 * abs(speed.details["u_s"])


def test_sigma_of_t_comes_from_the_library_and_keeps_the_budgets():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "domain.dx=8e-5", "evaporation.acceleration=50",
                                                             "evaporation.acceleration_ramp=0"])
    t = cfg.property_tables
    assert t["sigma"][0] > 1.1 * t["sigma"][-1]  # ethanol's sigma falls with T
    assert "as sigma(T) from" in cfg.sources[("liquid", "sigma")]
    sim = evapsph.Simulation(cfg)
    assert sim.marangoni
    for _ in range(40):
        sim.step()
    band = (sim.unit_normal != 0).any(axis=1) & (sim.state.phase != BOUNDARY)
    assert np.abs(sim.acc_marangoni[band]).max() > 0
    assert np.abs(sim.acc_marangoni[~band]).max() == 0
    liquid = sim.state.phase == LIQUID
    assert np.ptp(sim.sigma_local[liquid]) > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    f = sim.state.phase != BOUNDARY
    scale = float(np.abs(sim.state.m[f, None] * sim.state.v[f]).sum())
    assert np.abs(sim.momentum_error()).max() < 1e-12 * scale


def test_a_typed_sigma_t_is_the_linear_law_and_constant_sigma_stays_off():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "liquid.sigma_T=-1e-4", "domain.dx=8e-5"])
    assert np.all(cfg.property_tables["sigma"] == cfg.liquid.sigma)
    sim = evapsph.Simulation(cfg)
    assert sim.marangoni and sim.sigma_table is None
    T = sim.state.T.copy()  # the step's forces take sigma at the temperatures it starts with
    sim.step()
    assert np.allclose(sim.sigma_local, cfg.liquid.sigma - 1e-4 * (T - cfg.liquid.T0), rtol=0, atol=1e-15)
    assert np.ptp(sim.sigma_local) > 0
    for case in ("single-evaporation", "single-evaporation-axisymmetric", "droplet-coalescence"):
        sim = evapsph.Simulation(evapsph.load_config(case))
        assert not sim.marangoni and sim.sigma_local.size == 1


def test_an_axisymmetric_drop_with_marangoni_keeps_its_budgets():
    cfg = evapsph.load_config("single-evaporation-axisymmetric", ["liquid.sigma_T=-1.5e-4", "domain.dx=6e-5",
                                                                  "evaporation.acceleration=50"])
    sim = evapsph.Simulation(cfg)
    for _ in range(30):
        sim.step()
    assert sim.marangoni and np.abs(sim.acc_marangoni).max() > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    # the axial momentum (the radial one is not a conserved quantity of a ring)
    f = sim.state.phase != BOUNDARY
    scale = float(np.abs(sim.state.m[f] * sim.state.v[f, 1]).sum())
    assert abs(sim.mass_error()) < 1e-12 and abs(sim.momentum_error()[1]) < 1e-12 * scale


def test_a_pool_is_liquid_below_its_depth_and_its_walls_are_no_interface():
    cfg = evapsph.load_config("thermocapillary-layers", ["domain.dx=5e-5"])
    sim = evapsph.Simulation(cfg)
    s = sim.state
    fluid = s.phase != BOUNDARY
    assert np.array_equal(s.phase[fluid] == LIQUID, s.x[fluid, 1] < cfg.domain.liquid_depth)
    sim.step()
    # a normal only along the pool's surface, none on its walls
    band = (sim.unit_normal != 0).any(axis=1) & fluid
    assert np.all(np.abs(s.x[band, 1] - cfg.domain.liquid_depth) < 2 * sim.support)
    with pytest.raises(evapsph.ConfigError, match="liquid_depth"):
        evapsph.load_config("thermocapillary-layers", ["domain.liquid_depth=4.9e-4"])
    with pytest.raises(evapsph.ConfigError, match="does not evaporate"):
        evapsph.load_config("thermocapillary-layers", ["evaporation.enabled=true"])


def test_the_built_in_case_starts_with_its_temperature_field_and_flows_toward_the_cold_end():
    cfg = evapsph.load_config("thermocapillary-layers", ["domain.dx=5e-5"])
    sim = evapsph.Simulation(cfg)
    s = sim.state
    W = cfg.domain.width
    assert np.allclose(s.T, cfg.liquid.T0 + 2e4 * (s.x[:, 0] - W / 2), rtol=0, atol=1e-9)
    sim.advance(1e-4)  # T carried by the particles (no heat transfer), not held: the same flow
    band = (np.abs(s.x[:, 1] - cfg.domain.liquid_depth) < cfg.domain.dx) & (np.abs(s.x[:, 0] - W / 2) < 0.1 * W)
    assert s.v[band, 0].mean() < -1e-4  # m/s, toward the cold end (sigma_T < 0)


def test_a_sigma_t_that_makes_sigma_negative_is_refused_in_one_line():
    with pytest.raises(evapsph.ConfigError, match=r"sigma_T = -0.01 N/\(m K\) makes sigma negative at"):
        evapsph.load_config("thermocapillary-layers", ["liquid.sigma_T=-0.01", "domain.temperature_gradient=[1e6, 0]"])
    with pytest.raises(evapsph.ConfigError, match="expansion_coefficient"):
        evapsph.load_config("single-evaporation", ["liquid.expansion_coefficient=-0.001", "liquid.T0=300",
                                                   "gas.T0=900"])
