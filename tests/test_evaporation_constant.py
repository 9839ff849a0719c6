"""The evaporation constant of a history (analysis/evaporation_constant.py): its linear stage
on d^2 curves whose slope is known, on the 1D reference of a sphere that follows the
quasi-steady law of its far field, and its place in a run (run.log) and in
``evapsph reference``."""
import math
import subprocess
import sys

import numpy as np
import pytest

import evapsph
from evapsph.analysis.evaporation_constant import far_field_factor, linear_stage, report
from evapsph.analysis.transient_drop import DropProblem, TransientDrop
from evapsph.config import load_config
from evapsph.physics.saturation import Saturation
from evapsph.theory import solutions as th

D0SQ = 4.9e-7  # (0.7 mm)^2
K = 3.0e-7     # 0.3 mm^2/s
LIFE = D0SQ / K


def test_a_straight_d2_after_a_pause_gives_its_slope_and_its_start():
    t = np.linspace(0.0, 1.2 * LIFE, 601)
    t0 = 0.2 * LIFE
    d2 = np.where(t < t0, D0SQ, D0SQ - K * (t - t0))
    s = linear_stage(t, d2)
    assert s.K == pytest.approx(K, rel=1e-9)
    assert s.reached_end and s.d2_end <= 0.1 + 1e-12 and s.d2_end > 0.09
    # the stage starts within a local-slope window of the kink, not before it
    assert t0 <= s.t_start <= t0 + 0.05 * t[-1]
    assert s.residual < 1e-12


def test_an_exponential_heating_transient_costs_under_a_percent():
    """d(d^2)/dt = -K (1 - exp(-t/tau)), tau a twentieth of the life: the stage's K within 1 %
    of the plateau's (the module's claim), and below it (the transient only slows)."""
    tau = LIFE / 20
    t = np.linspace(0.0, 1.5 * LIFE, 1501)
    d2 = D0SQ - K * (t - tau * (1.0 - np.exp(-t / tau)))
    s = linear_stage(t, d2)
    assert 0.99 * K < s.K < K, s.K / K
    # it begins once the local slope is at 0.9 of its plateau: t = tau ln 10, within a window
    assert abs(s.t_start - tau * math.log(10.0)) < 0.05 * s.t_end


def test_noise_of_a_ten_thousandth_of_d0_squared_moves_it_under_a_percent():
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, LIFE, 801)
    d2 = D0SQ - K * t + 1e-4 * D0SQ * rng.standard_normal(t.size)
    s = linear_stage(t, d2)
    assert s.K == pytest.approx(K, rel=1e-2)
    assert s.d2_start > 0.9  # the whole life is linear


def test_a_history_without_a_falling_stage_has_none():
    t = np.linspace(0.0, 1.0, 100)
    assert linear_stage(t, np.full(t.size, D0SQ)) is None           # not evaporating
    assert linear_stage(t[:5], D0SQ - K * t[:5]) is None               # too short
    assert linear_stage(t, D0SQ * (1.0 + 0.1 * t)) is None             # growing
    with pytest.raises(ValueError, match="level"):
        linear_stage(t, D0SQ - K * t, level=1.5)
    partial = linear_stage(t, D0SQ - 0.3 * D0SQ * t)  # d^2/d0^2 only falls to 0.7
    assert partial is not None and not partial.reached_end
    assert "may go on" in partial.describe()


def test_the_far_field_factor_is_the_finite_shells_quasi_steady_ratio():
    assert far_field_factor(1.0, 4.0, True) == pytest.approx(4.0 / 3.0)
    assert far_field_factor(1.0, 0.0, True) == 1.0
    assert far_field_factor(1.0, 4.0, False) is None


