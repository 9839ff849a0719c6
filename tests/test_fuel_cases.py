"""The built-in fuel case: heptane-drop-pressurised (n-heptane in nitrogen at 741 K and
1 MPa, fluids by name, variable properties, radiation) runs to the end of its linear stage
and reports its evaporation constant beside its 1D reference's and the estimate."""
import numpy as np
import pytest

import evapsph
from evapsph.theory.sound_speeds import sound_speeds

CASE = "heptane-drop-pressurised"


def test_the_case_types_only_physical_properties_and_its_options():
    """No property, sound speed or cfl typed: the fluids' names give the properties and
    "auto" the speeds (the liquid 5 rho_g c_g^2 stiff: 5.0 and 27 m/s); it ends at
    d^2/d0^2 = 0.1."""
    cfg = evapsph.load_config(CASE)
    assert cfg.liquid.fluid == "n-heptane" and cfg.gas.fluid == "nitrogen" and cfg.gas.pressure == 1e6
    assert cfg.sources[("liquid", "rho")].startswith("CoolProp") and cfg.sources[("gas", "D")].startswith("Fuller")
    s = sound_speeds(cfg)
    assert (s.liquid, s.gas) == (5.0, 27.0) and s.why_liquid != "given" and s.why_gas != "given"
    assert cfg.run.end_d2 == 0.1 and cfg.evaporation.variable_properties and cfg.liquid.emissivity == 0.93


@pytest.mark.slow
def test_the_pressurised_heptane_drop_runs_to_the_end_of_its_linear_stage(tmp_path):
    """The whole run (142 s here on two threads): complete at d^2/d0^2 <= 0.1 with budgets at
    round-off, its evaporation constant reported. Measured (R/dx = 7): d^2/d0^2 = 0.1 at
    1.29 s against the reference's 1.34 s, at most 0.051 of d0^2 ahead of the reference
    (the SPH drop evaporates faster once its surface reaches the saturation cap),
    K = 0.524 mm^2/s against the reference's 0.449 (+17 %)."""
    from evapsph.analysis.evaporation_constant import linear_stage
    from evapsph.analysis.transient_drop import transient_drop

    out = tmp_path / "hdp"
    data = evapsph.run(CASE, out, overrides=["output.vtk=false", "output.figures=false"])
    assert (out / "status.txt").read_text().startswith("complete")
    h = data.history
    d2 = h["d2"] / h["d2"][0]
    assert d2[-1] <= 0.1 < d2[-2]
    assert np.abs(h["mass_error"]).max() < 1e-10
    assert any(line.startswith("evaporation constant K =") for line in data.evaporation_constant)
    stage = linear_stage(h["t"], h["d2"])
    ref = transient_drop(data.config, t_end=float(h["t"][-1]), times=h["t"])
    ref_d2 = ref["d2"] / ref["d2"][0]
    assert np.abs(d2 - ref_d2).max() < 0.06
    ref_stage = linear_stage(ref["t"], ref["d2"])
    assert 1.0 < stage.K / ref_stage.K < 1.25, (stage.K, ref_stage.K)
