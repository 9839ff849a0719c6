"""The axisymmetric (r, z) mode (docs/axisymmetric.md): the geometry key and its errors, the
mirror images at the axis, uniform states at rest up to the axis, the stability of the
ring-weighted pressure, the sphere's curvature, the sphere's volume and mass, and the heat
and mass transfer in ring form: the Laplacian against quadratic fields, the frozen sphere
against the exact quasi-steady rate, and the budgets with merging and splitting; the static
sphere at rest, the oscillating sphere against Lamb's period, the moving evaporating sphere
against the quasi-steady sphere, and two spheres against their cylinder's capacity."""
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
    (["domain.far_field_radius=1e-3"], "[domain] far_field_radius = 0.001 m about (0, 0.0008) m leaves the"),
    (["domain.far_field_radius=3.2e-4"], "[domain] far_field_radius = 0.00032 m does not hold [[droplets]] #1"),
    (['numerics.viscosity="full"'], "[numerics] viscosity"),
    (["numerics.gradient_correction=true"], "[numerics] gradient_correction"),
    (["droplets.0.mode=4", "droplets.0.amplitude=0.1"], "mode = 4"),
    (["domain.gravity=[1.0, 0.0]"], "[domain] gravity"),
    (["numerics.ring_merge_below=0.9", "numerics.ring_split_above=1.5"], "[numerics] ring_merge_below = 0.9"),
    (["numerics.ring_split_above=0.8"], "[numerics] ring_split_above"),
])
def test_bad_axisymmetric_input_is_one_line_naming_the_key(overrides, needle):
    with pytest.raises(ConfigError) as err:
        load_config(CASE, overrides)
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_a_drop_row_lies_on_the_axis_in_the_axisymmetric_mode():
    cfg = load_config("interacting-evaporation-axisymmetric", ["drop_row.spacing_ratio=3"])
    R, margin, dx = 2.0e-4, 2.0e-3, cfg.domain.dx
    a, b = cfg.droplets
    assert a.x == b.x == 0.0
    assert b.y - a.y == pytest.approx(3 * 2 * R, rel=1e-12)
    assert 0.5 * (a.y + b.y) == pytest.approx(0.5 * cfg.domain.height, rel=1e-12)
    assert cfg.domain.width == pytest.approx(round((margin + R) / dx) * dx, rel=1e-12)
    assert cfg.domain.height == pytest.approx(2 * (margin + R) + 3 * 2 * R, rel=1e-12)
    one = load_config("interacting-evaporation-axisymmetric", ["drop_row.count=1", "drop_row.box_spacing_ratio=10"])
    assert len(one.droplets) == 1 and one.droplets[0].y == pytest.approx(0.5 * one.domain.height, rel=1e-12)
    assert one.domain.height == pytest.approx(2 * (margin + R) + 10 * 2 * R, rel=1e-12)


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
    hoop_curvature_pass(nl.rows, sim.fields(), unit, unit, sim.w0, kappa)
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


@pytest.fixture(scope="module")
def static_sphere_run():
    """The static sphere (R/dx = 15, the case) to 3 ms: the jump at 3 ms and the largest
    speed from 1 ms on, sampled every 0.25 ms (verification.capillary.static_sphere)."""
    from evapsph.verification.capillary import static_sphere

    jump, speed = static_sphere(3e-3)
    return {"jump": jump.measured / jump.reference, "speed": speed.measured}


@pytest.mark.slow
@pytest.mark.xdist_group("static_sphere")
def test_static_sphere_laplace_jump(static_sphere_run):
    """R/dx = 15 at 3 ms: the jump is 2 sigma/R within 5 % (measured +1.4 %; +1.3 % with the
    hoop weight V_j^2 r_j, 1.006-1.02 from 1.6 to 8 ms). With the CSF's plain colour gradient against the ring-weighted pair
    pressure it settled at +16 % (docs/axisymmetric.md)."""
    assert abs(static_sphere_run["jump"] - 1) < 0.05


