"""`evapsph paper --quick`, shrunk further: every figure file and the report are written."""
import os
from pathlib import Path

import pytest

import evapsph.studies.paper as paper_mod
from figures import assert_figure

FIGS = ["fig03_square-droplet.png", "fig04_square-droplet-quintic.png", "fig05_droplet-coalescence.png",
        "fig07_resolutions.png", "fig08_resolution_liquid_mass.png", "fig09_single_drop.png",
        "fig10_temperature.png", "fig11_vapour_mass_fraction.png", "fig12_gas_particle_mass.png",
        "fig13_d2_against_time.png", "fig14_temperature_vs_C.png", "fig15_vapour_vs_C.png",
        "fig16_evaporated_mass_vs_C.png", "spheres_evaporated_mass_vs_C.png", "spheres_temperature_vs_C.png",
        "spheres_d2_against_time.png", "spheres_temperature.png"]


@pytest.mark.slow
def test_paper_writes_every_figure_and_the_report(tmp_path, monkeypatch):
    monkeypatch.setattr(paper_mod, "QUICK", {"capillary": 1e-4, "evaporation": 2e-4, "interacting": 2e-3})
    monkeypatch.setattr(paper_mod, "RESOLUTIONS", {2401: 6e-5, 3721: 4e-5})
    monkeypatch.setattr(paper_mod, "SPACINGS", (2, 6, 10))
    report = paper_mod.paper(tmp_path, quick=True, quiet=True, workers=2)
    for f in FIGS:
        assert_figure(tmp_path / f)
    text = report.read_text()
    assert "| ratio |" in text and "C > 8" in text and "Resolution study" in text
    # the paper's statements beside ours, and each experiment's wall time
    assert "| surface temperature over the run | 353 K falling to 321 K over 2.4 s |" in text
    assert "(lifetime 4.2835 s)" in text and "24.0503 s" in text and "2D lifetimes in this box" in text
    assert "| two drops, C = 6 |" in text and "| single drop, n = 3721 |" in text and "| all runs |" in text
    assert "Still running" not in text  # every section finished
    # the spheres beside the planar drops and the free-space two-sphere theory
    spheres = text.split("## Beyond the paper: the drops as spheres")[1]
    assert "| spheres |" in spheres and "| planar drops (above) |" in spheres
    assert "| two spheres, unbounded, steady | 0.8026 | 0.9231 | 0.9524 |" in spheres
    assert "(lifetime 4.2835 s)" in spheres and "quasi-steady sphere in its far field" in spheres
    assert "| single sphere |" in text and "| two spherical drops, C = 6 |" in text
    # the studies ran as sweeps, with their tables
    assert (tmp_path / "study_resolution" / "sweep.csv").exists()
    assert (tmp_path / "study_spacing" / "sweep.csv").exists()
    # running it again reuses every finished run
    log = (tmp_path / "study_spacing" / "completions.log").read_text().split()
    paper_mod.paper(tmp_path, quick=True, quiet=True)
    assert (tmp_path / "study_spacing" / "completions.log").read_text().split() == log


@pytest.mark.slow
def test_a_stopped_paper_run_leaves_the_sections_it_finished(tmp_path, monkeypatch):
    """report.md is rewritten as each section completes: stopped in the spheres' C study
    (which runs before the resolution study), it has the capillary, single-drop and
    interacting sections and names what is left."""
    import evapsph.studies.sweep as sw

    monkeypatch.setattr(paper_mod, "QUICK", {"capillary": 1e-4, "evaporation": 2e-4, "interacting": 2e-3})
    monkeypatch.setattr(paper_mod, "RESOLUTIONS", {2401: 6e-5, 3721: 4e-5})
    monkeypatch.setattr(paper_mod, "SPACINGS", (2, 6, 10))
    real = sw.sweep

    def stopped(case, *a, **kw):
        if case == "interacting-evaporation-axisymmetric":
            raise KeyboardInterrupt("stopped")
        return real(case, *a, **kw)

    monkeypatch.setattr(sw, "sweep", stopped)
    lines = []
    with pytest.raises(KeyboardInterrupt):
        paper_mod.paper(tmp_path, quick=True, quiet=True, log=lines.append)
    # progress section by section, with the time so far
    assert [ln.split("]")[0] for ln in lines] == ["[1/5", "[2/5", "[3/5"] and all("min so far" in ln for ln in lines)
    text = (tmp_path / "report.md").read_text()
    assert "## Section 4.1: surface tension" in text and "## Section 4.2: interacting drops" in text
    assert "| surface temperature over the run |" in text
    left = text.split("## Still running")[1]
    assert "Section 4.2: resolution study" in left and "Beyond the paper: the drops as spheres" in left


def test_an_unfinished_resolution_study_shows_its_curves_so_far(tmp_path):
    """A study that outlasts a session: the report gives Fig. 8 as far as every run has
    come and the spread at the time all have reached (the shorter run's end)."""
    from evapsph import run

    base = ["domain.dx=5e-5", "output.figures=false", "output.vtk=false", "run.output_interval=1e-4"]
    runs = [(n, run("single-evaporation", tmp_path / f"r{n}", overrides=base, end_time=end))
            for n, end in ((2401, 2e-4), (3721, 4e-4))]
    lines = paper_mod._resolution_so_far(runs, tmp_path)
    assert "at t = 0.0002 s, the time every run has reached" in lines[0]
    assert "n = 2401: 0.0002 s, n = 3721: 0.0004 s" in lines[0]
    assert "% of the evaporated mass" in lines[0]
    assert_figure(tmp_path / "fig08_resolution_liquid_mass_so_far.png")
    assert paper_mod._resolution_so_far(runs[:1], tmp_path) == []  # one run is no study


