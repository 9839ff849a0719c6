"""Fluids by name (evapsph.fluids): the library's properties at the case's state, Fuller's
diffusivity, the library's saturation curve, typed overrides, sources and errors."""
import subprocess
import sys

import numpy as np
import pytest

import evapsph
from evapsph.config import ConfigError, to_toml
from evapsph.fluids import library
from evapsph.fluids.diffusivity import diffusion_volume, fuller
from evapsph.physics.saturation import Saturation, mole_fraction

CP = pytest.importorskip("CoolProp.CoolProp")

DROP = {"domain": {"width": 1.2e-3, "height": 1.2e-3, "dx": 4e-5},
        "droplets": [{"x": 6e-4, "y": 6e-4, "radius": 2e-4}]}


def _case(liquid, gas, **extra):
    data = {**DROP, "liquid": dict(liquid), "gas": dict(gas)}
    data.update(extra)
    return evapsph.load_config(data)


def _p_sat(cfg, T):
    """p_sat(T) [Pa] of the case's saturation law (X_s p)."""
    law = Saturation.from_config(cfg).law
    return mole_fraction(T, law) / law.p_ratio


def test_fuller_reproduces_its_worked_example():
    """Allyl chloride in air at 298 K and 1 bar (Poling, Prausnitz & O'Connell, 5th ed.,
    Example 11-3): V = 3 C + 5 H + Cl = 80.25, D = 0.096 cm^2/s; measured 0.0975 (Lugg 1968)."""
    V = diffusion_volume("allyl chloride", {"C": 3, "H": 5, "Cl": 1})
    assert V == pytest.approx(80.25, abs=1e-12)
    D = fuller(298.0, 1e5, 76.53e-3, 28.97e-3, V, diffusion_volume("Air", {}))
    assert D == pytest.approx(0.096e-4, abs=0.0005e-4)
    assert D == pytest.approx(0.0975e-4, rel=0.03)
    # it scales as T^1.75 / p
    assert fuller(596.0, 2e5, 76.53e-3, 28.97e-3, V, 19.7) == pytest.approx(D * 2.0 ** 0.75, rel=1e-12)


def test_a_molecule_without_volumes_is_refused():
    with pytest.raises(ValueError, match="Si"):
        diffusion_volume("silane", {"Si": 1, "H": 4})


def test_heptane_in_nitrogen_takes_every_property_from_the_library():
    cfg = _case({"fluid": "n-heptane", "T0": 300.0}, {"fluid": "nitrogen", "T0": 741.0, "pressure": 1e5})
    liq, gas, p = cfg.liquid, cfg.gas, 1e5
    assert liq.rho == CP.PropsSI("D", "T", 300.0, "P", p, "n-Heptane")
    assert liq.mu == CP.PropsSI("V", "T", 300.0, "P", p, "n-Heptane")
    assert liq.k == CP.PropsSI("L", "T", 300.0, "P", p, "n-Heptane")
    assert liq.cp == CP.PropsSI("C", "T", 300.0, "P", p, "n-Heptane")
    assert liq.sigma == CP.PropsSI("I", "T", 300.0, "Q", 0, "n-Heptane")
    assert liq.latent_heat == pytest.approx(CP.PropsSI("H", "T", 300.0, "Q", 1, "n-Heptane")
                                            - CP.PropsSI("H", "T", 300.0, "Q", 0, "n-Heptane"), rel=1e-14)
    assert liq.boiling_point == pytest.approx(371.58, abs=0.1)  # CRC Handbook: 98.4 C
    assert liq.molar_mass == pytest.approx(0.100202, rel=1e-6)
    assert gas.rho == CP.PropsSI("D", "T", 741.0, "P", p, "Nitrogen")
    assert gas.rho == pytest.approx(p * 0.0280134 / (8.314462618 * 741.0), rel=2e-3)  # nearly ideal there
    assert gas.k == CP.PropsSI("L", "T", 741.0, "P", p, "Nitrogen")
    V_l = 7 * 15.9 + 16 * 2.31
    assert gas.D == pytest.approx(fuller(741.0, p, liq.molar_mass, gas.molar_mass, V_l, 18.5), rel=1e-14)
    src = cfg.sources
    assert src[("liquid", "T0")] == "typed" and "CoolProp" in src[("liquid", "rho")]
    assert src[("gas", "D")].startswith("Fuller") and "741 K" in src[("gas", "D")]


