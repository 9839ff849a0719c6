"""Which part of a transfer changes the density (``[evaporation] phase_change_volume``,
physics/continuity.py): "fixed" (eq. 3, the default), "exchanged" (the liquid's volume
goes with its evaporated mass to the gas that takes it) or "removed" (it goes with the mass,
and the gas keeps its own volume)."""
import numpy as np
import pytest

import evapsph
from evapsph.physics.continuity import density_mass
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.verification import evaporation as ve

#: the strong drop at R/dx = 5 (dx = 0.04 mm), its far field open (the default)
COARSE = [*ve.STRONG_DROP, "domain.dx=4e-5"]
EXCHANGED = 'evaporation.phase_change_volume="exchanged"'
REMOVED = 'evaporation.phase_change_volume="removed"'


def test_the_liquid_side_keeps_its_density_and_the_gas_side_takes_the_liquids_room():
    dm = 3.0e-9
    assert density_mass(-dm, False, 10.0, 1.0) == 0.0
    assert density_mass(dm, True, 1.0, 10.0) == pytest.approx(0.9 * dm, rel=1e-15)
    # condensation: the gas gives up the room the liquid takes
    assert density_mass(-dm, True, 1.0, 10.0) == pytest.approx(-0.9 * dm, rel=1e-15)


def _transfer(sets):
    sim = evapsph.Simulation(evapsph.load_config("single-evaporation", COARSE + sets))
    sim.advance(4e-6)
    sim.compute_transfer()
    return sim


def test_exchanged_the_transfer_moves_volume_and_creates_none():
    """Per particle the density changes by rho mrho / m, so the transfer changes the volume
    m / rho at (mdot - mrho) / rho: summed over the fluid that is zero to round-off with the
    exchange (what a liquid particle gives up, its gas neighbours take over), and zero
    particle by particle without it (each keeps its volume)."""
    sim = _transfer([EXCHANGED])
    s = sim.state
    fluid = s.phase != BOUNDARY
    liq = s.phase == LIQUID
    vol = (sim.mdot - sim.mrho)[fluid] / s.rho[fluid]
    given = float(-vol[liq[fluid]].sum())
    assert given > 0.0
    assert abs(float(vol.sum())) < 1e-12 * given
    assert np.all(sim.mrho[liq] == 0.0)  # the liquid keeps its density
    taken = (s.phase == GAS) & (sim.interface == 2)
    assert np.all(sim.mrho[taken] < sim.mdot[taken]) and np.any(sim.mrho[taken] > 0.0)
    fixed = _transfer([])
    assert np.array_equal(fixed.mrho, fixed.mdot)


def test_fast_twin_exchanged_the_gas_follows_the_receding_surface():
    """The strong drop at R/dx = 5 with the liquid's volume exchanged, to where its
    reference reaches d^2/d0^2 = 0.1: budgets at round-off, and the deviation that the
    default's gap (0.122 behind, test_open_far_field) leaves falls to 0.018, the SPH
    drop now ahead (measured; at R/dx = 7.5, 10 and 15 it is 0.049, 0.044 and 0.052 ahead: docs/model.md,
    "Strong evaporation")."""
    c, density = ve.strong_drop_checks(5.0, [EXCHANGED])
    assert abs(c.details["mass_budget"]) < 1e-12 and abs(c.details["vapour_budget"]) < 1e-12
    assert c.details["signed"] < 0.0 and c.measured < 0.03
    assert density.measured < 0.09


def test_frozen_runs_keep_the_fixed_volume():
    cfg = evapsph.load_config("frozen-evaporation-axisymmetric", [EXCHANGED])
    sim = evapsph.Simulation(cfg)
    assert not sim.transport_model.volume_mode


def test_exchanged_thins_the_first_gas_where_the_outflow_is_weak():
    """Why the exchange is not the default: in the cell Y_s = 0.35 (rho_l/rho_g = 10, R/dx = 5)
    the gas that takes the liquid's room passes its vapour on, so it thins instead of
    compressing. At 60 us the gas's lowest density is 0.998 of its reference with "fixed" and
    0.920 with "exchanged" (measured; thinner still until that run stops at 210-240 us)."""
    low = {}
    for mode in ("fixed", "exchanged"):
        cfg = evapsph.load_config("single-evaporation", [*COARSE, *ve.strong_cell("planar", 0.35, 10.0),
                                                         f'evaporation.phase_change_volume="{mode}"'])
        sim = evapsph.Simulation(cfg)
        sim.advance(6e-5)
        gas = sim.state.phase == GAS
        low[mode] = float(sim.state.rho[gas].min()) / cfg.gas.rho
    assert low["fixed"] > 0.99
    assert low["exchanged"] < 0.95


def test_removed_the_liquid_keeps_its_density_and_the_gas_its_volume():
    """"removed": no part of a transfer changes a liquid particle's density (its volume goes
    with its mass), all of it changes a gas particle's (its volume stays): mrho is 0 on the
    liquid and mdot on the gas."""
    dm = 3.0e-9
    assert density_mass(-dm, False, 10.0, 1.0, 2) == 0.0 and density_mass(dm, True, 1.0, 10.0, 2) == dm
    sim = _transfer([REMOVED])
    s = sim.state
    liq, gas = s.phase == LIQUID, s.phase == GAS
    assert np.all(sim.mrho[liq] == 0.0) and np.any(sim.mdot[liq] < 0.0)
    assert np.array_equal(sim.mrho[gas], sim.mdot[gas])


def test_removed_no_drained_liquid_particle_thins_and_the_budgets_hold():
    """The strong drop (R/dx = 5) over 30 us: with "fixed" the evaporating surface particles
    thin in place, the liquid's lowest density falls to 0.80 of its reference; with "removed"
    it stays at 0.97 and above, the start's acoustic swing (measured); mass and vapour budgets
    at round-off in both."""
    low = {}
    for mode in ("fixed", "removed"):
        sim = evapsph.Simulation(evapsph.load_config("single-evaporation",
                                                     [*COARSE, f'evaporation.phase_change_volume="{mode}"']))
        lowest = 1.0
        while sim.t < 3e-5:
            sim.step()
            liq = sim.state.phase == LIQUID
            lowest = min(lowest, float(sim.state.rho[liq].min()) / sim.props.rho_ref[LIQUID])
        low[mode] = lowest
        assert abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12
    assert low["fixed"] < 0.85 and low["removed"] > 0.95, low


def test_fast_twin_removed_with_a_filter_every_five_steps_stays_near_its_reference():
    """The strong drop at R/dx = 5 with "removed", shepard_every = 5 and artificial viscosity
    0.5 (the settings that carry the heptane sphere furthest): budgets at round-off, 0.023
    behind its reference and its gas within 4.7 % of its density (measured; 0.013 and 0.008
    ahead at R/dx = 7.5 and 10, docs/model.md "Strong evaporation")."""
    c, density = ve.strong_drop_checks(5.0, [REMOVED, "numerics.shepard_every=5", "numerics.artificial_viscosity=0.5"])
    assert abs(c.details["mass_budget"]) < 1e-12 and abs(c.details["vapour_budget"]) < 1e-12
    assert c.details["signed"] > 0.0 and c.measured < 0.03
    assert density.measured < 0.06
