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
    profiles = {}
    for variable in ("true", "false"):
        sim = strip(8, 10, 10, 1e-4, heat=True, mass=False, T_l=300.0, T_g=700.0, liquid=False,
                    extra=[*FLUIDS[:2], f"evaporation.variable_properties={variable}"])
        sim.advance(0.2)
        profiles[variable] = _column_profile(sim, sim.state.T)
        if sim.variable_properties:
            table = sim.property_tables["k"][1]  # the gas's k(T)
    grid = np.linspace(290.0, 710.0, 4201)
    k = np.array([table_value(t, table) for t in grid])
    phi_grid = np.concatenate(([0.0], np.cumsum(0.5 * (k[1:] + k[:-1]) * np.diff(grid))))

    def residual(y, f):
        return float(np.abs(f - np.polyval(np.polyfit(y, f, 1), y)).max())

    for variable, (y, T) in profiles.items():
        phi = np.interp(T, grid, phi_grid)
        if variable == "true":
            assert residual(y, phi) < 0.01 * np.ptp(phi)
            assert residual(y, T) > 5.0  # the profile is curved: k(T) mattered
        else:  # constant k: T is a line, so int k dT is not
            assert residual(y, phi) > 0.03 * np.ptp(phi)
            assert residual(y, T) < 2.0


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


def _heptane_sphere(variable: bool, **evaporation):
    """A 0.3 mm n-heptane sphere at 300 K in nitrogen at 741 K and 0.1 MPa, far field 4 R."""
    R = 3e-4
    return evapsph.load_config({
        "liquid": {"fluid": "n-heptane", "T0": 300.0}, "gas": {"fluid": "nitrogen", "T0": 741.0},
        "droplets": [{"x": 0.0, "y": 4 * R, "radius": R}],
        "domain": {"width": 4 * R, "height": 8 * R, "dx": 3e-5, "geometry": "axisymmetric", "far_field_radius": 4 * R,
                   "far_field_open": False},  # closed, as its numbers were measured
        "evaporation": {"enabled": True, "variable_properties": variable, **evaporation}})


def test_the_1d_reference_takes_the_variable_properties():
    """The 1D reference (analysis/transient_drop.py) reads k_l, k_g and D at the face
    temperatures. Its budgets still close; tables of constants give the constant model's
    history; and the heptane sphere heats slower with its variable properties than with the
    hot gas's constants, as the gas next to the drop is cooler: liquid mean T at 10 ms
    304.45 K (k(T), D(T), c_p(T) and the vapour mixed into the gas's k) against 305.53 K,
    and the evaporated mass at 50 ms less than half the constant model's (1.53e-9 against
    3.31e-9 in the history's units)."""
    from dataclasses import replace

    from evapsph.analysis.transient_drop import TransientDrop, problem_from_config

    times = np.linspace(0.0, 0.05, 6)
    var = problem_from_config(_heptane_sphere(True))
    const = problem_from_config(_heptane_sphere(False))
    assert var.tables is not None and const.tables is None
    a = TransientDrop(var).run(0.05, times)
    b = TransientDrop(const).run(0.05, times)
    assert a["energy_error"][-1] < 1e-10 and a["vapour_error"][-1] < 1e-10
    assert a["liquid_T_mean"][1] < b["liquid_T_mean"][1] - 0.5
    assert a["evaporated_mass"][-1] < 0.6 * b["evaporated_mass"][-1]
    flat = tuple(np.full(var.tables[0].size, v) for v in (const.k_l, const.k_g, const.D))
    c = TransientDrop(replace(const, tables=(var.tables[0], *flat))).run(0.05, times)
    np.testing.assert_allclose(c["liquid_T_mean"], b["liquid_T_mean"], rtol=1e-9)
    np.testing.assert_allclose(c["evaporated_mass"], b["evaporated_mass"], rtol=1e-6)