def test_a_typed_value_overrides_the_library_and_says_so():
    cfg = _case({"fluid": "water", "T0": 300.0, "rho": 1000.0}, {"fluid": "air", "T0": 373.0, "D": 2.6e-5})
    assert cfg.liquid.rho == 1000.0 and cfg.gas.D == 2.6e-5
    assert cfg.liquid.mu == CP.PropsSI("V", "T", 300.0, "P", 101325.0, "Water")
    text = to_toml(cfg)
    assert "rho = 1000.0  # [kg/m^3] reference density <- typed" in text
    assert "D = 2.6e-05" in text and "<- typed" in text.split("D = 2.6e-05")[1].splitlines()[0]
    mu_line = next(ln for ln in text.splitlines() if ln.startswith("mu = ") and "Water" in ln)
    assert "<- CoolProp" in mu_line and "300 K" in mu_line


def test_an_override_of_the_state_moves_the_library_values():
    cfg = _case({"fluid": "ethanol", "T0": 300.0}, {"fluid": "air", "T0": 373.0})
    warm = evapsph.load_config(cfg, ["liquid.T0=330.0"])
    assert warm.liquid.rho == CP.PropsSI("D", "T", 330.0, "P", 101325.0, "Ethanol") < cfg.liquid.rho


@pytest.mark.parametrize("name", [n for n in library.NAMED if n not in ("nitrogen", "air")])
def test_every_named_liquid_resolves_in_air(name):
    T_b = library.saturation_temperature(library.canonical_name(name), 101325.0)
    cfg = _case({"fluid": name, "T0": T_b - 20.0}, {"fluid": "air", "T0": 400.0})
    for key in ("rho", "mu", "k", "cp", "sigma", "latent_heat", "molar_mass", "boiling_point"):
        assert cfg.sources[("liquid", key)] != "typed"
    assert 500.0 < cfg.liquid.rho < 1100.0 and 1e-4 < cfg.liquid.mu < 5e-3 and 0.08 < cfg.liquid.k < 0.7
    assert 5e-6 < cfg.gas.D < 5e-5 and cfg.sources[("gas", "D")].startswith("Fuller")


def test_acetone_takes_its_transport_from_perrys_tables():
    cfg = _case({"fluid": "acetone", "T0": 298.15}, {"fluid": "air", "T0": 373.0})
    assert "Perry's" in cfg.sources[("liquid", "mu")] and "Perry's" in cfg.sources[("liquid", "k")]
    assert cfg.liquid.mu == pytest.approx(0.306e-3, rel=0.03)  # CRC Handbook: 0.306 mPa s at 25 C
    assert cfg.liquid.k == pytest.approx(0.161, rel=0.03)      # CRC Handbook: 0.161 W/(m K) at 25 C


@pytest.mark.parametrize("T, p", [(275.0, 0.698451167e3), (450.0, 0.932203564e6), (625.0, 16.9082693e6)])
def test_the_library_curve_of_water_is_iapws95(T, p):
    """IAPWS-95 (Wagner & Pruss 2002), the release's Table 8: p_sat at 275, 450 and 625 K."""
    cfg = _case({"fluid": "water", "T0": 300.0, "saturation": "library"}, {"fluid": "air", "T0": 373.0})
    assert _p_sat(cfg, T) == pytest.approx(p, rel=1e-5)


@pytest.mark.parametrize("T", [300.0, 330.0, 360.0])
def test_the_library_curve_of_heptane_is_the_measured_one(T):
    """n-heptane against the NIST WebBook's Antoine fit of measured vapour pressures
    (Carruth & Kobayashi 1973, 299-372 K): log10(p/bar) = 4.02832 - 1268.636/(T - 56.199)."""
    cfg = _case({"fluid": "n-heptane", "T0": 300.0, "saturation": "library"}, {"fluid": "nitrogen", "T0": 500.0})
    assert _p_sat(cfg, T) == pytest.approx(1e5 * 10.0 ** (4.02832 - 1268.636 / (T - 56.199)), rel=5e-3)


