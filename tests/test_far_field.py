"""The matched far field (`[domain] matched_radius`, physics/far_field.py): the outer
solution against its own balance equations, the closure's config errors, and the frozen
sphere whose particles end at 4 R against the exact rate for its far field at 10 R and
against the particle far field."""
import math

import numpy as np
import pytest

from evapsph import ConfigError, Simulation, load_config
from evapsph.physics.far_field import outer_at, resistance
from evapsph.analysis.diagnostics import history_row
from evapsph.physics.phases import BOUNDARY, LIQUID

RHO, D, K_G, CP = 1.2, 2e-5, 0.046, 1000.0


def _profiles(r, R_inf, sphere, Q, H_c, R_c, Y_inf=0.02, T_inf=373.0):
    g_c = resistance(R_c, R_inf, sphere)
    out = np.array([outer_at(resistance(x, R_inf, sphere), g_c, Q, H_c, RHO, D, K_G, Q * CP / K_G, Y_inf, T_inf)
                    for x in r])
    return out[:, 0], out[:, 1]


@pytest.mark.parametrize("sphere,Q,H_c", [(True, 4e-8, -2e-4), (True, 0.0, -2e-4), (True, -1e-8, 3e-5),
                                           (False, 3e-5, -0.2), (False, 0.0, 0.1)])
def test_the_outer_solution_carries_its_vapour_and_heat_unchanged_out_to_the_far_field(sphere, Q, H_c):
    """At every radius between R_c and R_inf the outer solution carries the vapour flow Q
    (convected Q Y plus diffused -rho D A dY/dr) and the energy flow Q c_p (T - T_inf) -
    A k dT/dr = const, conducts H_c out through R_c, and meets Y_inf and T_inf at R_inf:
    checked by central differences, each to 1e-6 of its scale."""
    R_c, R_inf = 1.2e-3, 3e-3
    r = np.linspace(R_c, R_inf, 4001)
    Y, T = _profiles(r, R_inf, sphere, Q, H_c, R_c)
    A = 4 * math.pi * r**2 if sphere else 2 * math.pi * r
    dY, dT = np.gradient(Y, r), np.gradient(T, r)
    vapour = Q * Y - RHO * D * A * dY
    energy = Q * CP * (T - 373.0) - A * K_G * dT
    inner = slice(2, -2)
    flow_scale = max(abs(Q), 1e-9 if sphere else 1e-6)
    assert np.abs(vapour[inner] - Q).max() < 1e-6 * flow_scale
    assert np.abs(energy[inner] - energy[inner].mean()).max() < 1e-6 * abs(H_c)
    h = 1e-6 * R_c
    _, Tc = _profiles(np.array([R_c - h, R_c + h]), R_inf, sphere, Q, H_c, R_c)
    assert -A[0] * K_G * (Tc[1] - Tc[0]) / (2 * h) == pytest.approx(H_c, rel=1e-6)
    assert Y[-1] == pytest.approx(0.02, abs=1e-15) and T[-1] == pytest.approx(373.0, abs=1e-12)


@pytest.mark.parametrize("overrides,needle", [
    (["domain.matched_radius=1.2e-3", "domain.far_field_radius=0"], "[domain] matched_radius needs [domain] far_field"),
    (["domain.matched_radius=3e-3"], "[domain] matched_radius = 0.003 m must lie inside far_field_radius"),
    (["domain.matched_radius=5e-4"], "[domain] matched_radius = 0.0005 m is too close to the drop"),
    (["domain.matched_radius=1.2e-3", "domain.width=1e-3"], "[domain] matched_radius = 0.0012 m about (0, 0.003) m "
                                                            "leaves the"),
    (["domain.matched_radius=-1e-3"], "[domain] matched_radius"),
])
def test_bad_matched_far_field_input_is_one_line_naming_the_key(overrides, needle):
    with pytest.raises(ConfigError) as err:
        load_config("single-evaporation-axisymmetric", overrides)
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_the_matched_far_field_takes_one_drop():
    with pytest.raises(ConfigError) as err:
        load_config("interacting-evaporation-axisymmetric", ["domain.far_field_radius=2e-3",
                                                             "domain.matched_radius=1.5e-3"])
    assert "assumes one drop's radially symmetric far field" in str(err.value)