@pytest.mark.slow
def test_the_sph_sphere_and_the_1d_reference_see_the_same_effect_of_the_variable_properties():
    """The heptane sphere (R/dx = 10, frozen: nothing moves) with and without k(T), mu(T) and
    D(T), in SPH and in the 1D reference, to 10 ms. Both lag the reference by the same ~1 K
    in the liquid's mean T (the frozen SPH gas has no Stefan flow; the reference's does), so
    the check is the change the variable properties make. Measured, with the carrier's k and
    mu alone (``gas_mixture = false``; k, mu, c_p and D following T): the liquid's mean T
    falls by 0.942 K (SPH) and 0.932 K (reference); the evaporated mass is 0.499 (SPH) and
    0.459 (reference) of the constant model's. With the vapour mixed in (the default) the
    drop heats slower still in both, by 0.103 K (SPH) and 0.186 K (reference) more: the SPH
    gas particle next to the surface
    takes its k at its own Y, below the surface's Y_s where the reference reads it, so at
    this resolution SPH sees about half the mixture's effect (a first-order difference at the
    interface). About 12 min on 2 cores."""
    from evapsph.analysis.diagnostics import history_row
    from evapsph.analysis.transient_drop import transient_drop

    out = {}
    for arm, (variable, mixture) in {"mixed": (True, True), "carrier": (True, False), "const": (False, True)}.items():
        cfg = _heptane_sphere(variable, frozen=True, gas_mixture=mixture)
        ref = transient_drop(cfg, t_end=0.01, times=np.array([0.0, 0.01]))
        sim = evapsph.Simulation(cfg)
        sim.advance(0.01)
        out[arm] = (history_row(sim)["liquid_T_mean"], sim.evaporated_mass / sim.liquid_mass0,
                    ref["liquid_T_mean"][-1], ref["evaporated_mass"][-1] / ref["liquid_mass"][0])
    (T_v, e_v, Tr_v, er_v), (T_c, e_c, Tr_c, er_c) = out["carrier"], out["const"]
    assert T_v - T_c == pytest.approx(Tr_v - Tr_c, abs=0.05)
    assert Tr_v - Tr_c < -0.5  # the effect is there to be measured
    assert e_v / e_c == pytest.approx(er_v / er_c, abs=0.06)
    T_m, _, Tr_m, _ = out["mixed"]
    assert T_m < T_v - 0.05 and Tr_m < Tr_v - 0.05  # the vapour's lower k slows the heating in both


def test_the_gas_mixture_rules_against_their_limits_and_coolprops_humid_air():
    """Wilke's viscosity and the Wassiljewa-Mason-Saxena conductivity of a vapour-carrier
    mixture: the pure species at Y = 0 and 1, one species with itself, and water vapour in
    air at 350 K against CoolProp's humid-air transport (Herrmann, Kretzschmar & Gatley
    2009): within 2.5 % (mu) and 3.5 % (k) up to a relative humidity of 60 % (Y = 0.17;
    measured 1.5 % and 2.2 % there)."""
    from CoolProp.CoolProp import PropsSI
    from CoolProp.HumidAirProp import HAPropsSI

    from evapsph.physics.properties import mixture_value

    assert mixture_value(1.0, 2.0, 3e-5, 2e-5, 0.0, 0.1, 0.03) == 2.0
    assert mixture_value(1.0, 2.0, 3e-5, 2e-5, 1.0, 0.1, 0.03) == pytest.approx(1.0, rel=1e-12)
    assert mixture_value(0.5, 0.5, 2e-5, 2e-5, 0.37, 0.03, 0.03) == pytest.approx(0.5, rel=1e-12)
    T, p, Mw, Ma = 350.0, 101325.0, 0.018015268, 0.028965
    mu_a, k_a = PropsSI("V", "T", T, "P", p, "Air"), PropsSI("L", "T", T, "P", p, "Air")
    mu_v, k_v = (library.vapour_transport(key, "Water", T, p) for key in ("mu", "k"))
    for rh in (0.1, 0.3, 0.6):
        W = HAPropsSI("W", "T", T, "P", p, "R", rh)
        Y = W / (1 + W)
        mu = mixture_value(mu_v, mu_a, mu_v, mu_a, Y, Mw, Ma)
        k = mixture_value(k_v, k_a, mu_v, mu_a, Y, Mw, Ma)
        assert mu == pytest.approx(HAPropsSI("mu", "T", T, "P", p, "R", rh), rel=0.025)
        assert k == pytest.approx(HAPropsSI("k", "T", T, "P", p, "R", rh), rel=0.035)
        assert mu < mu_a and k < k_a  # the lighter, less viscous, less conducting vapour


def test_the_gas_takes_the_vapour_into_its_k_and_mu():
    cfg = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "domain.dx=8e-5"])
    t = cfg.property_tables
    assert "k_vapour" in t and "mixed with Ethanol vapour" in cfg.sources[("gas", "mu")]
    sim = evapsph.Simulation(cfg)
    gas = sim.state.phase == evapsph.engine.state.GAS
    sim.state.Y[gas] = 0.3
    sim.local_property("k", sim.state.phase, sim.k_local)
    carrier = np.array([table_value(T, make_table(t["T"], t["k_gas"])) for T in sim.state.T[gas]])
    assert np.all(sim.k_local[gas] < 0.9 * carrier)  # ethanol vapour conducts less than air
    typed = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true", "gas.k=0.03"])
    assert "k_vapour" not in typed.property_tables  # a typed gas k: no mixing
    off = evapsph.load_config("examples/ethanol-drop.toml", ["evaporation.variable_properties=true",
                                                             "evaporation.gas_mixture=false"])
    assert "k_vapour" not in off.property_tables and "mixed" not in off.sources[("gas", "k")]
