"""numerics.sound_speed_* = "auto" (the default): Mach 0.1 at the case's own speeds and the
gas's measured stiffness margin over 2 p_r; the built-in cases keep the numbers they give."""
import math
from pathlib import Path

import pytest

import evapsph
from evapsph.engine import clock
from evapsph.theory.sound_speeds import STIFFNESS_MARGIN, sound_speeds
from evapsph.verification.evaporation import STRONG_DROP

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
AUTO = ['numerics.sound_speed_liquid="auto"', 'numerics.sound_speed_gas="auto"']

#: the sound speeds every built-in case ran with before "auto" (planar 5 / 20, spheres 5 / 30)
#: the fuel cases (fluids by name, issue 30) leave theirs to "auto"
AUTO_CASES = {"heptane-drop-pressurised"}
GIVEN = {name: (5.0, 30.0 if "axisymmetric" in name else 20.0) for name in evapsph.builtin_cases()
         if name not in AUTO_CASES}
GIVEN["frozen-evaporation-axisymmetric"] = (5.0, 20.0)  # nothing moves in the frozen mode
GIVEN["thermocapillary-layers"] = (50.0, 50.0)  # its return flows' pressure (the case's comment)

#: the new user's strong-evaporation drop (verification.evaporation.STRONG_DROP: planar,
#: isothermal, Y_s = 2/3, D = 2e-3 m^2/s), its sound speeds left to the case
STRONG = [s for s in STRONG_DROP if "sound_speed" not in s]


def test_the_built_in_cases_run_with_the_speeds_they_always_had():
    for name, (c_l, c_g) in GIVEN.items():
        s = sound_speeds(evapsph.load_config(name))
        assert (s.liquid, s.gas, s.why_liquid, s.why_gas) == (c_l, c_g, "given", "given"), name
        assert (s.p_ref, s.why_p_ref) == (150.0, "given"), name


@pytest.mark.parametrize("geometry, margin", [("planar", 1.6), ("axisymmetric", 3.6)])
def test_auto_background_pressure_is_the_largest_the_gas_stiffness_allows(geometry, margin):
    """p_r = rho_g c_g^2 / (2 x margin): at the paper's 20 m/s (planar) and 30 m/s (spheres) in
    air of 1.2 kg/m^3 exactly its 150 Pa; at the strong drop's 80 m/s in a gas of 1 kg/m^3 2000 Pa."""
    c = 20.0 if geometry == "planar" else 30.0
    case = "single-evaporation" + ("-axisymmetric" if geometry == "axisymmetric" else "")
    cfg = evapsph.load_config(case, [f"numerics.sound_speed_gas={c}", 'numerics.p_ref="auto"'])
    s = sound_speeds(cfg)
    assert s.p_ref == pytest.approx(cfg.gas.rho * c * c / (2 * margin), rel=1e-15)
    assert s.p_ref == pytest.approx(150.0, rel=1e-12) and s.why_p_ref == f"rho_g c_g^2 / (2 x {margin:g})"
    strong = sound_speeds(evapsph.load_config("single-evaporation", [*STRONG_DROP, 'numerics.p_ref="auto"']))
    assert (strong.gas, strong.p_ref) == (80.0, 2000.0)


def test_a_typed_background_pressure_raises_an_auto_sound_speed_in_both_phases():
    """p_r = 20 kPa with rho_l = 10: the gas (1.2 kg/m^3) needs c_g >= 231 m/s (240), and the
    liquid, five times the gas's stiffness, rho_l c_l^2 >= 5 rho_g c_g^2: c_l >= 186 m/s, above
    its capillary speed's 4.9 m/s x 10. With the gas's speed typed low (5 m/s) the liquid's
    own margin over p_r binds: rho_l c_l^2 >= 1.6 x 2 p_r, c_l >= 80 m/s."""
    cfg = evapsph.load_config("single-evaporation", ["liquid.rho=10", "numerics.p_ref=2e4"] + AUTO)
    s = sound_speeds(cfg)
    assert (s.liquid, s.gas, s.p_ref, s.why_p_ref) == (190.0, 240.0, 2e4, "given")
    assert "rho_l c_l^2 >= 5 rho_g c_g^2 = 3.456e+05 Pa" in s.why_liquid
    low = sound_speeds(evapsph.load_config("single-evaporation", ["liquid.rho=10", "numerics.p_ref=2e4",
                                                                  'numerics.sound_speed_liquid="auto"',
                                                                  "numerics.sound_speed_gas=5"]))
    assert (low.liquid, low.gas) == (80.0, 5.0) and "rho_l c_l^2 >= 1.6 x 2 p_r = 6.4e+04 Pa" in low.why_liquid