def test_the_particles_end_at_the_matched_radius_and_its_walls_start_at_the_far_fields_state():
    cfg = load_config("single-evaporation-axisymmetric", ["domain.dx=1e-4", "domain.matched_radius=1.2e-3",
                                                          "domain.width=1.2e-3"])
    sim = Simulation(cfg)
    s = sim.state
    d = np.hypot(s.x[:, 0], s.x[:, 1] - cfg.droplets[0].y)
    walls = s.phase == BOUNDARY
    assert d[~walls].max() < 1.2e-3 <= d[walls].min()
    assert np.all(s.T[walls] == 373.0) and np.all(s.Y[walls] == 0.0)


def test_the_frozen_sphere_with_its_particles_ending_at_4R_evaporates_at_the_exact_rate_for_10R():
    """The frozen sphere (T held at 353 K) in a far field at R_inf = 10 R, its particles
    ending at R_c = 4 R (dx = 0.06 mm): the steady rate at 0.15 s against 4 pi rho_g D
    ln(1+B) / (1/R - 1/R_inf) within the issue's 3 %; the closure's vapour flow is what its
    walls absorb (the Robin fixed point, to 1e-3), and the vapour budget holds to 1e-12.
    Measured +0.97 % with 832 particles (the particle far field to 10 R: +0.40 %); at the
    paper's dx = 0.04 mm +0.44 % against +0.15 %, 1718 particles against 9558
    (`evapsph validate` runs both at 0.06, 0.04 and 0.03 mm)."""
    from evapsph.verification.evaporation import frozen_sphere

    check = frozen_sphere(6e-5, far_field=10.0, t_end=0.15,
                          overrides=["domain.matched_radius=1.2e-3", "domain.width=1.2e-3"])
    assert abs(check.error) < 0.03 and check.passed, check.error
    assert check.details["particles"] < 1000
    assert check.details["closure_flow"] == pytest.approx(check.details["absorbed_rate"], rel=1e-3)
    assert abs(check.details["budget"]) < 1e-12


def test_a_matched_run_resumes_bit_for_bit():
    """The closure's Q and H_c travel in the checkpoint: a run restored from it repeats the
    uninterrupted one exactly (without them the walls would restart at T_inf, Y_inf)."""
    sets = ["domain.dx=1e-4"]
    sim = Simulation(load_config("single-evaporation-axisymmetric-matched", sets))
    s = sim.state
    gas = s.phase != BOUNDARY
    gas &= s.phase != LIQUID
    s.Y[gas] = 0.05  # vapour and heat reach the walls at once
    s.M[gas] = s.m[gas] * 0.05
    s.T[gas] = 363.0
    for _ in range(10):
        sim.step()
    snap = sim.snapshot()
    for _ in range(10):
        sim.step()
    assert sim.matched.Q > 0 and sim.matched.H < 0
    fresh = Simulation(load_config("single-evaporation-axisymmetric-matched", sets))
    fresh.restore(snap)
    for _ in range(10):
        fresh.step()
    for k, v in sim.state.as_dict().items():
        assert np.array_equal(getattr(fresh.state, k), v), k
    assert (fresh.matched.Q, fresh.matched.H) == (sim.matched.Q, sim.matched.H)


