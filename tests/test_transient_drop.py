"""The 1D transient reference (analysis/transient_drop.py): its own checks against the
quasi-steady laws, the transient Stefan diffusion, grid convergence and its budgets, and
its place in the product (``evapsph reference``, ``evapsph.reference``, d2.png)."""
import math
import subprocess
import sys

import numpy as np
import pytest

import evapsph
from evapsph.physics.saturation import Saturation
from evapsph.theory import solutions as th
from evapsph.analysis.transient_drop import DropProblem, NotRepresentable, TransientDrop, problem_from_config
from evapsph.config import ConfigError, load_config

# water-like, Clausius-Clapeyron of the paper's Table 1: Y_s(353 K) = 0.3544
SAT = Saturation(2.3e6, 0.018, 0.029, 373.0, 1.0, 0.95).law  # the paper's water, Clausius-Clapeyron


def _problem(n, **kw):
    base = dict(n=n, R0=3e-4, R_inf=3e-3, rho_l=1000.0, cp_l=4180.0, k_l=0.6, rho_g=1.2, cp_g=1000.0, k_g=0.046,
                D=2e-5, T_l0=353.0, T_inf=373.0, Y_inf=0.0, h_v=2.3e6, saturation=SAT)
    base.update(kw)
    return DropProblem(**base)


@pytest.mark.parametrize("n", [1, 2])
def test_the_frozen_drop_reaches_the_quasi_steady_rate_of_its_far_field(n):
    """Interface held, T fixed: after many diffusion times R_inf^2/D the rate is the exact
    steady one with Stefan flow, 2 pi rho D ln(1+B)/ln(R_inf/R) (cylinder) or
    4 pi rho D ln(1+B)/(1/R - 1/R_inf) (sphere); measured within 2e-5 at 40/120 cells."""
    p = _problem(n, R_inf=1.2e-3, frozen=True, heat_transfer=False)
    t_diff = p.R_inf ** 2 / p.D
    h = TransientDrop(p).run(8 * t_diff, [8 * t_diff])
    Y_s = p.Y_s(p.T_l0)
    exact = (th.rate_2d(p.R0, p.R_inf, p.rho_g, p.D, Y_s) if n == 1
             else th.rate_sphere(p.R0, p.R_inf, p.rho_g, p.D, Y_s))
    err = h["evaporation_rate"][-1] / exact - 1
    assert abs(err) < 2e-4, err


@pytest.mark.parametrize("n", [1, 2])
def test_a_slowly_receding_drop_follows_the_quasi_steady_law_of_its_far_field(n):
    """Moving interface, isothermal, gas 1e4 x lighter (the diffusion time R_inf^2/D 1 % of
    the life): R(t) follows the quasi-steady law in R_inf (the D^2 law's sphere, and the 2D
    law) to d^2/d0^2 = 0.1, within 0.3 % of d0^2 (the start's transient, about
    R0^2/D, is what separates them)."""
    p = _problem(n, rho_g=0.1, rho_l=1000.0, heat_transfer=False)
    Y_s = p.Y_s(p.T_l0)
    life = (th.lifetime_2d(p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s) if n == 1
            else th.lifetime_sphere(p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s))
    times = np.linspace(0, life, 41)
    h = TransientDrop(p).run(life, times)
    R = (th.radius_2d(h["t"], p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s) if n == 1
         else th.radius_sphere(h["t"], p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s))
    d2_ref, d2_qs = h["d2"] / h["d2"][0], (R / p.R0) ** 2
    alive = d2_qs > 0.1
    assert alive.sum() > 20
    err = np.abs(d2_ref - d2_qs)[alive].max()
    assert err < 3e-3, err
    # and it is transient: early on the reference evaporates faster than quasi-steady
    assert d2_ref[1] < d2_qs[1]


