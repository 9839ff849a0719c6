"""The strong-evaporation matrix (verification.evaporation.matrix_cell, the validate group
"Strong-evaporation matrix against the 1D reference"): its fast twin, a few cells at
R/dx = 5 against their references, and the group's bookkeeping (a cell that stops, the
figure's grid). The whole matrix at R/dx = 10 is `evapsph validate --only matrix`."""
import numpy as np
import pytest

from evapsph.engine.solver import Simulation, SimulationUnstable
from evapsph.verification import evaporation as ve
from evapsph.verification.checks import Check
from evapsph.verification.report import _grid_figure, _plot_group, group_lines

#: (geometry, Y_s, rho_l/rho_g): the deviation from the reference measured at R/dx = 5 with
#: the strong-evaporation options, its sign (+: the SPH drop behind), a bound above it
#: (docs/validation/matrix/report.md; regression bounds at a coarse resolution, not the
#: matrix's 0.02 at R/dx = 10), and whether gas gets into the drop (none since the strong
#: options take the plain cross-phase pressure: with the balanced one the Shepard filter
#: took the weak-outflow drops apart, 2.4 h and 1.0 h deep at Y_s = 0.35)
FAST_CELLS = {
    ("planar", 0.35, 10.0): (+0.0364, 0.045, False),
    ("planar", 0.9, 10.0): (+0.0337, 0.045, False),
    ("axisymmetric", 0.35, 10.0): (+0.0315, 0.04, False),
}


@pytest.mark.parametrize("cell", list(FAST_CELLS), ids=lambda c: f"{c[0]}-{c[1]:g}-{c[2]:g}")
def test_fast_twin_matrix_cells_run_their_life_beside_their_reference(cell):
    measured, bound, gas_inside = FAST_CELLS[cell]
    c, whole = ve.matrix_cell(*cell, R_over_dx=5.0)
    assert (whole.measured > 0.5) == gas_inside, whole.measured
    assert "message" not in c.details, c.details.get("message")
    assert abs(c.details["mass_budget"]) < 1e-12 and abs(c.details["vapour_budget"]) < 1e-12
    assert np.sign(c.details["signed"]) == np.sign(measured)  # the known direction of the deficit
    assert c.measured < bound, c.measured
    sph = c.series["SPH d^2/d0^2"]
    assert np.isfinite(sph).all() and sph[-1] < 0.25  # the drop nearly gone where its reference is at 0.1
    # the vapour's diffusion time R0^2 / D against the life to d^2/d0^2 = 0.1: the quasi-steady
    # drop in its far field (R_inf = 4 R0) lives rho_l R0^2 / (rho_g D ln(1 + B)) times
    # int_{R1}^{R0} R ln(R_inf / R) dR / R0^2 (planar) or int R^2 (1/R - 1/R_inf) dR / R0^2 (sphere)
    # from R1 = sqrt(0.1) R0
    B = cell[1] / (1 - cell[1])
    if cell[0] == "planar":
        life = 0.5 * ((np.log(4) + 0.5) - 0.1 * (np.log(4) + 0.5 * np.log(10) + 0.5))
    else:
        life = (0.5 - 1 / 12) - (0.1 / 2 - 0.1 ** 1.5 / 12)
    assert c.details["diffusion_share"] == pytest.approx(np.log1p(B) / (cell[2] * life), rel=0.15)


def test_a_cell_that_stops_fails_and_keeps_its_points_to_the_stop(monkeypatch):
    """An instability ends the cell's run where it happened: the check fails (infinite
    deviation) with the message, and its figure keeps the points it had."""
    calls = {"n": 0}
    real = Simulation.check

    def stop_at_the_third_sample(self):
        calls["n"] += 1
        if calls["n"] == 3:
            raise SimulationUnstable("injected: a gas particle out of the box")
        return real(self)

    monkeypatch.setattr(Simulation, "check", stop_at_the_third_sample)
    c, whole = ve.matrix_cell("planar", 0.667, 10.0, R_over_dx=4.0, samples=6)
    assert not c.passed and c.measured == float("inf") and not whole.passed
    assert "injected" in c.details["message"]
    sph = c.series["SPH d^2/d0^2"]
    assert len(sph) == 7 and np.isfinite(sph[:3]).all() and np.isnan(sph[3:]).all()
    assert any("stopped: injected" in line for line in group_lines("matrix", [c]))


def _fake_cell(shape, ratio, Y_s, error):
    t = np.linspace(0, 1, 5)
    c = Check(f"{shape} {Y_s} {ratio}: deviation", error, 0.0, 0.02, kind="max",
              details={"grid": (f"{shape}, rho_l/rho_g = {ratio:g}", f"Y_s = {Y_s:g}")})
    c.series = {"t / life": t, "SPH d^2/d0^2": 1 - t + error, "1D reference d^2/d0^2, exact": 1 - t}
    return c


