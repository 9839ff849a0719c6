"""Ring refinement of the axisymmetric mode (physics/ring_refinement.py) and the case it
makes run: two spheres merging head-on (droplet-coalescence-axisymmetric)."""
from __future__ import annotations

import numpy as np
import pytest

from evapsph import Simulation, load_config
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.verification import capillary as V

CASE = "static-droplet-axisymmetric"
COARSE = ["domain.dx=4e-5", "droplets.0.radius=3.2e-4"]


def _areal(sim):
    s = sim.state
    rho = sim.props.rho_ref[np.minimum(s.phase, 1)]
    return s.m / (s.x[:, 0] * rho * sim.layout.cell_area)


def _spread_and_crowded(sets=()):
    """The coarse static sphere with a few rings given the areal masses the merging
    spheres' flow gives them: 2.5 x (spread thin) and 0.3 x (crowded), in both phases."""
    sim = Simulation(load_config(CASE, COARSE + ["evaporation.enabled=true", "liquid.T0=353.0", "gas.T0=373.0",
                                                 "gas.Y0=0.01", *sets]))
    s = sim.state
    c = sim.cfg.droplets[0]
    d = np.hypot(s.x[:, 0], s.x[:, 1] - c.y)
    gas = np.flatnonzero((s.phase == GAS) & (d > c.radius + 3 * sim.h) & (d < c.radius + 3e-4))
    liq = np.flatnonzero((s.phase == LIQUID) & (d < c.radius - 3 * sim.h))
    heavy = np.concatenate([gas[::7][:4], liq[::9][:4]])
    light = np.concatenate([gas[3::7][:3], liq[5::9][:3]])
    s.m[heavy] *= 2.5
    s.m[light] *= 0.3
    s.v[:] = np.where(s.phase[:, None] == BOUNDARY, 0.0, np.random.default_rng(1).normal(0, 0.01, s.v.shape))
    s.M[:] = np.where(s.phase == GAS, s.m * s.Y, 0.0)
    sim.mass0, sim.vapour0, sim.liquid_mass0 = s.m[s.phase != BOUNDARY].sum(), s.M[s.phase == GAS].sum(), \
        s.m[s.phase == LIQUID].sum()
    sim.energy0 = sim.energy_total()
    sim.neighbours.update(s.x, s.m / s.rho, sim.colour, True, sim.colour.copy())
    return sim, heavy, light.size


def _budgets(sim):
    s = sim.state
    f = s.phase != BOUNDARY
    out = {"mass": s.m[f].sum(), "vapour": s.M[s.phase == GAS].sum(), "volume": (s.m[f] / s.rho[f]).sum()}
    for ph, name in ((GAS, "gas"), (LIQUID, "liquid")):
        k = s.phase == ph
        out[f"momentum r ({name})"] = (s.m[k] * s.v[k, 0]).sum()
        out[f"momentum z ({name})"] = (s.m[k] * s.v[k, 1]).sum()
        out[f"heat ({name})"] = (s.m[k] * s.T[k]).sum()  # one c_p per phase
        out[f"count ({name})"] = k.sum()
    return out


def test_refinement_splits_the_spread_rings_and_merges_the_crowded_ones_conserving_every_budget():
    """Every ring above the split threshold splits in two with half its areal mass each,
    every ring below the merge threshold merges into a ring of its phase; the ring mass,
    vapour mass, volume, each phase's momentum and sum m c_p T hold to 1e-12 relative, and
    the particle count changes by splits - merges."""
    sim, heavy, n_light = _spread_and_crowded()
    n_heavy = heavy.size
    s = sim.state
    before = _budgets(sim)
    g0 = _areal(sim)
    halves = g0[heavy] / 2
    n0 = s.n
    changed = sim.refine_rings()
    assert changed == n_heavy + n_light, (changed, n_heavy, n_light)
    assert s.n == n0 + n_heavy - n_light
    after = _budgets(sim)
    for k, v in before.items():
        if k.startswith("count"):
            continue
        scale = max(abs(v), before["mass"] if "momentum" not in k else abs(s.m).sum() * 0.01)
        assert abs(after[k] - v) <= 1e-12 * scale, (k, v, after[k])
    g = _areal(sim)
    fluid = s.phase != BOUNDARY
    assert g[fluid].max() < sim.cfg.numerics.ring_split_above and g[fluid].min() >= sim.cfg.numerics.ring_merge_below
    # the daughters: two rings at half the parent's areal mass each (same density, T, Y)
    for half in halves:
        assert np.sum(np.isclose(g, half, rtol=1e-12)) >= 2, (half, np.sort(g[fluid])[-12:])
    assert np.all(s.x[fluid, 0] > 0)
    # the work arrays follow the new count, and the next steps run
    for _ in range(5):
        sim.step()
    assert sim.V.size == sim.acc.shape[0] == sim.mdot.size == s.n
    assert np.isfinite(s.v).all() and abs(sim.mass_error()) < 1e-12 and abs(sim.vapour_error()) < 1e-12