def test_the_d2_law_holds_where_diffusion_is_fast_against_the_life():
    """The D^2 law in its far field: a sphere with rho_l/rho_g = 1e6 in R_inf = 100 R0 (the
    diffusion time R_inf^2/D 1 % of the life, the start's transient R0/sqrt(pi D t) below
    1e-3 over most of it) reaches d^2/d0^2 = 0.05 when the quasi-steady sphere does,
    rho_l (G(R0) - G(R)) / (rho_g D ln(1+B)) with G = R^2 (1/2 - R/(3 R_inf)), within 0.2 %.
    (In a far field of 1000 R0 with rho_l/rho_g = 1e4 it comes 0.56 % early: there the outer
    field never settles, the transient R/sqrt(pi D t) term of an unbounded sphere.)"""
    p = _problem(2, R_inf=3e-2, rho_g=1e-3, heat_transfer=False)
    Y_s = p.Y_s(p.T_l0)
    life = th.lifetime_sphere(p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s)
    h = TransientDrop(p, 40, 160, stretch=8.0).run(2 * life, d2_stop=0.05)
    R = math.sqrt(0.05) * p.R0

    def G(r):
        return r * r * (0.5 - r / (3 * p.R_inf))
    t_qs = p.rho_l * (G(p.R0) - G(R)) / (p.rho_g * p.D * math.log1p(th.spalding(Y_s)))
    assert h["t"][-1] == pytest.approx(t_qs, rel=2e-3), (h["t"][-1], t_qs)
    # and the D^2 law itself, R_inf -> inf, is 1 % longer here: the far field's R0/R_inf
    assert th.d2_law_lifetime(2 * p.R0, p.rho_l, p.rho_g, p.D, Y_s) / life - 1 == pytest.approx(
        (1 / 3) / (0.5 - 1 / 300) * 1e-2, rel=1e-2)


def test_early_flux_is_the_transient_stefan_diffusion_of_a_flat_interface():
    """A frozen isothermal cylinder whose diffusion length sqrt(D t) is below 1e-3 R: the
    flux is rho_g phi sqrt(D/t) (docs/theory.md, with sqrt(pi) phi e^phi^2 erfc(-phi) = B),
    within 0.5 % (curvature adds about sqrt(pi D t)/(2 R))."""
    p = _problem(1, R0=1e-2, R_inf=2e-2, frozen=True, heat_transfer=False)
    times = np.array([2.5e-5, 5e-5, 1e-4]) * 1e-2  # sqrt(D t) = 2.2e-7 .. 4.5e-7 m
    h = TransientDrop(p, 10, 400, stretch=9.0).run(times[-1], times)
    Y_s = p.Y_s(p.T_l0)
    exact = th.stefan_transient_flux(h["t"], p.rho_g, p.D, Y_s)
    err = np.abs(h["mass_flux"] / exact - 1)
    assert err.max() < 5e-3, err


@pytest.mark.parametrize("n", [1, 2])
def test_the_reference_converges_at_second_order(n):
    """The paper's water drop with heat transfer to 0.05 s at 10/30, 20/60 and 40/120 cells:
    d^2 and the surface temperature converge at second order or better (the observed order
    from the three grids above 1.8; measured at 0.05 s 2.1 for d^2, 2.6-2.8 for T_s, which is
    not yet asymptotic on the coarsest grid; at 0.3 s with a fourth grid 1.96-2.0 and 2.0)."""
    p = _problem(n)
    vals = []
    for N in (1, 2, 4):
        h = TransientDrop(p, 10 * N, 30 * N).run(0.05, [0.05], rtol=1e-10)
        vals.append((h["d2"][-1] / (4 * p.R0 ** 2), h["interface_T_mean"][-1]))
    vals = np.array(vals)
    for k in range(2):
        e1, e2 = vals[0, k] - vals[1, k], vals[1, k] - vals[2, k]
        order = math.log2(abs(e1 / e2))
        assert order > 1.8, (k, order, vals[:, k])


@pytest.mark.parametrize("case", ["single-evaporation", "single-evaporation-axisymmetric",
                                  "examples/heptane-sphere.toml"])
def test_mass_vapour_and_energy_are_conserved_to_round_off(case):
    """The unknowns are what the model conserves and the fluxes telescope: the liquid mass
    plus what evaporated, the vapour in the gas plus what left through R_inf, and the
    enthalpy with the latent sink, the radiation absorbed and what left, each to 1e-10 over
    0.5 s (the heptane sphere: variable properties, the library's h_v(T), emissivity 0.93)."""
    h = evapsph.reference(case, end_time=0.5)
    for col in ("mass_error", "vapour_error", "energy_error"):
        assert h[col].max() < 1e-10, (col, h[col].max())
    assert h["d2"][-1] < h["d2"][0]


