import subprocess
import sys
import tomllib

import pytest

from evapsph.config import ConfigError, builtin_cases, from_dict, load_config, to_toml

BAD = [
    (["liquid.rhoo=3"], "unknown key [liquid] rhoo"),
    (["numerics.kernell=1"], "unknown key [numerics] kernell"),
    (["liquid.rho=-1"], "[liquid] rho"),
    (["gas.rho=0"], "[gas] rho"),
    (['liquid.rho="heavy"'], "[liquid] rho"),
    (["domain.dx=0.04"], "whole number of dx"),
    (["domain.dx=7e-5"], "whole number of dx"),
    (["droplets.0.x=0.01"], "outside"),
    (['numerics.kernel="gaussian"'], "[numerics] kernel"),
    (["run.end_time=-1"], "[run] end_time"),
    (["numerics.cfl=3"], "[numerics] cfl"),
    # TOML has inf and nan: a bound like gt=0 lets inf through, and nan drops a drop silently
    (["liquid.rho=inf"], "[liquid] rho: input should be a finite number"),
    (["droplets.0.x=nan"], "x: input should be a finite number"),
    (["domain.gravity=[0.0, -inf]"], "[domain] gravity.1: input should be a finite number"),
    # a dx mistyped by a factor 100 would ask for 5.8e8 particles (about 1.4 TB)
    (["domain.dx=1e-7"], "above [domain] max_particles"),
    # a sound speed past 1e154 m/s overflows c^2 into NaN pressures (found by the fuzz test)
    (["numerics.sound_speed_gas=1e200"], "[numerics] sound_speed_gas: input should be less than or equal to 10000"),
    # found by the fuzz test: c^2 underflowing to 0, and width/dx overflowing an int
    (["numerics.sound_speed_liquid=2e-263"], "[numerics] sound_speed_liquid: input should be greater than or equal to 0.01"),
    (["domain.dx=2e-263"], "[domain] width/dx = 1.2e+260 particles across; check [domain] dx"),
    # a TOML true where a number belongs is not 1.0, nor "3" 3.0 (gas.cp = true ran for hours)
    (["gas.cp=true"], "[gas] cp: input should be a valid number"),
    (['run.end_time="3"'], "[run] end_time: input should be a valid number"),
    (["numerics.shepard_every=2.5"], "[numerics] shepard_every: input should be a valid integer"),
    (["domain.gravity=[true, 0.0]"], "[domain] gravity.0: input should be a valid number"),
]


@pytest.mark.parametrize("overrides,needle", BAD)
def test_bad_input_gives_one_line_naming_the_key(overrides, needle):
    with pytest.raises(ConfigError) as err:
        load_config("square-droplet", overrides)
    msg = str(err.value)
    assert needle in msg
    assert "\n" not in msg


def test_droplet_needs_exactly_one_shape():
    with pytest.raises(ConfigError, match="exactly one of 'radius'"):
        from_dict({"droplets": [{"x": 1e-3, "y": 1e-3, "radius": 1e-4, "side": 1e-4}]})


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(str(tmp_path / "nope.toml"))