@pytest.mark.slow
@pytest.mark.xdist_group("static_sphere")
def test_static_sphere_spurious_speed(static_sphere_run):
    """The issue's bound, 0.05 sqrt(sigma/(rho R)), from 1 ms to 3 ms (measured: 0.047 with
    the hoop weight V_i V_j r_j and the gas at 30 m/s; 0.035 with V_j^2 r_j at 20 m/s). With
    the signed neighbour weight across the interface it was 0.04-0.08, and the run ended
    near 2.7 ms (docs/axisymmetric.md)."""
    assert static_sphere_run["speed"] < 0.05


def test_fast_twin_static_sphere_laplace_jump():
    """Fast twin of test_static_sphere_laplace_jump and test_static_sphere_spurious_speed:
    the static sphere at R/dx = 7.5 to 1 ms, the jump 2 sigma/R within 10 % (measured
    +8.4 %; the hoop term carries half of it: without it the jump would be sigma/R), the
    largest speed from 1 ms below 0.5 sqrt(sigma/(rho R)) (measured 0.30)."""
    from evapsph.verification.capillary import static_sphere

    jump, speed = static_sphere(1e-3, **{"domain.dx": 4e-5})
    assert abs(jump.measured / jump.reference - 1) < 0.10, jump.measured / jump.reference
    assert speed.measured < 0.5, speed.measured


def test_the_pole_ring_is_pushed_back_toward_its_place():
    """The liquid ring on the axis at the sphere's pole (lattice start, R/dx = 15): moved
    radially by +-0.05 dx, the net force on it (pressure, CSF) points back (d a_r / d r < 0,
    measured -1.18e9 1/s^2; the planar drop's top particle: -1.1e9), and its CSF colour
    gradient is along the axis (|n_r| / |n_z| measured 1.4e-17). With the signed neighbour
    weight r_j across the interface the CSF's colour gradient there pointed half as much
    toward the axis as along it, and the pole's curvature, which falls as the ring moves
    out (by half for 0.05 dx), turned that into a push away from its place: d a_r / d r =
    +9.3e8 1/s^2, the rings drifted to the axis and the run ended within 3 ms."""
    sim = Simulation(load_config(CASE))
    s = sim.state
    dx = sim.cfg.domain.dx
    liq = np.flatnonzero(s.phase == LIQUID)
    near = liq[s.x[liq, 0] < dx]
    i = near[np.argmax(s.x[near, 1])]
    x0 = s.x.copy()

    def a_r(dr):
        s.x[:] = x0
        s.x[i, 0] += dr
        sim.compute_rates()
        return sim.acc[i, 0] + sim.acc_st[i, 0]

    e = 0.05 * dx
    stiffness = (a_r(e) - a_r(-e)) / (2 * e)
    s.x[:] = x0
    sim.compute_rates()
    n = sim.colour_gradient[i]
    assert stiffness < -5e8, stiffness
    assert abs(n[0]) < 1e-6 * abs(n[1]), n


@pytest.mark.parametrize("samples", [pytest.param(30, id="3ms", marks=pytest.mark.slow),
                                     pytest.param(15, id="1.5ms")])