def test_radiation_heats_a_drop_that_neither_evaporates_nor_conducts_to_its_gas_as_a_lumped_body():
    """[liquid] emissivity in the reference: a sphere in a gas that does not conduct (k_g =
    1e-9), no mass transfer, a well-conducting liquid (k_l = 1000: its internal spread
    q R / k_l ~ 1e-2 K), absorbing eps sigma (T_inf^4 - T_s^4) from surroundings at 1000 K:
    its mean temperature follows the lumped body rho c R/3 dT/dt = eps sigma (T_inf^4 - T^4)
    within 0.02 K over a 60 K rise."""
    from scipy.integrate import solve_ivp

    from evapsph.physics.radiation import SIGMA_SB
    p = _problem(2, T_inf=1000.0, T_l0=300.0, k_l=1000.0, k_g=1e-9, mass_transfer=False, emissivity=0.9)
    h = TransientDrop(p, 16, 32).run(0.5, np.linspace(0.0, 0.5, 11))
    lumped = solve_ivp(lambda t, T: 3.0 * 0.9 * SIGMA_SB * (1000.0 ** 4 - T ** 4) / (p.rho_l * p.cp_l * p.R0),
                       (0.0, 0.5), [300.0], t_eval=h["t"], rtol=1e-10, atol=1e-10).y[0]
    assert h["liquid_T_mean"][-1] - 300.0 > 50.0
    assert np.abs(h["liquid_T_mean"] - lumped).max() < 0.02, np.abs(h["liquid_T_mean"] - lumped).max()


def test_a_frozen_sphere_settles_at_the_wet_bulb_of_its_temperature_dependent_latent_heat():
    """The library's h_v(T) in the reference (the SPH model's table, physics.saturation):
    a frozen sphere whose latent heat falls linearly, 2.5e6 - 4000 (T - 300) J/kg, settles
    where ln(1 + c_p (T_inf - T_s)/h_v(T_s)) = ln(1 + B(T_s)) / Le (the quasi-steady
    shell, the same geometric factor in heat and mass), within 0.005 K after 80 of its
    slowest times (measured: 2e-4 K); with the problem's constant h_v = 2.3e6 it sits 0.9 K
    higher."""
    from evapsph.physics.saturation import make_table

    T = 1.0 / np.linspace(1.0 / 250.0, 1.0 / 450.0, 201)  # the library's grid: uniform in 1/T
    table = make_table(1.0 / T, 2.5e6 - 4000.0 * (T - 300.0))
    p = _problem(2, R_inf=1.2e-3, frozen=True, latent_table=table, k_l=6.0)
    t_end = 80 * max(p.R_inf ** 2 / p.D, p.R0 ** 2 * p.rho_l * p.cp_l / p.k_l)
    h = TransientDrop(p).run(t_end, [t_end])
    Le = p.k_g / (p.rho_g * p.cp_g * p.D)
    T_s, _ = th.wet_bulb(p.T_inf, p.cp_g, p.latent_heat(h["interface_T_mean"][-1]), Le, p.Y_s)
    # the table's value inside, held at its ends outside (as the SPH model reads it)
    assert p.latent_heat(300.0) == pytest.approx(2.5e6, rel=1e-5)
    assert p.latent_heat(500.0) == pytest.approx(2.5e6 - 4000 * 150) and p.latent_heat(200.0) == pytest.approx(2.7e6)
    assert abs(h["interface_T_mean"][-1] - T_s) < 0.005, (h["interface_T_mean"][-1], T_s)
    T_const, _ = th.wet_bulb(p.T_inf, p.cp_g, p.h_v, Le, p.Y_s)
    assert T_const - T_s > 0.5