def test_the_longest_run_takes_its_cores_without_touching_numba_num_threads(tmp_path, monkeypatch):
    """With two workers the finest run starts in its own process and the sweeps beside it get
    the other cores. That bound is passed to the sweeps, not written to NUMBA_NUM_THREADS of
    this process: Numba re-reads the variable at each compilation and stops when it differs
    from the thread count it launched ("Cannot set NUMBA_NUM_THREADS ...")."""
    import numba

    import evapsph.studies.sweep as sw

    started = []

    def fake_task(case, sets, out, end_time=None, threads=None):
        started.append(threads)
        Path(out).mkdir(parents=True)
        (Path(out) / "status.txt").write_text("complete\n")
        return {"run": Path(out).name, "status": "failed"}

    monkeypatch.setattr(sw, "run_task", fake_task)
    monkeypatch.setenv("NUMBA_NUM_THREADS", "4")
    threads = numba.get_num_threads()
    longest = paper_mod._start_longest("single-evaporation", tmp_path / "finest", [], 1e-4, 2)
    assert os.environ["NUMBA_NUM_THREADS"] == "4" and started == [2] and longest[2] == 2
    paper_mod._finish_longest(longest)
    assert numba.get_num_threads() == threads and os.environ["NUMBA_NUM_THREADS"] == "4"
    # the sweeps share the cores they are given
    started.clear()
    sw.sweep("static-droplet", ["run.end_time=1e-4,2e-4"], tmp_path / "sweep", workers=2, cores=6,
             log=lambda msg: None)
    assert started == [3, 3]


def test_the_paper_reports_each_section_as_it_is_written(tmp_path):
    lines = []
    rep = paper_mod._Report(tmp_path, ["# report"], lines.append)
    rep.add("capillary", ["## Section 4.1: surface tension"])
    rep.add("single", ["## Section 4.2: single drop"])
    assert lines[0].startswith("[1/5] Section 4.1: surface tension: written to") and "min so far" in lines[0]
    assert lines[1].startswith("[2/5] Section 4.2: single drop")


def test_a_segment_keeps_its_time_at_each_checkpoint_and_the_report_marks_untimed_steps(tmp_path):
    """timing.json holds the segment in progress from its first checkpoint (a killed
    segment keeps its time to there), a resumed segment adds its own, and the paper's wall
    table says "at least" for a run whose timed steps fall short of its history's."""
    import json
    from types import SimpleNamespace

    import numpy as np

    from evapsph.driver.runner import _Timing

    t = _Timing(tmp_path, resume=False)
    rates = {"wall_s": 1.0, "steps": 10, "particles": 100, "steps_per_s": 10.0, "particle_steps_per_s": 1e3,
             "steady_steps_per_s": 10.0, "steady_particle_steps_per_s": 1e3}
    t.write(rates)
    t.write(dict(rates, wall_s=2.0, steps=20))  # the same segment, later: replaced, not added
    kept = json.loads((tmp_path / "timing.json").read_text())
    assert len(kept["segments"]) == 1 and kept["steps"] == 20 and kept["wall_s"] == 2.0
    _Timing(tmp_path, resume=True).write(dict(rates, wall_s=3.0, steps=30))
    kept = json.loads((tmp_path / "timing.json").read_text())
    assert len(kept["segments"]) == 2 and kept["steps"] == 50 and kept["wall_s"] == 5.0
    run = SimpleNamespace(timing=kept, history={"step": np.array([0, 40, 80])})
    w = paper_mod._wall(run)
    assert w == 5.0 and w.untimed == 30 and w.steps == 80
    assert paper_mod._wall(SimpleNamespace(timing=kept, history={"step": np.array([0, 50])})).untimed == 0


def test_the_quasi_steady_ratio_is_one_for_a_quasi_steady_history_and_its_row_says_from_when():
    import math

    import numpy as np

    import evapsph
    from evapsph.theory import solutions as th

    cfg = evapsph.load_config("single-evaporation-axisymmetric")
    gas, R_inf = cfg.gas, cfg.domain.far_field_radius
    t = np.linspace(0.0, 1.0, 11)
    R = np.linspace(3e-4, 2.9e-4, 11)
    Y = np.linspace(0.3, 0.05, 11)
    qs = np.array([th.rate_sphere(r, R_inf, gas.rho, gas.D, y, gas.Y0) / (4 * math.pi * r * r) for r, y in zip(R, Y)])
    ref = {"t": t, "equivalent_radius": R, "interface_Y_mean": Y, "mass_flux": qs * np.where(t < 0.35, 1.1, 1.0)}
    ratio = paper_mod.quasi_steady_ratio(cfg, ref)
    assert np.allclose(ratio[t > 0.35], 1.0, rtol=1e-12) and np.allclose(ratio[t < 0.35], 1.1)
    assert "within 1 % from 0.4 s on" in paper_mod._quasi_steady_row(cfg, ref)