def test_the_rings_next_to_the_axis_keep_their_place_in_the_static_sphere(samples):
    """The coarse static sphere (R/dx = 8) to 3 ms (the default tier's twin: to 1.5 ms, the
    same bounds; measured 0.49 dx, 0.062 and 0.35): the fluid rings keep off the axis and
    the liquid settles. The hoop pressure keeps the ordering force of the planar scheme;
    with the hoop over both members' weights the first rings drifted to the axis (the
    smallest r from 0.5 dx to 0.30 dx by 0.6 ms, 0.18 dx by 1.8 ms, speeds up to 1.5
    sqrt(sigma/(rho R)) in the first ms). Measured now (c_g = 30 m/s, the case's): smallest
    r 0.49 dx, the liquid's largest speed from 1 ms 0.062. A known deficit, bounded here:
    the gas ring on the axis just outside each pole (a mass per radian of 4e-14 kg)
    jitters at up to 0.41 sqrt(sigma/(rho R)) (median 0.26), as it does at c_g = 30 m/s
    with the earlier hoop weight V_j^2 r_j (0.45; at 20 m/s that weight gave 0.115 here, but
    an evaporating sphere's mode 2 grew, docs/axisymmetric.md)."""
    sim = _box(drops=True)
    s = sim.state
    fluid = s.phase != BOUNDARY
    u_cap = math.sqrt(sim.cfg.liquid.sigma / (sim.cfg.liquid.rho * 3.2e-4))
    r_min, u_liquid, u_gas = 1.0, 0.0, 0.0
    for k in range(1, samples + 1):
        sim.advance(k * 1e-4)
        r_min = min(r_min, s.x[fluid, 0].min() / 4e-5)
        if k >= 10:
            u = np.hypot(*s.v.T) / u_cap
            u_liquid = max(u_liquid, u[s.phase == LIQUID].max())
            u_gas = max(u_gas, u[s.phase == GAS].max())
    assert r_min > 0.45, r_min
    assert u_liquid < 0.12, u_liquid
    assert u_gas < 0.6, u_gas


def test_the_pressure_force_and_continuity_are_conjugate_up_to_the_axis():
    """The pressure's power and the internal energy's rate cancel to round-off,
    sum_i m_i u_i . a_i + sum_i m_i p_i / rho_i^2 d rho_i/dt = 0, for random velocities and
    pressures on the gas box, the rows beside the axis and their mirror images included
    (walls at p = 0 and at rest, no viscosity, no artificial stress). That is why continuity
    takes u_i + u_j' toward an image (the conjugate of the pressure's signed ring weight):
    with u_i - u_j' the imbalance was 1.6e-3 of the power (measured), all of it beside the axis."""
    d = read_toml(_case_path(CASE))
    d["domain"]["dx"] = 4e-5
    d["droplets"] = []
    d.setdefault("gas", {})["mu"] = 0.0
    d.setdefault("numerics", {}).update(xsph_eps=0.0, artificial_stress_eps=0.0, artificial_stress_eps2=0.0)
    sim = Simulation(from_dict(d))
    s = sim.state
    f = s.phase != BOUNDARY
    rng = np.random.default_rng(5)
    s.v[f] = rng.standard_normal((int(f.sum()), 2))
    s.v[~f] = 0.0
    sim.refresh_neighbours()
    s.p[:] = 0.0
    s.p[f] = 100.0 + 50.0 * rng.standard_normal(int(f.sum()))
    sim.compute_forces()
    sim._kinematics()
    work = s.m[f] * (s.v[f] * sim.acc[f]).sum(axis=1)
    internal = s.m[f] * s.p[f] / s.rho[f] ** 2 * sim.drho[f]
    assert abs(work.sum() + internal.sum()) < 1e-12 * np.abs(work).sum()
    assert (s.x[f, 0] < sim.support).sum() > 20  # the axis rows are in the sum


def _gas_box(geometry="axisymmetric"):
    cfg = load_config({"run": {}}, [f'domain.geometry="{geometry}"', "domain.width=1.2e-3", "domain.height=1.2e-3",
                                    "domain.dx=4e-5", "evaporation.enabled=true", "evaporation.frozen=true",
                                    "evaporation.mass_transfer=false", "evaporation.merge_split=false"])
    return Simulation(cfg)