def test_the_paper_drop_as_a_sphere_heats_toward_its_wet_bulb():
    """The sphere's reference at 3 s (the paper's 3 s, particles to 10 R: SPH d^2/d0^2 0.87251,
    liquid 312.75-312.77 K): the liquid within 0.5 K of the wet bulb 312.6 K's
    neighbourhood, d^2/d0^2 between the quasi-steady sphere's at the extreme surface
    temperatures."""
    cfg = load_config("single-evaporation-axisymmetric")
    h = evapsph.reference(cfg, end_time=3.0)
    assert h["t"][-1] == pytest.approx(3.0)
    assert abs(h["liquid_T_mean"][-1] - 312.6) < 0.5
    assert 0.86 < h["d2"][-1] / h["d2"][0] < 0.88


@pytest.mark.parametrize("case", ["single-evaporation", "single-evaporation-axisymmetric",
                                  "single-evaporation-axisymmetric-matched", "frozen-evaporation-axisymmetric"])
def test_every_single_drop_case_of_the_package_has_its_reference(case):
    """Planar and axisymmetric, with and without heat transfer, moving and frozen: each
    built-in single-drop case's reference over 20 ms loses liquid, keeps its budgets, and
    holds the interface where the case is frozen."""
    cfg = load_config(case)
    h = evapsph.reference(cfg, end_time=0.02)
    assert h["t"][-1] == pytest.approx(0.02)
    assert h["d2"][-1] < h["d2"][0] and h["evaporation_rate"][-1] > 0
    assert max(h["mass_error"].max(), h["vapour_error"].max(), h["energy_error"].max()) < 1e-10
    if not cfg.evaporation.heat_transfer:
        assert np.all(h["interface_T_mean"] == cfg.liquid.T0)
    else:
        assert h["liquid_T_mean"][-1] < cfg.liquid.T0


def test_cases_it_cannot_represent_are_refused_in_one_line():
    for case, needle in (("interacting-evaporation", "2 drops"), ("square-droplet", "no evaporation")):
        with pytest.raises(NotRepresentable, match=needle):
            problem_from_config(load_config(case))
        with pytest.raises(ConfigError, match=needle):
            evapsph.reference(case)
    sq = load_config("single-evaporation", ["droplets.0.x=1.0e-3"])
    with pytest.raises(NotRepresentable, match="far_field_radius"):
        problem_from_config(sq)
    r = subprocess.run([sys.executable, "-m", "evapsph", "reference", "interacting-evaporation"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "2 drops" in r.stderr


def test_the_command_writes_the_history_for_a_case_and_a_user_file(tmp_path):
    out = tmp_path / "ref.csv"
    r = subprocess.run([sys.executable, "-m", "evapsph", "reference", "frozen-evaporation-axisymmetric",
                        "--out", str(out), "--end-time", "0.02"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    h = evapsph.io.output.read_history(out)
    assert h["t"][-1] == pytest.approx(0.02) and h["evaporation_rate"][-1] > 0
    # the frozen mode: the interface is held, the mass is measured as the SPH model does
    assert h["d2"][-1] < h["d2"][0]
    user = tmp_path / "drop.toml"
    user.write_text(open("examples/ethanol-drop.toml").read())
    r = subprocess.run([sys.executable, "-m", "evapsph", "reference", str(user), "--out", str(tmp_path / "u.csv"),
                        "--end-time", "0.01"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "d^2/d0^2" in r.stdout


def test_a_run_draws_its_reference_beside_the_sph_curves(tmp_path):
    """A short SPH run of a single drop writes reference.csv at its history times, and the
    SPH d^2 lies near it (the frozen sphere at dx = 0.06 mm over 20 ms: within 1e-3 of d0^2)."""
    data = evapsph.run("frozen-evaporation-axisymmetric", tmp_path / "run",
                       overrides=["domain.dx=6e-5", "run.output_interval=0.01", "output.vtk=false"], end_time=0.02)
    assert (data.path / "figures" / "d2.png").exists()
    ref = evapsph.io.output.read_history(data.path / "reference.csv")
    np.testing.assert_allclose(ref["t"], data.history["t"])
    sph = data.history["d2"] / data.history["d2"][0]
    assert np.abs(sph - ref["d2"] / ref["d2"][0]).max() < 1e-3