def test_the_liquid_is_kept_five_times_stiffer_than_the_gas():
    """The 1 MPa heptane sphere (rho_l/rho_g = 150, c_g = 27 m/s): its capillary speed's
    2.9 m/s made the liquid 1.7 x as stiff as the gas (it stopped at 1.0 s); "auto" gives
    5.0 m/s, 5 rho_g c_g^2. The paper's drop keeps its 5 m/s (52 x)."""
    s = sound_speeds(evapsph.load_config(str(EXAMPLES / "heptane-sphere.toml")))
    assert (s.liquid, s.gas) == (5.0, 27.0) and "rho_l c_l^2 >= 5 rho_g c_g^2" in s.why_liquid
    cfg = evapsph.load_config(str(EXAMPLES / "heptane-sphere.toml"))
    assert cfg.liquid.rho * s.liquid ** 2 >= 5 * cfg.gas.rho * s.gas ** 2
    paper = sound_speeds(evapsph.load_config("single-evaporation", AUTO))
    assert paper.liquid == 5.0 and "capillary speed" in paper.why_liquid


def test_the_background_pressure_is_a_number_or_auto():
    with pytest.raises(evapsph.ConfigError, match='p_ref: input should be a number or "auto"'):
        evapsph.load_config("static-droplet", ["numerics.p_ref='high'"])
    with pytest.raises(evapsph.ConfigError, match="p_ref: input should be greater than or equal to 0"):
        evapsph.load_config("static-droplet", ["numerics.p_ref=-1"])


def test_auto_gives_the_paper_drop_the_papers_speeds():
    """u_c = sqrt(sigma / (rho_l R)) = 0.49 m/s and K u_s = 2.0 m/s at K = 100: 5 and 20 m/s."""
    s = sound_speeds(evapsph.load_config("single-evaporation", AUTO))
    assert (s.liquid, s.gas) == (5.0, 20.0)
    assert "capillary speed 0.493 m/s" in s.why_liquid and "Stefan outflow x K = 100" in s.why_gas


@pytest.mark.parametrize("case, sets", [
    ("single-evaporation", STRONG),
    ("single-evaporation", ["gas.D=2e-4", "evaporation.acceleration=1"]),
    ("single-evaporation-axisymmetric", ["gas.rho=17.5", "liquid.rho=626.7", "evaporation.acceleration=1"]),
    ("oscillating-droplet", ["droplets.0.amplitude=2.0"]),
    ("static-droplet-axisymmetric", ["numerics.p_ref=2000"]),
])
def test_auto_keeps_every_mach_number_at_most_0_1_and_the_gas_stiff(case, sets):
    cfg = evapsph.load_config(case, sets + AUTO)
    s = sound_speeds(cfg)
    liq, R = cfg.liquid, min(d.equivalent_radius for d in cfg.droplets)
    u_c = math.sqrt(liq.sigma / (liq.rho * R))
    u_0 = max(math.hypot(*d.velocity) + d.amplitude for d in cfg.droplets)
    assert max(u_c, u_0) / s.liquid <= 0.1 and max(u_c, u_0) / s.gas <= 0.1
    a = clock.assess(cfg)
    assert a is None or a.stefan_mach <= 0.1
    margin = STIFFNESS_MARGIN[cfg.domain.geometry]
    assert cfg.gas.rho * s.gas**2 >= margin * 2 * s.p_ref * (1 - 1e-12)
    assert cfg.liquid.rho * s.liquid**2 >= margin * 2 * s.p_ref * (1 - 1e-12)
    # not more than the rounding to two digits above what the largest bound asks (with p_r
    # "auto" the stiffness bound follows c_g, so it asks nothing of it)
    stiff = 0.0 if cfg.numerics.p_ref == "auto" else math.sqrt(margin * 2 * s.p_ref / cfg.gas.rho)
    need = max(10 * max(u_c, u_0), 10 * (a.K * a.stefan_mach * s.gas if a else 0.0), stiff)
    assert s.gas <= need * 1.1 + 1e-9


