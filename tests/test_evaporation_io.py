"""Evaporation outputs: history columns, frame fields, figures, comparison plots."""
import subprocess
import sys

import h5py
import numpy as np
import pytest

import evapsph
from figures import assert_figure

COLUMNS = ("liquid_T_mean liquid_T_min liquid_T_max interface_T_mean interface_Y_mean evaporation_rate d2 "
           "absorbed_vapour_mass energy_total").split()


@pytest.fixture(scope="module", params=[pytest.param(("6e-5", "4e-5"), id="dx6e-5,4e-5", marks=pytest.mark.slow),
                                        pytest.param(("6e-5", "8e-5"), id="dx6e-5,8e-5")])
def evap_runs(request, tmp_path_factory):
    """Two runs of the single drop at K = 1 to 1 ms: the slow tier's resolutions and the
    default tier's twin, coarser."""
    root = tmp_path_factory.mktemp("evap")
    runs = []
    for dx in request.param:
        runs.append(evapsph.run("single-evaporation", root / f"dx{dx}",
                                overrides=[f"domain.dx={dx}", "run.output_interval=2.5e-4", "output.vtk=false",
                                           "evaporation.acceleration=1"],
                                end_time=1e-3))
    return runs


@pytest.mark.xdist_group("evap_runs")
def test_history_has_the_evaporation_columns(evap_runs):
    h = evap_runs[0].history
    for c in COLUMNS:
        assert c in h and np.isfinite(h[c][1:]).all(), c
    assert (np.diff(h["d2"]) <= 0).all() and h["evaporation_rate"][-1] > 0
    assert h["liquid_T_min"][-1] < h["liquid_T_mean"][-1] <= h["liquid_T_max"][-1]
    assert np.abs(h["mass_error"]).max() < 1e-12
    assert np.allclose(h["energy_total"], h["energy_total"][0], rtol=1e-12)


@pytest.mark.xdist_group("evap_runs")
def test_frames_carry_T_Y_and_vapour_mass(evap_runs):
    run = evap_runs[0]
    with h5py.File(run.path / "particles.h5", "r") as f:
        g = f["frame_00004"]
        for k in ("T", "Y", "vapour_mass"):
            assert g[k].shape == (g["x"].shape[0],)
        gas = g["phase"][()] == 0
        np.testing.assert_allclose(g["Y"][()][gas], g["vapour_mass"][()][gas] / g["m"][()][gas], rtol=1e-12)


@pytest.mark.xdist_group("evap_runs")
def test_plot_makes_the_papers_figures(evap_runs, tmp_path):
    run = evap_runs[0]
    for name in ("phase", "pressure", "history", "temperature", "vapour", "gas_mass", "d2"):
        assert_figure(run.path / "figures" / f"{name}.png")
    out = tmp_path / "cmp"
    p = subprocess.run([sys.executable, "-m", "evapsph", "plot", str(evap_runs[0].path), str(evap_runs[1].path),
                        "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert_figure(out / "liquid_mass.png")
    assert_figure(out / "evaporated_mass.png")


@pytest.mark.xdist_group("evap_runs")
def test_theory_lines_of_the_d2_plot(evap_runs):
    from evapsph.io.plotting import theory_lines

    t = np.linspace(0, 10.0, 50)
    lines = theory_lines(evap_runs[0], t)
    assert len(lines) == 4
    three_d = [v for k, v in lines.items() if k.startswith("3D")]
    two_d = [v for k, v in lines.items() if k.startswith("2D")]
    # the 3D law of a drop at ~353 K is gone by ~4.3 s; the 2D law in the 2.4 mm box lasts ~8.4 s
    assert three_d[0][t > 4.5].max() == 0.0 and two_d[0][(t > 4.5) & (t < 8.0)].min() > 0.0


def test_a_run_ends_complete_where_its_drop_reaches_end_d2(tmp_path):
    """``run.end_d2``: the paper's drop at K = 100 (dx 0.08 mm) asked to end at
    d^2/d0^2 = 0.999 ends complete at the first history time past it, long before its
    end_time, with the reason in status.txt, a last frame there, and the evaporation
    constant lines; the d^2/d0^2 it ended at is the history's."""
    out = tmp_path / "end"
    data = evapsph.run("single-evaporation", out, end_time=0.5,
                       overrides=["domain.dx=8e-5", "run.end_d2=0.999", "output.vtk=false", "output.figures=false",
                                  "run.output_interval=0.05"])
    status = (out / "status.txt").read_text().splitlines()
    assert status[0] == "complete" and "run.end_d2 = 0.999" in status[1]
    d2 = data.history["d2"] / data.history["d2"][0]
    assert d2[-1] <= 0.999 < d2[-2] and data.history["t"][-1] < 0.5
    assert f"d^2/d0^2 = {d2[-1]:.4g}" in status[1]
    assert data.times[-1] == pytest.approx(data.history["t"][-1], rel=1e-12)
    assert data.evaporation_constant and data.evaporation_constant[0].startswith("evaporation constant")


def test_end_d2_is_a_fraction_below_one():
    with pytest.raises(evapsph.ConfigError, match="end_d2"):
        evapsph.load_config("single-evaporation", ["run.end_d2=1.5"])
