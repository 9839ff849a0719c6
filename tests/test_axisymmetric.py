"""The axisymmetric (r, z) mode, first part (docs/axisymmetric.md): the geometry key and its
errors, the mirror images at the axis, uniform states at rest up to the axis, the stability
of the ring-weighted pressure, the sphere's curvature, and the sphere's volume and mass.

Known open (strict xfail): the static sphere's spurious speed, which the poles drive."""
import math

import numpy as np
import pytest

from evapsph import ConfigError, Simulation, load_config
from evapsph.config import from_dict, read_toml
from evapsph.analysis.diagnostics import history_row
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID

CASE = "static-droplet-axisymmetric"
R, DX = 3e-4, 2e-5
COARSE = ["domain.dx=4e-5", "droplets.0.radius=3.2e-4"]  # R/dx = 8, a quarter of the particles


@pytest.mark.parametrize("overrides,needle", [
    (['domain.geometry="axisymetric"'], "[domain] geometry"),
    (["droplets.0.x=1e-4"], "x = 0.0001 m: in an axisymmetric run a drop is a body of revolution"),
    (["droplets.0.x=-1e-4"], "must sit on the axis"),
    (["evaporation.enabled=true"], "no heat and mass transfer yet"),
    (['numerics.viscosity="full"'], "[numerics] viscosity"),
    (["numerics.gradient_correction=true"], "[numerics] gradient_correction"),
    (["droplets.0.mode=4", "droplets.0.amplitude=0.1"], "mode = 4"),
    (["domain.gravity=[1.0, 0.0]"], "[domain] gravity"),
])
def test_bad_axisymmetric_input_is_one_line_naming_the_key(overrides, needle):
    with pytest.raises(ConfigError) as err:
        load_config(CASE, overrides)
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_a_drop_row_is_refused_in_the_axisymmetric_mode():
    d = read_toml(_case_path("interacting-evaporation"))
    d.setdefault("domain", {})["geometry"] = "axisymmetric"
    d["evaporation"] = {**d.get("evaporation", {}), "enabled": False}
    with pytest.raises(ConfigError, match=r"\[drop_row\] lays drops along x"):
        from_dict(d)


def _case_path(name):
    from importlib import resources

    return resources.files("evapsph") / "cases" / f"{name}.toml"


def _box(drops=True, sets=()):
    """The static sphere's box (coarse), with or without its drop."""
    d = read_toml(_case_path(CASE))
    d["domain"]["dx"] = 4e-5
    d["droplets"][0]["radius"] = 3.2e-4
    if not drops:
        d["droplets"] = []
    for s in sets:
        sec, rest = s.split(".", 1)
        key, val = rest.split("=")
        d.setdefault(sec, {})[key] = {"false": False, "true": True}.get(val, val)
    return Simulation(from_dict(d))


def test_mirror_images_give_the_axis_rows_a_full_kernel():
    """Next to the axis every particle sees its neighbours' images (and its own) at their
    mirror distance, so its kernel sum is the interior's to round-off: no density deficit
    at the axis."""
    sim = _box(drops=False)
    sim.refresh_neighbours()
    s, nl = sim.state, sim.neighbours
    x = s.x
    total = np.full(s.n, sim.w0) * sim.V
    images = 0
    for i in range(s.n):
        for k in range(nl.start[i], nl.end[i]):
            j = nl.nbr[k]
            jj, sign = (j, 1.0) if j >= 0 else (-j - 1, -1.0)
            r = math.hypot(x[i, 0] - sign * x[jj, 0], x[i, 1] - x[jj, 1])
            if nl.w[k] > 0:
                assert r < sim.support
            total[i] += sim.V[jj] * nl.w[k]
            images += j < 0
    assert images > 0
    gas = s.phase == GAS
    mid = gas & (np.abs(x[:, 1] - 0.8e-3) < 4e-4)  # rows far from the top and bottom walls
    axis_rows = mid & (x[:, 0] < sim.support)
    interior = mid & (x[:, 0] > 2 * sim.support) & (x[:, 0] < 0.8e-3 - 2 * sim.support)
    assert axis_rows.sum() > 10 and interior.sum() > 10
    ref = np.median(total[interior])
    assert np.abs(total[axis_rows] / ref - 1).max() < 1e-12
    assert np.abs(total[interior] / ref - 1).max() < 1e-12


@pytest.mark.parametrize("drops,sets", [(False, ()), (True, ("numerics.surface_tension=false",))])
def test_a_uniform_state_stays_at_rest_up_to_the_axis(drops, sets):
    """Gas alone, and a liquid sphere in gas at one pressure: 300 steps leave every speed at
    round-off and the density profile flat across the axis rows (no hoop spike)."""
    sim = _box(drops, sets)
    s = sim.state
    rho0 = s.rho.copy()
    for _ in range(300):
        sim.step()
    fluid = s.phase != BOUNDARY
    assert np.hypot(*s.v[fluid].T).max() < 1e-10
    assert np.abs(s.rho[fluid] / rho0[fluid] - 1).max() < 1e-12
    if drops:
        assert (s.phase == LIQUID).sum() > 100