def test_no_refinement_where_it_is_switched_off_or_planar():
    sim = _spread_and_crowded(["numerics.ring_refinement=false"])[0]
    n0 = sim.state.n
    sim.step()
    assert sim.state.n == n0 and sim.refinements == 0
    planar = Simulation(load_config("static-droplet"))
    assert not planar.refine


def test_a_refined_run_resumes_bit_for_bit():
    """A checkpoint taken after the particle count changed restores into a fresh
    simulation (built with the case's count) and repeats the uninterrupted run exactly."""
    sim = _spread_and_crowded()[0]
    for _ in range(3):
        sim.step()
    assert sim.refinements > 0
    snap = sim.snapshot()
    for _ in range(20):
        sim.step()
    fresh = Simulation(load_config(CASE, COARSE + ["evaporation.enabled=true", "liquid.T0=353.0", "gas.T0=373.0",
                                                   "gas.Y0=0.01"]))
    assert fresh.state.n != snap["state/m"].size
    fresh.restore(snap)
    for _ in range(20):
        fresh.step()
    for k, v in sim.state.as_dict().items():
        assert np.array_equal(getattr(fresh.state, k), v), k
    assert fresh.refinements == sim.refinements and fresh.t == sim.t


def test_fast_twin_two_spheres_merge_and_keep_their_volume_and_phases():
    """Fast twin of test_two_spheres_merge_head_on_and_keep_their_volume_and_phases: the
    merging spheres at dx = 0.06 mm (R/dx = 5) to 1 ms: the volume within 2 % (measured
    0.28 %), no gas deeper than h inside (0.08 h), rings refined on the way (2)."""
    vol, pen, period = V.merged_sphere_ringing(1e-3, t_fit=5e-4, **{"domain.dx": 6e-5})
    for c in (vol, pen):
        assert c.passed, (c.name, c.measured, c.tolerance)
    assert period.details["refinements"] > 0


@pytest.fixture(scope="module")
def merged_sphere():
    """droplet-coalescence-axisymmetric to 5 ms, shared by the merged_sphere group."""
    return V.merged_sphere_ringing(5e-3)


@pytest.mark.slow
@pytest.mark.xdist_group("merged_sphere")
def test_two_spheres_merge_head_on_and_keep_their_volume_and_phases(merged_sphere):
    """droplet-coalescence-axisymmetric to 5 ms: the liquid volume within 2 % (measured
    0.59 %), no gas deeper than h inside the liquid at any 0.05 ms sample (measured 0), rings
    refined on the way (measured 58). Without refinement the touching spheres went
    non-finite at 1.9 ms (docs/axisymmetric.md)."""
    vol, pen, period = merged_sphere
    for c in (vol, pen):
        assert c.passed, (c.name, c.measured, c.tolerance)
    assert period.details["refinements"] > 0


@pytest.mark.slow
@pytest.mark.xdist_group("merged_sphere")
def test_the_merged_sphere_rings_at_lambs_period(merged_sphere):
    """The merged sphere (R_m = 2^(1/3) 0.3 mm) rings in its mode 2: the damped-sine fit
    from 1 ms within 10 % of Lamb's 1.914 ms (measured 2.053 ms, +7.2 %; crossings +7.4 %)."""
    c = merged_sphere[2]
    assert c.passed, (c.measured, c.reference, c.error)
    assert c.details["fit"]["amplitude"] > 0


def test_every_per_particle_array_is_in_the_registry():
    """A change of the particle count carries over exactly the arrays the registry names
    (engine/topology.py): every work array with a row per particle must be one of them."""
    from evapsph.engine.topology import PER_PARTICLE, PER_PARTICLE_RECORDS
    from evapsph.verification.evaporation import STRONG_DROP

    for case, sets in [("single-evaporation-axisymmetric", ["domain.dx=1e-4", "liquid.emissivity=0.5",
                                                             "liquid.sigma_T=-1e-4"]),
                       ("single-evaporation", [*STRONG_DROP, "domain.dx=5e-5", "domain.far_field_open=true",
                                               "numerics.gradient_correction=true", "numerics.shifting=0.1"])]:
        sim = Simulation(load_config(case, sets))
        n = sim.state.n

        def rows(a):
            return isinstance(a, np.ndarray) and a.ndim > 0 and a.shape[0] == n

        held = {k for k, v in vars(sim).items()
                if rows(v) or (isinstance(v, tuple) and any(rows(a) for a in v))}
        placeholders = set() if sim.axis else {"ring_radius", "hoop"}  # one row in planar runs
        placeholders |= set() if sim.variable_properties else {"k_local", "D_local", "mu_local"}  # one row: the phases' k, D
        placeholders |= set() if sim.marangoni else {"sigma_local", "acc_marangoni"}  # one row: a constant sigma
        placeholders |= set() if sim.shifting else {"grad_c"}  # one row: no particle shifting
        assert held == (set(PER_PARTICLE) | set(PER_PARTICLE_RECORDS)) - placeholders