@pytest.mark.parametrize("field,exact,near_tol", [
    ("r^2", 4.0, 0.06),       # (1/r) d/dr (r d(r^2)/dr) = 4
    ("z^2", 2.0, 0.03),
])
def test_the_ring_laplacian_of_a_quadratic_field(field, exact, near_tol):
    """dT/dt / alpha from the transport pass for T = r^2 or z^2 (times 1e6 K/m^2) in a gas
    box: the axisymmetric Laplacian to round-off beyond 2.6 dx from the axis and from the
    walls; within 6 % / 3 % in the rows next to the axis (measured 5.3 % / 2.1 %: the
    unsigned mid radius toward a mirror image, which conservation asks for)."""
    sim = _gas_box()
    s = sim.state
    r, z = s.x[:, 0], s.x[:, 1] - 0.6e-3
    s.T[:] = 300.0 + 1e6 * (r * r if field == "r^2" else z * z)
    sim.refresh_neighbours()
    sim.compute_transfer()
    cfg = sim.cfg
    alpha = cfg.gas.k / (cfg.gas.rho * cfg.gas.cp)
    dx = cfg.domain.dx
    inner = (s.phase == GAS) & (r < 1.2e-3 - 3 * dx) & (np.abs(z) < 0.6e-3 - 3 * dx)
    near = inner & (r < 2.6 * dx)
    lap = sim.dT / alpha / 1e6
    assert np.abs(lap[inner & ~near] - exact).max() < 1e-9 * exact
    err = np.abs(lap[near] - exact).max() / exact
    assert err < near_tol, err
    # the measure resolves an error of this size: against a reference 1 % off it reads at least 0.5 %
    assert np.abs(lap[near] - 1.01 * exact).max() / exact > 5e-3
    # conservative: the conduction's pair sums cancel over the whole box, walls included
    assert abs(sim.qdot.sum()) < 1e-12 * np.abs(sim.qdot).sum()


@pytest.mark.parametrize("dx,err_max", [(6e-5, 0.02), (4e-5, 0.015)])
def test_the_frozen_sphere_evaporates_at_the_exact_rate_for_its_far_field(dx, err_max):
    """The paper's drop as a frozen sphere (T held at 353 K) in a Dirichlet sphere of 4 R,
    at 50 ms (15 times its diffusion time): the steady rate against 4 pi rho_g D ln(1+B) /
    (1/R - 1/R_inf) within 3 % (the issue's bound) and closer at the paper's dx than
    coarser: measured +1.60 % at dx = 0.06 mm, +1.31 % at 0.04 (the planar frozen drop
    against the 2D law: +1.31 / +0.93 / +0.78 % at 0.06 / 0.04 / 0.03 mm). These are the
    frozen mode without the Shepard filter: with it, the filter's drift of the surface
    particles' volume had taken 0.3-0.5 % off the rate by 50 ms (+1.13 %, +0.85 %), and
    the bound at 0.04 mm was 1.2 %. The vapour budget (liquid + gas vapour + absorbed by the
    far field) to 1e-12."""
    from evapsph.verification.evaporation import frozen_sphere

    check = frozen_sphere(dx, far_field=4.0, t_end=0.05)
    assert abs(check.error) < err_max, check.error
    assert check.passed
    assert abs(check.details["budget"]) < 1e-12
    # the far field took up what the drop gave (steady state)
    assert check.details["absorbed_rate"] == pytest.approx(check.measured, rel=0.01)


def test_the_far_field_is_a_sphere_of_wall_held_at_the_gas_state():
    cfg = load_config("frozen-evaporation-axisymmetric", ["domain.dx=1e-4"])
    sim = Simulation(cfg)
    s = sim.state
    c = np.array([0.0, cfg.droplets[0].y])
    d = np.hypot(*(s.x - c).T)
    R_inf = cfg.domain.far_field_radius
    assert np.all(d[s.phase != BOUNDARY] <= R_inf)
    wall = s.phase == BOUNDARY
    assert np.all(d[wall] > R_inf) and d[wall].max() <= R_inf + sim.layout.n_layers * cfg.domain.dx + 1e-12
    assert np.all(s.T[wall] == cfg.gas.T0) and np.all(s.Y[wall] == cfg.gas.Y0)