def test_the_matrix_figure_puts_each_cell_at_its_row_and_column(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = [_fake_cell(s, r, y, 0.01 * k) for k, (s, r, y) in
             enumerate((s, r, y) for s in ("planar", "sphere") for r in (10, 100) for y in (0.1, 0.9))]
    fig = _grid_figure(plt, [c.series for c in cells], cells)
    axes = np.array(fig.axes).reshape(4, 2)
    assert axes[3, 1].get_title() == "sphere, rho_l/rho_g = 100\nY_s = 0.9: 0.07, fail"
    assert axes[0, 0].get_title() == "planar, rho_l/rho_g = 10\nY_s = 0.1: 0, pass"
    assert len(axes[2, 1].get_lines()) == 2
    plt.close(fig)
    png = _plot_group(tmp_path, "Strong-evaporation matrix (test)", cells)
    assert png.exists() and png.stat().st_size > 10_000


def test_the_heating_cell_steps_as_evapsph_run_steps(tmp_path):
    """The heating cell (verification.evaporation.fuel_cell) steps its case as `evapsph run`
    does (a strong-evaporation run is sensitive to where its steps land): on a short run of
    the paper's drop, the d^2 and interface temperature at every history time are the run's,
    bit for bit."""
    import evapsph
    from evapsph.analysis.diagnostics import history_row

    # frames between the history times: a step lands on each of both, as in the run
    sets = ["domain.dx=6e-5", "run.end_time=1.2e-3", "run.output_interval=2e-4", "output.history_interval=7e-5"]
    data = evapsph.run("single-evaporation", tmp_path / "run",
                       overrides=[*sets, "output.vtk=false", "output.figures=false"])
    cfg = evapsph.load_config("single-evaporation", sets)
    sim = Simulation(cfg)
    rows = [history_row(sim)]

    def until(s):
        rows.append(history_row(s))
        return False

    assert ve._as_run(sim, cfg, until) is None
    h = data.history
    assert len(rows) == len(h["t"]) > 10
    naive = Simulation(cfg)  # stepping to the history times alone lands elsewhere
    naive.advance(float(h["t"][-1]))
    assert naive.step_count != h["step"][-1] or history_row(naive)["d2"] != h["d2"][-1]
    for key in ("t", "d2", "interface_T_mean", "step"):
        assert np.array_equal(np.array([r[key] for r in rows]), h[key], equal_nan=True), key


@pytest.mark.parametrize("every, pressure, still", [(0, "balanced", 0.01), (5, "balanced", None),
                                                    (5, "plain", 0.03)])
def test_the_weak_cells_drop_comes_apart_without_evaporation_under_the_shepard_filter(every, pressure, still):
    """Why the weak-outflow cells lead: their drop (rho_l/rho_g = 10, sigma = 0.0728 N/m,
    R/dx = 5) comes apart without any mass transfer, once the same-phase Shepard filter
    runs, with the balanced cross-phase pressure (the default; the strong options take the
    plain one, with which it stays at rest). Without the filter the drop stays at rest (measured: largest speed 0.013 m/s at
    92 us, 0.003 m/s at 185 us, 0.001 m/s at 370 us); filtered every 5 steps (the strong
    options) it moves at 0.22 m/s at 92 us and 1.4 m/s at 185 us, with gas 1.6 h inside it
    (every 20 steps: 2.5 m/s and 1.8 h by 370 us; docs/model.md, "Strong evaporation").
    With the plain cross-phase pressure the filtered drop stays at rest (0.041 m/s at 92 us,
    0.015 m/s at 185 us, 0.005 m/s at 370 us). ``still``: the bound on its largest speed at
    185 us, or None where it comes apart."""
    from evapsph.analysis.diagnostics import gas_depths
    from evapsph.config import load_config
    from evapsph.physics.phases import BOUNDARY

    cfg = load_config("single-evaporation", [*ve.STRONG_DROP, "domain.dx=4e-5", "domain.far_field_open=true",
                                             *ve.strong_cell("planar", 0.1, 10.0),
                                             'evaporation.phase_change_volume="removed"',
                                             "numerics.artificial_viscosity=0.5", "evaporation.mass_transfer=false",
                                             f"numerics.shepard_every={every}",
                                             f'numerics.cross_phase_pressure="{pressure}"'])
    sim = Simulation(cfg)
    sim.advance(1.85e-4)
    s = sim.state
    speed = float(np.abs(s.v[s.phase != BOUNDARY]).max())
    depth = float(gas_depths(s.x, s.phase, s.m, cfg.domain.dx, rho=s.rho, h_factor=cfg.domain.h_factor).max())
    h = cfg.domain.h_factor * cfg.domain.dx
    if still is not None:
        assert speed < still and depth == 0.0
    else:
        assert speed > 0.3 and depth > 0.5 * h