def test_gas_noise_decays_next_to_the_axis():
    """The ring-weighted pressure (its hoop force the conjugate of continuity's hoop term)
    is stable at the axis: random velocities of 1 cm/s rms in the gas decay. The unweighted
    meridian-gradient form grew them to 0.32 m/s at 0.4 ms and 0.84 m/s at 0.6 ms next to
    the axis (measured, docs/axisymmetric.md)."""
    sim = _box(drops=False)
    s = sim.state
    f = s.phase != BOUNDARY
    s.v[f] = 0.01 * np.random.default_rng(1).standard_normal((int(f.sum()), 2))
    near = f & (s.x[:, 0] < 2 * sim.support)
    v0 = np.hypot(*s.v[near].T).max()
    sim.advance(2e-4)
    assert np.hypot(*s.v[near].T).max() < 0.25 * v0


def test_the_sphere_curvature_is_two_over_R_on_the_band():
    """kappa = kappa_meridian - n_r / r: on the lattice sphere at R/dx = 15 the band mean
    is 2/R within 5 %. (At the poles the lattice's flat top row reads low in both parts,
    as the planar drop's top does: docs/axisymmetric.md.)"""
    sim = Simulation(load_config(CASE))
    sim.compute_rates()
    s = sim.state
    band = (s.phase == LIQUID) & (np.abs(sim.unit_normal).sum(axis=1) > 0)
    assert abs((sim.kappa[band] * R / 2).mean() - 1) < 0.05


def test_the_azimuthal_curvature_of_an_exact_normal_field_holds_up_to_the_axis():
    """The azimuthal part -<n_r>/<r> (band averages, mirror images signed) of the exact
    unit normals of a sphere is 1/|d| (d the distance from the centre) to the smoothing's
    second order, (2h/R)^2 = 3 %, on every band particle, those beside the axis included,
    where -n_r / r is 0/0."""
    from evapsph.engine.rates import hoop_curvature_pass

    sim = Simulation(load_config(CASE))
    sim.refresh_neighbours()
    s, nl = sim.state, sim.neighbours
    d = s.x - np.array([0.0, 0.8e-3])
    dist = np.hypot(*d.T)
    band = (s.phase != BOUNDARY) & (np.abs(dist - R) < 2 * sim.h)
    unit = np.where(band[:, None], -d / dist[:, None], 0.0)
    kappa = np.zeros(s.n)
    hoop_curvature_pass(nl.start, nl.end, nl.nbr, nl.w, s.x, sim.V, unit, unit, sim.w0, kappa)
    err = kappa[band] * dist[band] - 1
    assert np.abs(err).max() < (2 * sim.h / R) ** 2
    assert (s.x[band, 0] < sim.h).sum() >= 4  # the axis rows are in the check


def test_history_reports_the_sphere_volume_and_mass():
    """m is a ring's mass per radian: the history's liquid mass is 2 pi sum m, and its
    radius the volume-equivalent sphere's: R within 1 % (the lattice sphere at R/dx = 15
    holds 2.0 % more volume than the sphere, 0.66 % on the radius)."""
    sim = Simulation(load_config(CASE))
    row = history_row(sim)
    s = sim.state
    liq = s.phase == LIQUID
    assert row["liquid_mass"] == pytest.approx(2 * math.pi * s.m[liq].sum(), rel=1e-12)
    volume = 2 * math.pi * (s.m[liq] / s.rho[liq]).sum()
    assert row["equivalent_radius"] == pytest.approx((3 * volume / (4 * math.pi)) ** (1 / 3), rel=1e-12)
    assert abs(row["equivalent_radius"] / R - 1) < 0.01
    # the planar case's history is unchanged: an area-equivalent circle
    planar = history_row(Simulation(load_config("static-droplet")))
    assert abs(planar["equivalent_radius"] / R - 1) < 0.02


@pytest.mark.xfail(strict=True, reason="open: the poles of the static sphere are driven out along the axis "
                                         "(docs/axisymmetric.md); spurious speed ~1 sqrt(sigma/(rho R)) at 0.5 ms")
def test_static_sphere_spurious_speed():
    sim = Simulation(load_config(CASE))
    sim.advance(5e-4)
    s = sim.state
    u_cap = math.sqrt(sim.cfg.liquid.sigma / (sim.cfg.liquid.rho * R))
    assert np.hypot(*s.v[s.phase != BOUNDARY].T).max() < 0.05 * u_cap