def test_the_moving_sphere_keeps_ring_mass_vapour_and_energy_with_merging():
    """A coarse evaporating sphere, moving, with merging made early (below 0.99 of the
    areal m_ref): ring mass, vapour and energy to 1e-12 over 200 steps, merges included
    (measured: 10). Merging below 0.99 (a run merges below 0.5) is a stress test of the
    budgets, not a run to continue."""
    sim = Simulation(load_config(CASE, COARSE + [
        "evaporation.enabled=true", "evaporation.merge_ratio=0.99", "liquid.T0=353.0", "gas.T0=373.0",
        "gas.Y0=0.0"]))
    for _ in range(200):
        sim.step()
    assert sim.merges >= 3, sim.merges
    assert sim.evaporated_mass > 0
    assert abs(sim.mass_error()) < 1e-12
    assert abs(sim.vapour_error()) < 1e-12
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert np.all(sim.state.x[sim.state.phase != BOUNDARY, 0] > 0)


def test_a_sphere_run_writes_its_figures_mirrored_and_its_d2_as_a_sphere(tmp_path):
    """The frozen sphere, coarse and short, through `evapsph.run`: history d^2 is the
    sphere's (d0 of the rings' volume, 2 R within 2 % at R/dx = 5), the rate is the whole body's (kg/s), the
    field figures show the meridian plane mirrored about the axis (r from -R_inf to R_inf)
    and d2.png carries the sphere's law in its far field."""
    import evapsph
    from evapsph.io.plotting import field_image, mirrored
    from figures import assert_figure

    data = evapsph.run("frozen-evaporation-axisymmetric", tmp_path / "r", overrides=[
        "domain.dx=6e-5", "domain.width=1.5e-3", "domain.height=3e-3", "domain.far_field_radius=1.5e-3",
        "droplets.0.y=1.5e-3", "run.output_interval=5e-3", "output.vtk=false"], end_time=1e-2)
    h = data.history
    f0 = data.frame(0)
    liq = f0["phase"] == LIQUID
    volume = 2 * math.pi * float((f0["m"][liq] / data.config.liquid.rho).sum())  # the rings' volume
    assert math.sqrt(h["d2"][0]) == pytest.approx(2 * (3 * volume / (4 * math.pi)) ** (1 / 3), rel=1e-12)
    assert math.sqrt(h["d2"][0]) == pytest.approx(6e-4, rel=0.02)
    assert h["d2"][-1] < h["d2"][0]
    # the whole sphere's rate, against the exact one for its far field (coarse, not yet steady: 20 %)
    from evapsph.theory import solutions as th
    from evapsph.physics.saturation import Saturation

    cfg = data.config
    ref = th.rate_sphere(3e-4, 1.5e-3, cfg.gas.rho, cfg.gas.D, float(Saturation.from_config(cfg)(353.0)))
    assert h["evaporation_rate"][-1] == pytest.approx(ref, rel=0.2)
    for name in ("phase.png", "temperature.png", "vapour.png", "gas_mass.png", "d2.png"):
        assert_figure(tmp_path / "r" / "figures" / name)
    f = data.frame(-1)
    img, extent = field_image(mirrored(f), f["Y"].tolist() * 2)
    assert extent[0] == pytest.approx(-extent[1], rel=0.05) and extent[1] > 1.5
    assert np.isfinite(img).mean() > 0.5


def test_the_frozen_sphere_keeps_vapour_and_energy_over_thousands_of_steps():
    """The frozen sphere with conduction and the latent-heat sink on (coarse, far field
    2.5 mm): 2000 steps, the vapour and energy budgets (the far field's uptake tallied) to
    1e-12, and the liquid cools."""
    sim = Simulation(load_config("frozen-evaporation-axisymmetric", [
        "domain.dx=1e-4", "domain.width=2.5e-3", "domain.height=5e-3", "domain.far_field_radius=2.5e-3",
        "droplets.0.y=2.5e-3", "evaporation.heat_transfer=true", "evaporation.acceleration=1"]))
    T0 = sim.state.T[sim.state.phase == LIQUID].mean()
    for _ in range(2000):
        sim.step()
    assert sim.evaporated_mass > 0 and sim.wall_heat != 0
    assert abs(sim.vapour_error()) < 1e-12
    assert abs(sim.energy_total() / sim.energy0 - 1) < 1e-12
    assert sim.state.T[sim.state.phase == LIQUID].mean() < T0 - 0.1