def test_invalid_toml_is_a_config_error(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[domain\nwidth = 1")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(str(p))


@pytest.mark.parametrize("case", sorted(builtin_cases()))
def test_resolved_toml_round_trips(case, tmp_path):
    cfg = load_config(case)
    text = to_toml(cfg)
    assert "# [m]" in text  # units in comments
    again = from_dict(tomllib.loads(text))
    assert again == cfg


def test_overrides_reach_nested_entries():
    cfg = load_config("droplet-coalescence", ["droplets.1.radius=2e-4", "numerics.shepard_every=0"])
    assert cfg.droplets[1].radius == 2e-4 and cfg.numerics.shepard_every == 0
    with pytest.raises(ConfigError, match="no entry #5"):
        load_config("droplet-coalescence", ["droplets.5.radius=2e-4"])


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "evapsph", "run", "square-droplet", "--out", str(out),
                        "--set", "liquid.rho=-5"], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "[liquid] rho" in r.stderr
    assert "Traceback" not in r.stderr
    assert not out.exists()


def test_cli_cases_and_show_config():
    r = subprocess.run([sys.executable, "-m", "evapsph", "cases"], capture_output=True, text=True)
    assert r.returncode == 0 and "square-droplet" in r.stdout and "droplet-coalescence" in r.stdout
    # each summary is whole: its first sentence, over the comment's line breaks
    rows = dict(line.split(None, 1) for line in r.stdout.strip().splitlines())
    assert rows.keys() == set(builtin_cases())
    assert all(text.endswith(".") for text in rows.values()), rows
    assert rows["interacting-evaporation"].endswith("each kept 2 mm from the boundary, to 0.1 s.")
    r = subprocess.run([sys.executable, "-m", "evapsph", "show-config", "square-droplet"],
                       capture_output=True, text=True)
    assert r.returncode == 0
    cfg = from_dict(tomllib.loads(r.stdout))
    assert cfg.droplets[0].side == 6e-4 and cfg.numerics.p_ref == 150.0


def test_validate_only_picks_groups_by_word_and_refuses_a_word_that_picks_none(tmp_path):
    from evapsph.verification.report import select_groups

    groups = [("Static drop", None), ("Sphere capillarity (axisymmetric)", None),
              ("Frozen sphere (axisymmetric) against the exact rate", None)]
    assert [t for t, _ in select_groups(groups, ["SPHERE"])] == [groups[1][0], groups[2][0]]
    assert [t for t, _ in select_groups(groups, ["static", "frozen"])] == [groups[0][0], groups[2][0]]
    with pytest.raises(ConfigError) as err:
        select_groups(groups, ["bubble"])
    assert "--only bubble" in str(err.value) and "Static drop" in str(err.value) and "\n" not in str(err.value)
    out = tmp_path / "v"
    r = subprocess.run([sys.executable, "-m", "evapsph", "validate", "--only", "bubble", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--only bubble" in r.stderr and not out.exists()


def test_every_report_note_formats_with_the_details_its_check_has():
    """The report's notes read only the details a check carries: the oscillating sphere's
    fit has no D^2_min (a KeyError there ended an `evapsph validate --only sphere` run after
    its checks had run)."""
    from evapsph.verification.checks import Check
    from evapsph.verification.report import group_lines

    sphere = Check("sphere mode-2 oscillation: period", 1.1e-3, 1.0e-3, 0.1, "s",
                   details={"fit_period": 1.05e-3, "fit_decay_rate": 147.0})
    drop = Check("mode-2 oscillation: period", 1.1e-3, 1.0e-3, 0.1, "s",
                 details={"fit_period": 1.05e-3, "fit_decay_rate": 95.0, "nonaffine_d2": 0.01})
    lines = group_lines("Oscillations", [sphere, drop])
    assert lines[0] == "## Oscillations" and sum("damped-sine fit" in x for x in lines) == 2
    assert sum("D^2_min" in x for x in lines) == 1 and any("+5.00 %" in x for x in lines)


def _group_figure(monkeypatch, tmp_path, checks):
    """The figure that the report's plotting draws for ``checks``, kept open instead of saved."""
    from evapsph.verification import report

    figs = []
    monkeypatch.setattr(report, "save_figure", lambda fig, path, dpi=100: figs.append(fig))
    report._plot_group(tmp_path, "Group", checks)
    return figs[0]


def test_report_figures_name_each_run_in_every_panel_in_one_colour(monkeypatch, tmp_path):
    """A group's figure: runs that share a series (one run's several checks) plot once, with
    the name of the first check that carries it, and keep their colour in every panel; a
    panel that holds only some runs still names them (the sphere group's merged sphere was
    unnamed in its volume panel, and the oscillating sphere's moment was paired with the
    wrong check when the runs had unequal numbers of checks)."""
    import numpy as np
    from matplotlib import pyplot as plt

    from evapsph.verification.checks import Check

    t = np.linspace(0.0, 5e-3, 20)
    a = {"t": t, "jump": np.ones(20), "speed": t}
    b = {"t": t, "moment": np.sin(3e3 * t)}
    c = {"t": t, "moment": np.cos(3e3 * t), "volume": 0 * t}
    checks = [Check("static: jump", 1, 1, 0.1, series=a), Check("static: speed", 1, 1, 0.1, series=a),
              Check("oscillating: period", 1, 1, 0.1, series=b)] + [
             Check(f"merged: {k}", 1, 1, 0.1, series=c) for k in ("volume", "gas", "period")]
    axes = {ax.get_ylabel(): ax for ax in _group_figure(monkeypatch, tmp_path, checks).axes}
    names = {k: [ln.get_label() for ln in ax.get_lines()] for k, ax in axes.items()}
    assert names == {"jump": ["static"], "speed": ["static"], "moment": ["oscillating", "merged"],
                     "volume": ["merged"]}, names
    assert all(ax.get_legend() is not None for ax in axes.values())
    colour = {ln.get_label(): ln.get_color() for ax in axes.values() for ln in ax.get_lines()}
    assert axes["volume"].get_lines()[0].get_color() == axes["moment"].get_lines()[1].get_color() == colour["merged"]
    assert len(set(colour.values())) == 3
    plt.close("all")


def test_report_profile_panels_take_the_convergence_title_and_draw_references_as_lines(monkeypatch, tmp_path):
    """A convergence panel (every dx in one series, carried by the last check) is titled by
    its study, not by the last dx; a key ending in " exact" is a reference line, every other
    curve its measured points (a label that merely contained "exact" was drawn as a bare line)."""
    import numpy as np
    from matplotlib import pyplot as plt

    from evapsph.verification.checks import Check

    conv = [Check(f"frozen sphere dx={d:g} mm: rate", 1, 1, 0.1) for d in (0.06, 0.03)]
    conv[-1].series = {"dx [mm]": np.array([0.06, 0.03]), "rate error vs the exact sphere [%]": np.array([0.4, 0.04])}
    conv[-1].details["panel"] = "frozen sphere: against dx"
    prof = Check("contact: T", 1, 1, 0.1, series={"y": np.arange(3.0), "T": np.ones(3), "T exact": np.ones(3)})
    a, b = _group_figure(monkeypatch, tmp_path, conv + [prof]).axes
    assert a.get_title() == "frozen sphere: against dx" and b.get_title() == "contact"
    styles = {ln.get_label(): ln.get_marker() for ax in (a, b) for ln in ax.get_lines()}
    assert styles == {"rate error vs the exact sphere [%]": "o", "T": "o", "T exact": "None"}, styles
    assert [ln.get_linestyle() for ln in b.get_lines()] == ["None", "-"]
    plt.close("all")