def test_the_strong_drop_gets_the_speeds_a_user_had_to_guess():
    """The Stefan outflow D ln(1+B) / (R ln(R_inf/R)) = 7.9 m/s of the strong drop sets c_g
    = 80 m/s, the 80 m/s that a user had chosen by hand; the liquid's capillary speed
    sqrt(sigma / (rho_l R)) = 6.03 m/s sets c_l = 61 m/s."""
    s = sound_speeds(evapsph.load_config("single-evaporation", STRONG + AUTO))
    u_s = 2e-3 * math.log(3.0) / (2e-4 * math.log(4.0))
    assert s.gas == math.ceil(u_s / 0.1 - 1e-9) == 80.0
    assert s.liquid == 61.0 and "Stefan outflow 7.9" in s.why_gas


def test_a_run_says_its_sound_speeds_in_run_log(tmp_path):
    evapsph.run("static-droplet", tmp_path / "r", overrides=["domain.dx=8e-5", "output.figures=false",
                                                           'numerics.sound_speed_gas="auto"'], max_steps=2)
    line = (tmp_path / "r" / "run.log").read_text()
    assert ("sound speeds: liquid 5 m/s (given), gas 20 m/s (rho_g c_g^2 >= 1.6 x 2 p_r = 480 Pa); "
            "background pressure 150 Pa (given)") in line


@pytest.mark.parametrize("value, message", [
    ("'fast'", 'sound_speed_gas: input should be a number or "auto"'),
    ("0.001", "sound_speed_gas: input should be greater than or equal to 0.01"),
])
def test_a_sound_speed_is_a_number_or_auto(value, message):
    with pytest.raises(evapsph.ConfigError, match=message):
        evapsph.load_config("static-droplet", [f"numerics.sound_speed_gas={value}"])


def test_a_drop_colder_than_its_wet_bulb_gets_the_sound_speed_of_its_wet_bulb_outflow():
    """The paper's drop started at 300 K in air at 500 K heats toward its wet bulb: the gas's
    auto speed carries the outflow there, K u_s(Y_s(T_wb)) = 0.62 m/s, 5.5 x the cold start's;
    the paper's 353 K drop in air at 373 K cools, and its outflow is the start's."""
    from evapsph.theory import solutions as th
    from evapsph.theory.outflow import stefan_outflow
    from evapsph.physics.saturation import Saturation

    warm = stefan_outflow(evapsph.load_config("single-evaporation"))
    assert warm.u_top == warm.u_s
    cfg = evapsph.load_config("single-evaporation", ["liquid.T0=300.0", "gas.T0=500.0", 'numerics.p_ref="auto"'] + AUTO)
    out = stefan_outflow(cfg)
    gas, liq = cfg.gas, cfg.liquid
    T_wb, Y_wb = th.wet_bulb(gas.T0, gas.cp, liq.latent_heat, gas.k / (gas.rho * gas.cp * gas.D),
                             Saturation.from_config(cfg), gas.Y0)
    assert 300.0 < T_wb < 353.0 and Y_wb > out.Y_s
    assert out.u_top == pytest.approx(out.u_s * math.log1p(Y_wb / (1 - Y_wb)) / math.log1p(out.Y_s / (1 - out.Y_s)),
                                      rel=1e-12)
    s = sound_speeds(cfg)
    assert "Stefan outflow at the wet bulb x K = 100" in s.why_gas
    assert s.gas == math.ceil(100 * out.u_top / 0.1 * 10 - 1e-9) / 10 == 6.2  # two digits, rounded up
