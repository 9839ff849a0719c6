"""The diffusion limit follows the surface's Y_s (engine/transport.py,
``update_transport_limit``): 0.125 h^2 (1 - Y_top) / D with Y_top the largest liquid Y_s now,
not only the initial or wet-bulb value the run started with."""
import math

import numpy as np
import pytest

import evapsph
from evapsph.engine.solver import Simulation
from evapsph.engine.state import GAS, LIQUID
from evapsph.verification.evaporation import strip


def _heated_strip(update: bool, steps: int = 60):
    """A frozen strip of water at 300 K (Y_s 0.024, the bound its limit is set for), its
    liquid then put at 372 K (Y_s 0.944): the explicit transfer at the start's limit is ~17 x
    past its stability bound there."""
    sim = strip(8, 4, 12, 4e-5, heat=False, mass=True, T_l=300.0, T_g=300.0, extra=["gas.D=2e-5"])
    if not update:
        sim.update_transport_limit = lambda: None  # the limit as it was set at the start
    liq = sim.state.phase == LIQUID
    sim.state.T[liq] = 372.0
    dt0 = sim.dt_fixed
    overshoot = 0.0
    for _ in range(steps):
        sim.step()
        Y_s = sim.state.Y[liq].max()
        Y_g = sim.state.Y[sim.state.phase == GAS]
        overshoot = max(overshoot, Y_g.max() - Y_s, -Y_g.min())
    return sim, dt0, Y_s, overshoot


def test_a_surface_heated_past_its_bound_tightens_the_diffusion_limit_and_stays_bounded():
    sim, dt0, Y_s, overshoot = _heated_strip(update=True)
    assert sim.surface_Y_bound == pytest.approx(0.0245, abs=1e-4) and Y_s == pytest.approx(0.944, abs=1e-3)
    # the step is the limit at the surface's Y_s: (1 - 0.944) / (1 - 0.0245) of the start's
    assert sim.dt_fixed == pytest.approx(dt0 * (1 - Y_s) / (1 - sim.surface_Y_bound), rel=1e-12)
    # the gas's Y stays between 0 and Y_s (the discrete maximum principle of the transfer)
    assert overshoot <= 1e-12


def test_the_start_limit_on_a_heated_surface_is_unstable():
    """The same strip with the limit held at the start's value: the gas's Y leaves [0, Y_s]
    by orders of magnitude (measured 169 above Y_s after 60 steps)."""
    _, _, _, overshoot = _heated_strip(update=False)
    assert overshoot > 1.0


def test_under_a_clock_the_transport_takes_more_passes_and_a_cool_surface_changes_nothing():
    """K = 100 on the paper's drop: its surface (353 K, below its bound) keeps the limit
    bit for bit; put at 372 K the pass limit falls by (1 - Y_top)/(1 - Y_bound) and a flow
    step takes more transport passes."""
    sim = Simulation(evapsph.load_config("single-evaporation"))
    limit0 = sim.dt_transport
    sim.step()
    assert sim.dt_transport == limit0
    passes0 = sim.transport_plan(sim.K * sim.dt_fixed)[1]
    liq = sim.state.phase == LIQUID
    sim.state.T[liq] = 372.0
    sim.step()
    top = float(sim.state.Y[liq].max())
    diffusion = sim.diffusion_limit * (1 - top) / (1 - sim.surface_Y_bound)
    assert top > 0.9 and sim.limits["diffusion"] == pytest.approx(diffusion, rel=1e-12)
    assert sim.dt_transport == min(diffusion, sim.limits.get("conduction", math.inf))
    assert sim.transport_plan(sim.K * sim.dt_fixed)[1] > passes0