def test_on_the_1d_reference_of_a_d2_law_sphere_it_is_the_quasi_steady_constant():
    """The sphere of tests/test_transient_drop.py whose d^2 law holds (rho_l/rho_g = 1e6,
    isothermal, R_inf = 100 R0): K over its linear stage is 8 rho_g D ln(1 + B) / rho_l times
    1/(1 - R/R_inf) at the stage's mean radius, within 0.5 % (nothing fitted to it: the
    module's stage and the quasi-steady law, each on its own)."""
    sat = Saturation(2.3e6, 0.018, 0.029, 373.0, 1.0, 0.95).law
    p = DropProblem(n=2, R0=3e-4, R_inf=3e-2, rho_l=1000.0, cp_l=4180.0, k_l=0.6, rho_g=1e-3, cp_g=1000.0, k_g=0.046,
                    D=2e-5, T_l0=353.0, T_inf=373.0, Y_inf=0.0, h_v=2.3e6, saturation=sat, heat_transfer=False)
    Y_s = p.Y_s(p.T_l0)
    life = th.lifetime_sphere(p.R0, p.R_inf, p.rho_l, p.rho_g, p.D, Y_s)
    h = TransientDrop(p, 40, 160, stretch=8.0).run(2 * life, d2_stop=0.05)
    s = linear_stage(h["t"], h["d2"])
    K_qs = 8.0 * p.rho_g * p.D * math.log1p(th.spalding(Y_s)) / p.rho_l
    assert s.reached_end and s.d2_start > 0.8
    assert s.K / (K_qs * far_field_factor(s.mean_radius, p.R_inf, True)) == pytest.approx(1.0, abs=5e-3)


SPHERE = """
[domain]
geometry = "axisymmetric"
width = 1.6e-3
height = 3.2e-3
dx = 5.0e-5
far_field_radius = 1.6e-3
[[droplets]]
x = 0.0
y = 1.6e-3
radius = 3.5e-4
[liquid]
fluid = "n-heptane"
T0 = 300.0
[gas]
fluid = "nitrogen"
T0 = 741.0
pressure = 1.0e6
[evaporation]
enabled = true
"""


def test_a_named_fluid_sphere_reports_the_quasi_steady_estimate_beside_its_constant(tmp_path):
    from evapsph.fluids.quasi_steady import evaporation_constant

    (tmp_path / "sphere.toml").write_text(SPHERE)
    cfg = load_config(tmp_path / "sphere.toml")
    est = evaporation_constant(cfg.liquid.fluid, cfg.gas.fluid, cfg.gas.T0, cfg.gas.pressure, cfg.gas.Y0)
    t = np.linspace(0.0, 2.0, 401)
    d2 = np.maximum(D0SQ - 0.5 * est.K * t, 0.0)  # half the estimate's slope
    lines = report(cfg, t, d2)
    assert lines[0].startswith("evaporation constant K = ")
    s = linear_stage(t, d2)
    ratio = float(lines[1].rsplit("measured/estimate ", 1)[1])
    assert ratio == pytest.approx(0.5 / far_field_factor(s.mean_radius, 0.0016, True), abs=1e-3)
    planar = load_config("examples/ethanol-drop.toml")
    assert "none for a planar drop" in report(planar, t, d2)[1]


def test_a_run_logs_its_constant_and_the_reference_command_prints_its_own(tmp_path):
    data = evapsph.run("frozen-evaporation-axisymmetric", tmp_path / "frozen",
                       overrides=["domain.dx=6e-5", "run.output_interval=0.01", "output.vtk=false",
                                  "output.figures=false"], end_time=0.01)
    assert "evaporation constant" not in (data.path / "run.log").read_text()  # frozen: volumes held
    data = evapsph.run("single-evaporation-axisymmetric", tmp_path / "sphere",
                       overrides=["domain.dx=6e-5", "output.vtk=false", "output.figures=false"], max_steps=40)
    log = (data.path / "run.log").read_text()
    assert "evaporation constant: no linear stage yet" in log
    assert data.evaporation_constant and all(line in log for line in data.evaporation_constant)
    r = subprocess.run([sys.executable, "-m", "evapsph", "reference", "single-evaporation-axisymmetric",
                        "--out", str(tmp_path / "ref.csv"), "--cells", "12"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    line = next(s for s in r.stdout.splitlines() if s.startswith("evaporation constant K = "))
    K_ref = float(line.split("K = ")[1].split()[0])
    h = evapsph.io.output.read_history(tmp_path / "ref.csv")
    assert K_ref == pytest.approx(linear_stage(h["t"], h["d2"]).K_mm2_s, rel=1e-3)