@pytest.mark.parametrize("T", [290.0, 333.3, 371.0])
def test_the_library_law_is_its_definition(T):
    """Y_s of the tabulated curve against the library's own p_sat(T) / p, to the table's 1e-6."""
    cfg = _case({"fluid": "n-heptane", "T0": 300.0, "saturation": "library"},
                {"fluid": "nitrogen", "T0": 500.0, "pressure": 2e5}, evaporation={"saturation_cap": 0.999})
    X = CP.PropsSI("P", "T", T, "Q", 0, "n-Heptane") / 2e5
    M_v, M_a = cfg.liquid.molar_mass, cfg.gas.molar_mass
    assert Saturation.from_config(cfg)(T) == pytest.approx(X * M_v / (X * M_v + (1 - X) * M_a), rel=1e-6)


@pytest.mark.parametrize("liquid, gas, words", [
    ({"fluid": "heptan"}, {}, ["[liquid] fluid = 'heptan'", "n-heptane"]),
    ({}, {"fluid": "nitrogn"}, ["[gas] fluid = 'nitrogn'", "nitrogen"]),
    ({"fluid": "ethanol", "T0": 360.0}, {}, ["[liquid] T0 = 360 K", "boiling point", "lower [liquid] T0"]),
    ({"fluid": "water", "T0": 300.0}, {"fluid": "water", "T0": 300.0}, ["[gas] T0", "condense"]),
    ({"saturation": "library"}, {}, ['saturation = "library"', "name the fluid"]),
])
def test_bad_fluid_input_is_one_line_naming_the_key(liquid, gas, words):
    with pytest.raises(ConfigError) as err:
        _case(liquid, gas)
    text = str(err.value)
    assert "\n" not in text and all(w in text for w in words), text