@pytest.fixture(scope="module")
def oscillating_sphere_check():
    from evapsph.verification.capillary import oscillating_sphere

    (check,) = oscillating_sphere(3e-3)
    return check


@pytest.mark.slow
@pytest.mark.xdist_group("oscillating_sphere")
def test_the_sphere_oscillates_at_lambs_period(oscillating_sphere_check):
    """Mode 2 of a sphere at R/dx = 15 (0.05 m/s at the surface, 3 ms): the period within
    10 % of Lamb's 1.353 ms, the issue's first criterion, by the crossings and by the fit
    (measured -4.1 % and -4.0 %). With the hoop weight V_j^2 r_j the deficit was -12.4 % and
    -10.9 %, near the -11.9 % that the liquid lattice's shear modulus predicts
    (theory.lattice.mode2_period_ratio_sphere, still computed and recorded): the spurious
    force p grad V / (rho V) of that weight stiffened the rings' radial motion
    (physics.axisymmetric), and what is left of the lattice's deficit is smaller."""
    c = oscillating_sphere_check
    lamb = c.details["lamb_period"]
    assert c.details["lattice_predicted_period_error"] == pytest.approx(-0.119, abs=0.001)
    measured = c.measured / lamb - 1
    assert np.isfinite(measured) and abs(measured) < 0.10, measured
    assert c.passed
    assert abs(c.details["fit_period"] / lamb - 1) < 0.10, c.details


@pytest.mark.slow
@pytest.mark.xdist_group("oscillating_sphere")
def test_the_sphere_oscillation_decays(oscillating_sphere_check):
    """The fitted decay rate at least Lamb's viscous 5 nu / R^2 less 50 % (the scheme adds
    numerical damping; the planar drop's is about 95 1/s, docs/verification.md). Measured:
    147 1/s over 3 ms against Lamb's 56, Lamb's plus 91 (84 with the hoop weight V_j^2 r_j;
    with the signed neighbour weight across the interface the amplitude grew, -4 1/s)."""
    d = oscillating_sphere_check.details
    assert d["fit_decay_rate"] > 0.5 * d["lamb_decay_rate"], d


def test_fast_twin_the_sphere_oscillates_at_lambs_period():
    """Fast twin of test_the_sphere_oscillates_at_lambs_period: mode 2 of the sphere at
    R/dx = 7.5 over 1.6 ms (1.2 periods), the crossings' period within 10 % of Lamb's
    (measured -1.3 %) and the fit's too (-2.1 %), and it decays (fit rate 101 1/s > 0)."""
    from evapsph.verification.capillary import oscillating_sphere

    (c,) = oscillating_sphere(1.6e-3, **{"domain.dx": 4e-5})
    lamb = c.details["lamb_period"]
    assert abs(c.measured / lamb - 1) < 0.10, c.measured / lamb
    assert abs(c.details["fit_period"] / lamb - 1) < 0.10, c.details
    assert c.details["fit_decay_rate"] > 0


@pytest.mark.slow
def test_the_moving_evaporating_sphere_follows_the_quasi_steady_sphere():
    """`single-evaporation-axisymmetric` coarsened (dx = 0.06 mm, far field 4 R, K = 100)
    moving with heat transfer to 0.3 s: the liquid cools monotonically (353 -> 327.9 K),
    d^2 falls monotonically, and from 0.2 s on the evaporation rate is the exact
    quasi-steady rate of a sphere in its far field, 4 pi rho_g D ln(1 + B) / (1/R - 1/R_inf),
    at its own interface Y within 5 % (measured -4.8 to -3.5 %, -1.2 to -2.3 % with the hoop
    weight V_j^2 r_j; at the case's resolution, dx = 0.04 mm in 10 R: -2.5 % at 0.5 s, within
    1.3 % from 0.75 s). At c_g = 20 m/s: in this 4 R far field at the case's 30 m/s a gas
    ring next to the axis is pushed through the far field's wall within 4 ms (the vapour
    raises the gas's pressure above the wall's p_r; a known deficit, docs/axisymmetric.md)."""
    from moving_sphere import assert_cools_shrinks_and_follows_the_sphere, sphere_rows

    cfg = load_config("single-evaporation-axisymmetric",
                      ["domain.dx=6e-5", "domain.width=1.62e-3", "domain.height=3.24e-3", "droplets.0.y=1.62e-3",
                       "domain.far_field_radius=1.2e-3", "numerics.sound_speed_gas=20"])
    rows = sphere_rows(cfg, 12, 0.025)
    assert rows[-1]["liquid_T_mean"] < 330.0
    assert_cools_shrinks_and_follows_the_sphere(cfg, rows, 7, 0.05)


