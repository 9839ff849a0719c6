"""The liquid's thermal expansion (``[liquid] expansion_coefficient``,
physics/equation_of_state.py): a drop heated by the gas around it (no mass transfer) takes
the volume its temperature gives, m (1 + beta (T - T0)) / rho_l, and the energy budget
holds; off, the equation of state is the paper's."""
from __future__ import annotations

import numpy as np

import evapsph
from evapsph.engine.state import LIQUID


def _heated_drop(beta: float):
    """The paper's drop started at 300 K in its 373 K air, mass transfer off, K = 100: the
    liquid's volume over its first and its mass-weighted 1 + beta (T - T0), sampled every
    50 us of flow time over the second half of 1 ms (the drop rings acoustically at
    c_l = 5 m/s, so the samples are averaged)."""
    cfg = evapsph.load_config("single-evaporation", ["domain.dx=1e-4", "evaporation.mass_transfer=false",
                                                     f"liquid.expansion_coefficient={beta!r}", "liquid.T0=300",
                                                     "evaporation.acceleration=100", "evaporation.acceleration_ramp=0"])
    sim = evapsph.Simulation(cfg)
    s = sim.state
    L = s.phase == LIQUID
    V0 = float((s.m[L] / s.rho[L]).sum())
    volume, predicted = [], []
    while sim.t < 0.1 - 1e-12:
        sim.advance(sim.t + 0.005)
        if sim.t > 0.05 + 1e-12:
            L = s.phase == LIQUID
            volume.append(float((s.m[L] / s.rho[L]).sum()) / V0)
            predicted.append(float((s.m[L] * (1 + beta * (s.T[L] - 300.0))).sum() / s.m[L].sum()))
    return sim, float(np.mean(volume)), float(np.mean(predicted))


def test_a_heated_drop_expands_by_its_temperature():
    """The expansion (the volume with beta over the volume without, the same heating)
    against the mass-weighted 1 + beta (T - T0): within 15 % of the expansion (measured
    about 6 %; the rest is the compressibility at c_l = 5 m/s)."""
    beta = 5e-3
    sim, grown, predicted = _heated_drop(beta)
    _, still, _ = _heated_drop(0.0)
    assert predicted - 1 > 2e-3  # the drop heated
    assert abs(grown / still - predicted) < 0.15 * (predicted - 1)
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12 and abs(sim.mass_error()) < 1e-12