@pytest.mark.slow
def test_the_moving_sphere_with_the_matched_far_field_follows_the_quasi_steady_sphere():
    """`single-evaporation-axisymmetric-matched` coarsened (dx = 0.06 mm; R_c = 4 R of a far
    field at 10 R; the case's c_g = 30 m/s, K = 100) moving with heat transfer to 0.3 s: the
    liquid cools and d^2 falls at every sample, the gas stays slow (below 0.2 m/s; a 4 R
    particle far field with walls at p_r pushes a gas ring through them within 4 ms,
    test_axisymmetric), and from 0.2 s on the rate is the exact quasi-steady sphere's for
    R_inf = 10 R at its own interface Y within 5 % (measured -3.1 to -2.0 %); the walls
    take up 5-7 % more than the drop gives, the vapour the cooling drop's gas gives back.
    The mass budget to 1e-12."""
    from moving_sphere import assert_cools_shrinks_and_follows_the_sphere, sphere_rows

    cfg = load_config("single-evaporation-axisymmetric-matched", ["domain.dx=6e-5"])
    sim = Simulation(cfg)
    rows = []
    for k in range(1, 13):
        sim.advance(k * 0.025)
        sim.check()
        rows.append(history_row(sim))
    assert rows[-1]["liquid_T_mean"] < 331.0
    assert max(r["max_speed"] for r in rows) < 0.2
    assert max(abs(r["mass_error"]) for r in rows) < 1e-12
    assert_cools_shrinks_and_follows_the_sphere(cfg, rows, 7, 0.05)
    assert 1.0 < sim.matched.Q / rows[-1]["evaporation_rate"] < 1.1


def test_fast_twin_the_moving_sphere_with_the_matched_far_field():
    """Fast twin of test_the_moving_sphere_with_the_matched_far_field_follows_the_quasi_steady_sphere:
    the matched case at dx = 0.08 mm (R/dx = 3.75, 506 particles) to 0.1 s: the liquid cools
    and d^2 falls at every sample, the gas below 0.2 m/s (measured 0.09), and from 0.04 s
    the rate is the exact sphere's for R_inf = 10 R at its own interface Y within 10 %
    (measured -7.1 to -8.0 %: coarse); mass to 1e-12."""
    from moving_sphere import assert_cools_shrinks_and_follows_the_sphere, sphere_rows

    cfg = load_config("single-evaporation-axisymmetric-matched", ["domain.dx=8e-5"])
    rows = sphere_rows(cfg, 5, 0.02)
    assert max(r["max_speed"] for r in rows) < 0.2
    assert max(abs(r["mass_error"]) for r in rows) < 1e-12
    assert_cools_shrinks_and_follows_the_sphere(cfg, rows, 1, 0.10)


def test_the_planar_frozen_drop_with_the_matched_far_field_evaporates_at_the_2d_rate():
    """The closure in the planar mode (the cylinder's outer solution): the frozen drop of
    `single-evaporation` in a far field at R_inf = 10 R, its particles ending at 4 R, at
    0.15 s against the 2D law 2 pi rho_g D ln(1+B) / ln(R_inf / R) within 3 %; the
    closure's flow is what its walls absorb. Measured +1.85 % at dx = 0.06 mm (+1.21 % at
    0.04 mm; the frozen drop in its Dirichlet box: +1.2 / +0.8 %)."""
    from evapsph.theory import solutions as th
    from evapsph.verification.evaporation import EXACT

    cfg = load_config("single-evaporation", [EXACT, "evaporation.frozen=true", "evaporation.heat_transfer=false",
                                             "domain.dx=6e-5", "domain.far_field_radius=3e-3",
                                             "domain.matched_radius=1.2e-3"])
    sim = Simulation(cfg)
    s = sim.state
    liq = s.phase == LIQUID
    R = math.sqrt(liq.sum() * sim.layout.cell_area / math.pi)
    ref = th.rate_2d(R, 3e-3, cfg.gas.rho, cfg.gas.D, float(sim.saturation(cfg.liquid.T0)), 0.0)
    sim.advance(0.15)
    rate = float(-sim.mdot[liq].sum())
    absorbed = float(sim.mdot[s.phase == BOUNDARY].sum())
    assert abs(rate / ref - 1) < 0.03, rate / ref - 1
    assert sim.matched.Q == pytest.approx(absorbed, rel=1e-3)