def test_fast_twin_the_moving_evaporating_sphere_follows_the_quasi_steady_sphere():
    """Fast twin of test_the_moving_evaporating_sphere_follows_the_quasi_steady_sphere: the
    same far field of 4 R at dx = 0.08 mm (R/dx = 3.75) to 0.1 s: the liquid cools and d^2
    falls at every sample, and from 0.04 s the rate is the exact quasi-steady sphere's at
    its own interface Y within 15 % (measured -10.9 to -12.6 %: coarse; -3.5 to -4.8 % at
    dx = 0.06 mm from 0.2 s)."""
    from moving_sphere import assert_cools_shrinks_and_follows_the_sphere, sphere_rows

    cfg = load_config("single-evaporation-axisymmetric",
                      ["domain.dx=8e-5", "domain.width=1.6e-3", "domain.height=3.2e-3", "droplets.0.y=1.6e-3",
                       "domain.far_field_radius=1.2e-3", "numerics.sound_speed_gas=20"])
    assert_cools_shrinks_and_follows_the_sphere(cfg, sphere_rows(cfg, 5, 0.02), 1, 0.15)


def test_two_spheres_evaporate_as_the_capacity_of_their_cylinder_predicts():
    """Two spheres on the axis at C = 2 in a closed cylinder, frozen transport at 353 K: each
    one's steady rate over the single sphere's in the same cylinder against the ratio of
    capacities from an independent finite-volume Laplace solve (ln(1 - Y) is harmonic with
    Stefan flow). Measured 0.9240 against 0.9252 (walls at the box's edge) and 0.9226 (half
    a dx beyond it); unbounded, the two spheres would give 0.8026 (Kelvin's images)."""
    from laplace_fd import capacity

    from evapsph.theory.solutions import two_sphere_rate_ratio

    base = ["evaporation.frozen=true", "evaporation.heat_transfer=false", "drop_row.margin=6e-4"]
    rates = {}
    for tag, sets in (("pair", ["drop_row.spacing_ratio=2"]),
                      ("one", ["drop_row.count=1", "drop_row.box_spacing_ratio=2"])):
        sim = Simulation(load_config("interacting-evaporation-axisymmetric", base + sets))
        s = sim.state
        zc = 0.5 * sim.cfg.domain.height
        sim.advance(0.04)
        m1, t1 = s.m[s.phase == LIQUID].sum(), sim.t
        top1 = s.m[(s.phase == LIQUID) & (s.x[:, 1] > zc)].sum()
        sim.advance(0.05)
        L = s.phase == LIQUID
        rates[tag] = (m1 - s.m[L].sum()) / (sim.t - t1) / len(sim.cfg.droplets)
        if tag == "pair":  # the two spheres evaporate alike
            assert (top1 - s.m[L & (s.x[:, 1] > zc)].sum()) / (m1 - s.m[L].sum()) == pytest.approx(0.5, abs=1e-9)
    W, H = sim.cfg.domain.width, sim.cfg.domain.height
    R = sim.cfg.droplets[0].radius
    fd = capacity(W, H, [0.5 * H - 2 * R, 0.5 * H + 2 * R], R, R / 40) / 2 / capacity(W, H, [0.5 * H], R, R / 40)
    ratio = rates["pair"] / rates["one"]
    assert ratio == pytest.approx(fd, abs=0.01)
    assert ratio > two_sphere_rate_ratio(2.0) + 0.1  # the cylinder, not free space, sets it