def test_an_unknown_fluid_exits_2_and_writes_nothing(tmp_path):
    case = tmp_path / "drop.toml"
    case.write_text('[liquid]\nfluid = "dodekane"\n[[droplets]]\nx = 1.2e-3\ny = 1.2e-3\nradius = 2e-4\n')
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "evapsph", "run", str(case), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "n-dodecane" in r.stderr and not out.exists()
    r = subprocess.run([sys.executable, "-m", "evapsph", "show-config", "examples/ethanol-drop.toml"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and "<- Fuller" in r.stdout and "Ethanol at 330 K" in r.stdout, r.stderr


def test_the_example_is_the_few_lines_a_name_allows():
    """examples/ethanol-drop.toml types no property; the library's equal a hand-typed case."""
    cfg = evapsph.load_config("examples/ethanol-drop.toml")
    for key in ("rho", "mu", "k", "cp", "sigma", "latent_heat", "molar_mass", "boiling_point"):
        assert cfg.sources[("liquid", key)].startswith("CoolProp")
    assert cfg.liquid.rho == pytest.approx(757.0, rel=1e-3)  # ethanol at 330 K
    assert cfg.liquid.boiling_point == pytest.approx(351.4, abs=0.3)


LIBRARY_WATER = ['liquid.fluid="water"', 'gas.fluid="air"', 'liquid.saturation="library"']


def _library_drop(sets=()):
    """The paper's drop at dx = 0.08 mm with water's library curve and h_v(T) (the case
    types its other properties, not its latent heat)."""
    return evapsph.Simulation(evapsph.load_config("single-evaporation", ["domain.dx=8e-5", *LIBRARY_WATER, *sets]))


def test_the_library_law_takes_h_v_at_each_particles_temperature_and_keeps_the_energy_budget():
    sim = _library_drop(["evaporation.acceleration=1"])
    assert sim.hv_table.size and "h_v(T)" in sim.cfg.sources[("liquid", "saturation")]
    for _ in range(3):
        sim.advance(sim.t + 1e9, max_steps=100)
        assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
        assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    liquid = (sim.state.phase == evapsph.physics.phases.LIQUID) & (sim.mdot != 0.0)
    T = sim.state.T[liquid]
    h = [CP.PropsSI("H", "T", t, "Q", 1, "Water") - CP.PropsSI("H", "T", t, "Q", 0, "Water") for t in T[:20]]
    assert np.allclose(sim.hv_used[liquid][:20], h, rtol=1e-6)
    assert sim.latent_released > 0 and abs(sim.latent_released / sim.evaporated_mass / h[0] - 1) < 0.01


def test_the_library_law_keeps_the_energy_budget_through_super_steps():
    sim = _library_drop(["evaporation.acceleration=300", "evaporation.acceleration_ramp=0"])
    for _ in range(40):
        sim.step()
    assert sim.substeps > 1 and sim.evaporated_mass > 0
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12


def test_a_typed_latent_heat_stays_the_energy_equations():
    sim = evapsph.Simulation(evapsph.load_config("single-evaporation", ["domain.dx=8e-5", *LIBRARY_WATER,
                                                                        "liquid.latent_heat=2.3e6"]))
    assert sim.hv_table.size == 0 and sim.cfg.liquid.latent_heat == 2.3e6


def test_the_quasi_steady_estimate_sits_at_its_wet_bulb():
    """Heptane in nitrogen at 741 K and 0.1 MPa (the heptane-drop conditions): the wet-bulb
    balance 1 + B_T = (1 + B_M)^phi holds at the estimate's T_s, T_s lies below the boiling
    point, and K = 8 rho D ln(1 + B_M) / rho_l of its reference mixture."""
    from evapsph.fluids.quasi_steady import evaporation_constant, reference_state

    est = evaporation_constant("n-heptane", "nitrogen", 741.0, 1e5)
    _, residual = reference_state("n-heptane", "nitrogen", est.T_s, 741.0, 1e5)
    assert abs(residual) < 1e-8
    assert 330.0 < est.T_s < library.saturation_temperature("n-Heptane", 1e5)
    assert est.T_r == pytest.approx(est.T_s + (741.0 - est.T_s) / 3, rel=1e-14)
    assert est.K == pytest.approx(8 * est.rho * est.D * np.log1p(est.B_M) / est.rho_l, rel=1e-14)
    assert 0.1 < est.K_mm2_s < 0.5
    # a pressurised gas: the wet bulb rises toward the higher boiling point
    assert evaporation_constant("n-heptane", "nitrogen", 741.0, 1e6).T_s > est.T_s + 50


@pytest.mark.parametrize("case", ["examples/heptane-sphere.toml", "examples/ethanol-drop.toml"])
def test_a_resolved_config_read_back_is_the_case_it_came_from(case, tmp_path):
    """A run's config.toml (what --resume and `evapsph reference DIR` read) writes every
    library value as a number; read back, a number that is exactly the library's counts as
    the library's, so the temperature-dependent tables, the library's h_v(T) and each source
    are the case's own (typed, they stayed constant: the heptane sphere's reference from its
    run directory fell to d^2/d0^2 = 0.768 at 0.453 s against the case's 0.859)."""
    cfg = evapsph.load_config(case)
    (tmp_path / "config.toml").write_text(to_toml(cfg))
    back = evapsph.load_config(tmp_path / "config.toml")
    library = {k: v for k, v in cfg.sources.items() if v not in ("typed", "default")}
    assert library and {k: back.sources.get(k) for k in library} == library
    assert back.model_dump() == cfg.model_dump()
    a, b = cfg.property_tables, back.property_tables
    assert (a is None) == (b is None)
    if a is not None:
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    for x, y in zip(cfg.saturation_curve or (), back.saturation_curve or ()):
        assert (x is None and y is None) or np.array_equal(x, y)
    # a typed value that differs from the library's stays typed
    typed = evapsph.load_config(tmp_path / "config.toml", ["liquid.cp=2000.0"])
    assert typed.sources[("liquid", "cp")] == "typed"


def test_a_variable_property_run_resumes_bit_for_bit_from_its_written_config(tmp_path):
    """--resume builds its Simulation from the run's config.toml: for the heptane sphere
    (variable properties, the library's h_v(T), sigma(T)) that config, read back, continues a
    checkpoint exactly as the uninterrupted run does."""
    from evapsph.engine.solver import Simulation

    cfg = evapsph.load_config("examples/heptane-sphere.toml")
    sim = Simulation(cfg)
    for _ in range(10):
        sim.step()
    snap = sim.snapshot()
    for _ in range(10):
        sim.step()
    (tmp_path / "config.toml").write_text(to_toml(cfg))
    fresh = Simulation(evapsph.load_config(tmp_path / "config.toml"))
    fresh.restore(snap)
    for _ in range(10):
        fresh.step()
    assert sim.state.T.max() > 300.0
    for k, v in sim.state.as_dict().items():
        assert np.array_equal(getattr(fresh.state, k), v), k
