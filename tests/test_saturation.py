"""The saturation laws (physics/saturation.py): Clausius-Clapeyron (the default, unchanged)
and Antoine's, with its coefficients in the units they were fitted in."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.physics.phases import LIQUID
from evapsph.physics.saturation import Saturation

#: n-heptane, log10(p / bar) = A - B / (T + C), T in K (NIST WebBook, 299-372 K)
HEPTANE = {"antoine_A": 4.02832, "antoine_B": 1268.636, "antoine_C": -56.199}
#: water, log10(p / mmHg) = A - B / (C + T), T in C (1-100 C)
WATER = {"antoine_A": 8.07131, "antoine_B": 1730.63, "antoine_C": 233.426, "antoine_pressure": '"mmHg"',
         "antoine_temperature": '"C"'}


def _cfg(coeffs, sets=()):
    return evapsph.load_config("single-evaporation", ['liquid.saturation="antoine"'] +
                               [f"liquid.{k}={v}" for k, v in coeffs.items()] + list(sets))


def _Y(X, M_v, M_a=0.029):
    return X * M_v / (X * M_v + (1.0 - X) * M_a)


@pytest.mark.parametrize("T", [300.0, 330.0, 360.0])
def test_antoine_is_its_definition(T):
    cfg = _cfg(HEPTANE, ["liquid.molar_mass=0.1002", "gas.pressure=2e5"])
    p_sat = 1e5 * 10.0 ** (4.02832 - 1268.636 / (T - 56.199))
    assert Saturation.from_config(cfg)(T) == pytest.approx(_Y(p_sat / 2e5, 0.1002), rel=1e-12)


def test_antoine_in_mmhg_and_celsius_boils_water_at_one_atmosphere():
    sat = Saturation.from_config(_cfg(WATER, ["evaporation.saturation_cap=0.999999"]))
    assert sat(373.15) == pytest.approx(1.0, abs=2e-3)  # X_s = p_sat(100 C) / 1 atm = 760.1 / 760
    T = 353.0
    p_sat = 101325.0 / 760.0 * 10.0 ** (8.07131 - 1730.63 / (233.426 + T - 273.15))
    assert sat(T) == pytest.approx(_Y(p_sat / 101325.0, 0.018), rel=1e-12)
    # and beside the default Clausius-Clapeyron fit through 373 K with h_v = 2.3e6 J/kg
    assert sat(T) == pytest.approx(Saturation.from_config(evapsph.load_config("single-evaporation"))(T), rel=0.05)


def test_the_natural_log_form_is_the_same_law():
    ln = {k: (v * math.log(10.0) if k in ("antoine_A", "antoine_B") else v) for k, v in HEPTANE.items()}
    a = Saturation.from_config(_cfg(HEPTANE))(np.array([310.0, 340.0]))
    b = Saturation.from_config(_cfg(ln, ['liquid.antoine_log="ln"']))(np.array([310.0, 340.0]))
    assert np.allclose(a, b, rtol=1e-12)


def test_the_particles_take_the_law_of_their_case():
    cfg = _cfg(HEPTANE, ["liquid.molar_mass=0.1002", "liquid.T0=330", "domain.dx=8e-5"])
    sim = evapsph.Simulation(cfg)
    Y = sim.state.Y[sim.state.phase == LIQUID]
    assert np.all(Y == Saturation.from_config(cfg)(330.0)) and 0.3 < Y[0] < 0.9


def test_the_default_law_is_unchanged():
    assert Saturation.from_config(evapsph.load_config("single-evaporation"))(353.0) == pytest.approx(0.35443, abs=5e-6)


@pytest.mark.parametrize("sets, message", [
    (['liquid.saturation="antoine"'], 'saturation = "antoine" needs antoine_A, antoine_B'),
    (['liquid.saturation="antoine"', "liquid.antoine_A=4", "liquid.antoine_B=-3"], "antoine_B: input should be greater"),
    (['liquid.saturation="magnus"'], "saturation: input should be 'clausius-clapeyron', 'antoine' or 'library'"),
    (['liquid.antoine_pressure="psi"'], "antoine_pressure: input should be"),
])
def test_a_bad_law_is_a_one_line_error(sets, message):
    with pytest.raises(evapsph.ConfigError, match=message) as err:
        evapsph.load_config("single-evaporation", sets)
    assert "\n" not in str(err.value)


def test_the_librarys_latent_heat_is_read_inside_its_table_and_held_beyond_it():
    """h_v(T) of the library's law (physics.saturation.latent_heat, the SPH model's and the 1D
    reference's reading): n-heptane's CoolProp curve at 300 and 400 K, and held at the
    table's ends past the critical point (540.2 K) and below the triple point, where a
    linear extrapolation of the last interval would turn negative at 548 K."""
    from evapsph.config import load_config
    from evapsph.fluids import library
    from evapsph.physics.saturation import latent_heat, tabulated

    cfg = load_config("examples/heptane-sphere.toml")
    table = Saturation.from_config(cfg).latent_table
    assert table.size > 100
    for T in (300.0, 400.0):
        assert latent_heat(T, table) == tabulated(1.0 / T, table)
        assert latent_heat(T, table) == pytest.approx(library.latent_heat(library.canonical_name("n-heptane"), T), rel=1e-3)
    T_c, T_t = cfg.saturation_curve[0][-1], cfg.saturation_curve[0][0]
    assert latent_heat(800.0, table) == latent_heat(T_c, table) > 0.0
    assert tabulated(1.0 / 800.0, table) < 0.0  # what the unheld reading gave
    assert latent_heat(100.0, table) == latent_heat(T_t, table)