def _sphere_with_rings_that_lost_area():
    sim = Simulation(load_config(CASE, ["domain.dx=4e-5"]))
    s = sim.state
    c = sim.cfg.droplets[0]
    dx = sim.cfg.domain.dx
    d = np.hypot(s.x[:, 0] - c.x, s.x[:, 1] - c.y)
    s.m[(s.phase == LIQUID) & (d > c.radius - 1.5 * dx)] *= 0.7
    s.m[(s.phase == GAS) & (d < c.radius + 1.5 * dx)] *= 1.3
    s.M[:] = s.m * s.Y
    return sim, math.sqrt(sim.cfg.liquid.sigma / (sim.cfg.liquid.rho * c.radius))


def _rms_liquid_speed(sim, u_cap):
    s = sim.state
    L = s.phase == LIQUID
    return math.sqrt((s.m[L] * (s.v[L] ** 2).sum(1)).sum() / s.m[L].sum()) / u_cap


@pytest.mark.parametrize("samples, bound", [pytest.param(24, 0.05, id="6ms", marks=pytest.mark.slow),
                                            pytest.param(12, 0.06, id="3ms")])
def test_a_sphere_whose_surface_rings_lost_area_settles(samples, bound):
    """What evaporation does to the rings, imposed at once on the sphere at rest (R/dx = 7.5,
    the evaporating case's): the liquid rings within 1.5 dx of the surface at 0.7 of their
    mass (so of their area), the gas rings there at 1.3. The liquid's rms speed over the last
    four samples stays below the bound (the default tier's twin: to 3 ms, below 0.06, measured
    0.026-0.047, falling from 0.11 at 0.75 ms); from 5 to 6 ms below 0.05 sqrt(sigma/(rho R))
    (measured 0.022-0.033; the planar drop with
    the same start: 0.009-0.010). With the hoop weight V_j^2 r_j it broke up within 1 ms (and at
    0.9 / 1.1 kept 0.06-0.11): its spurious force p grad V / (rho V) pushed toward the
    larger rings (physics.axisymmetric)."""
    sim, u_cap = _sphere_with_rings_that_lost_area()
    rms = []
    for k in range(1, samples + 1):
        sim.advance(k * 2.5e-4)
        rms.append(_rms_liquid_speed(sim, u_cap))
    assert np.all(np.isfinite(rms)) and max(rms[-4:]) < bound, rms


@pytest.mark.parametrize("geometry", ["axisymmetric", "planar"])
def test_walls_that_take_the_fluids_pressure_hold_a_gas_above_p_r_at_rest(geometry):
    """A box of gas at rest, compressed uniformly to 1 % above its reference density (p =
    p_r + 10.8 Pa): with the walls at p_r (the default) the pair's difference p_w - p pulls
    the first rows toward the walls; with ``wall_pressure = "fluid"`` (Adami, Hu & Adams 2012)
    the walls push back with the gas's own pressure. Largest speed after 200 steps:
    measured 0.22 / 0.060 m/s at p_r (axisymmetric / planar) against 3e-13 / 3e-13."""
    from evapsph.physics.equation_of_state import update_pressure

    speeds = {}
    for wall in ("reference", "fluid"):
        sim = _box(drops=False, sets=(f"domain.geometry={geometry}", f"numerics.wall_pressure={wall}"))
        s = sim.state
        gas = s.phase == GAS
        s.rho[gas] *= 1.01
        update_pressure(s.rho, s.phase, sim.props.rho_ref, sim.props.c, sim.cfg.numerics.p_ref, s.p)
        for _ in range(200):
            sim.step()
        speeds[wall] = float(np.hypot(*s.v[gas].T).max())
    assert speeds["reference"] > 1e-3, speeds
    assert speeds["fluid"] < 1e-3 * speeds["reference"], speeds
