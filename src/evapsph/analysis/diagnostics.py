"""Scalar diagnostics of a particle state: the columns of ``history.csv`` and the
shape measures that the verification cases check (interface radius, penetration)."""
from __future__ import annotations

import math

import numpy as np

from evapsph.physics.phases import BOUNDARY, GAS, LIQUID

HISTORY_COLUMNS = (
    "t", "flow_time", "step", "dt", "n_liquid", "n_gas", "liquid_mass", "total_mass", "equivalent_radius",
    "kinetic_energy", "max_speed", "liquid_pressure_mean", "gas_pressure_mean",
    "liquid_density_dev", "gas_density_dev", "momentum_x", "momentum_y", "momentum_error",
    "liquid_T_mean", "liquid_T_min", "liquid_T_max", "interface_T_mean", "interface_T_min", "interface_T_max",
    "interface_Y_mean", "evaporation_rate",
    "d2", "absorbed_vapour_mass", "gas_vapour_mass", "energy_total", "mass_error", "merges",
)


def history_row(sim) -> dict[str, float]:
    s = sim.state
    liq = s.phase == LIQUID
    gas = s.phase == GAS
    fluid = s.phase != BOUNDARY
    area = float((s.m[liq] / s.rho[liq]).sum())
    axis = sim.axis
    # axisymmetric: m is a ring's mass per radian, so the extensive sums are 2 pi sum m (SI, the whole body)
    # and the liquid's volume 2 pi sum m / rho gives the sphere-equivalent radius
    ring = 2.0 * math.pi if axis else 1.0
    radius = (1.5 * area) ** (1.0 / 3.0) if axis else math.sqrt(area / math.pi)
    speed2 = (s.v[fluid] ** 2).sum(axis=1)
    mom = ring * sim.fluid_momentum()
    err = sim.momentum_error()
    rho_ref = sim.props.rho_ref
    return {
        "t": sim.t,
        "flow_time": sim.flow_time,
        "step": sim.step_count,
        "dt": sim.dt,
        "n_liquid": int(liq.sum()),
        "n_gas": int(gas.sum()),
        "liquid_mass": ring * float(s.m[liq].sum()),
        "total_mass": ring * float(s.m[fluid].sum()),
        "equivalent_radius": radius,
        "kinetic_energy": ring * float(0.5 * (s.m[fluid] * speed2).sum()),
        "max_speed": float(np.sqrt(speed2.max())) if speed2.size else 0.0,
        "liquid_pressure_mean": float(s.p[liq].mean()) if liq.any() else float("nan"),
        "gas_pressure_mean": float(s.p[gas].mean()) if gas.any() else float("nan"),
        "liquid_density_dev": float(np.abs(s.rho[liq] / rho_ref[LIQUID] - 1).max()) if liq.any() else 0.0,
        "gas_density_dev": float(np.abs(s.rho[gas] / rho_ref[GAS] - 1).max()) if gas.any() else 0.0,
        "momentum_x": float(mom[0]),
        "momentum_y": float(mom[1]),
        "momentum_error": float(np.hypot(*err)),
        **transfer_row(sim, liq),
    }


def equivalent_d2(m_l: float, rho_l: float, axis: bool) -> float:
    """The square of the liquid's mass-equivalent diameter: 4 m_l / (pi rho_l) for planar
    runs (m_l per unit depth), 4 (1.5 m_l / rho_l)^(2/3) for the sphere of an axisymmetric
    run (m_l per radian: V = 2 pi m_l / rho_l, d = 2 (3 V / (4 pi))^(1/3))."""
    return 4.0 * (1.5 * m_l / rho_l) ** (2.0 / 3.0) if axis else 4.0 * m_l / (math.pi * rho_l)


def transfer_row(sim, liq) -> dict[str, float]:
    """The evaporation columns: liquid and interface temperature, rate, d^2 and budgets.

    ``d2`` is the square of the mass-equivalent diameter, d = 2 sqrt(m_l / (pi rho_l)),
    and ``evaporation_rate`` = -sum of the liquid's mdot [kg/(m s)] at this step. The
    interface is the liquid particles with a gas neighbour. Axisymmetric runs: the
    sphere's d = 2 (3 V / (4 pi))^(1/3) with V = 2 pi sum m_l / rho_l, and the rate, the
    vapour masses and the energy for the whole body (2 pi times the sums per radian; kg/s,
    kg, J)."""
    s = sim.state
    axis = sim.axis
    ring = 2.0 * math.pi if axis else 1.0
    m_l = float(s.m[liq].sum())
    T = s.T[liq]
    iface = liq & (sim.interface == 1)
    evap = sim.evaporation
    nan = float("nan")
    return {
        "liquid_T_mean": float(T.mean()) if T.size else nan,
        "liquid_T_min": float(T.min()) if T.size else nan,
        "liquid_T_max": float(T.max()) if T.size else nan,
        "interface_T_mean": float(s.T[iface].mean()) if evap and iface.any() else nan,
        "interface_T_min": float(s.T[iface].min()) if evap and iface.any() else nan,
        "interface_T_max": float(s.T[iface].max()) if evap and iface.any() else nan,
        "interface_Y_mean": float(s.Y[iface].mean()) if evap and iface.any() else nan,
        "evaporation_rate": ring * float(-sim.mdot[liq].sum()),
        "d2": equivalent_d2(m_l, sim.cfg.liquid.rho, axis),
        "absorbed_vapour_mass": ring * sim.absorbed_vapour,
        "gas_vapour_mass": ring * float(s.M[s.phase == GAS].sum()),
        "energy_total": ring * sim.energy_total(),
        "mass_error": sim.mass_error(),
        "merges": sim.merges,
    }


def liquid_centroid(x, phase, m):
    liq = phase == LIQUID
    return (m[liq, None] * x[liq]).sum(axis=0) / m[liq].sum()


def _sector(d, n_bins):
    """Angular sector (0 .. n_bins-1) of offsets ``d`` from a centre; sector k is centred
    on the ray at angle -pi + (k + 1/2) 2 pi / n_bins."""
    return ((np.arctan2(d[:, 1], d[:, 0]) + math.pi) / (2 * math.pi) * n_bins).astype(int) % n_bins


def particle_radii(x, phase, m, dx, n_bins: int = 36, centre=None):
    """Outermost liquid radius in each of ``n_bins`` angular sectors about the centroid
    (plus dx/2, the half-spacing that the outer particle represents). Empty sectors
    give NaN. A coarse measure: on a lattice-cut circle it scatters by about dx/R
    (max/min 1.09-1.15 at R/dx = 7.5-8.5), and one liquid particle that left the surface
    moves its sector outwards."""
    c = liquid_centroid(x, phase, m) if centre is None else np.asarray(centre)
    liq = phase == LIQUID
    d = x[liq] - c
    r = np.hypot(d[:, 0], d[:, 1])
    out = np.full(n_bins, np.nan)
    np.fmax.at(out, _sector(d, n_bins), r + 0.5 * dx)
    return out


def colour_field(points, x, phase, V, h):
    """Shepard-interpolated colour c(p) = sum_j V_j c_j W(p - x_j) / sum_j V_j W(p - x_j)
    at ``points`` (c_j = 1 liquid, 0 otherwise), with the cubic spline of smoothing
    length h: the instrument's own kernel, the same whichever kernel the run used."""
    from scipy.spatial import cKDTree

    from evapsph.physics.kernels import CUBIC, kernel_values, normalisation, support_radius

    pairs = cKDTree(points).sparse_distance_matrix(cKDTree(x), support_radius(CUBIC, h), output_type="coo_matrix")
    w = kernel_values(CUBIC, np.ascontiguousarray(pairs.data, dtype=np.float64), h, normalisation(CUBIC, h))[0]
    w *= V[pairs.col]
    num = np.bincount(pairs.row, w * (phase[pairs.col] == LIQUID), minlength=len(points))
    den = np.bincount(pairs.row, w, minlength=len(points))
    return np.divide(num, den, out=np.zeros(len(points)), where=den > 0)


def interface_radii(x, phase, m, dx, n_bins: int = 36, centre=None, rho=None, h_factor: float = 1.3,
                    level: float = 0.5):
    """Interface radius along ``n_bins`` rays from the liquid centroid, at the centres of
    the sectors of :func:`particle_radii`: the outermost radius where the interpolated
    colour (:func:`colour_field`, h = h_factor dx) falls through ``level``, sampled every
    dx/20 and interpolated linearly. Sub-particle: at R/dx = 8.5 it reads a ring-built
    disc (a relaxed drop's arrangement) as round to 0.02 % and an ellipse's axis ratio to
    0.15 %, and a single liquid particle that left the surface (its own colour stays
    below 1/2) moves it by 0.6 % (tests/test_diagnostics.py). A lattice-cut circle reads
    1.03-1.06 at R/dx = 7.5-10: the contour follows the staircase that the cut leaves.
    Particle volumes m/rho, or dx^2 where ``rho`` is not given. Rays with no crossing
    (and every ray where there is no liquid) give NaN."""
    liq = phase == LIQUID
    if not liq.any():
        return np.full(n_bins, np.nan)
    c = liquid_centroid(x, phase, m) if centre is None else np.asarray(centre)
    h = h_factor * dx
    V = m / rho if rho is not None else np.full(len(m), dx * dx)
    r_out = float(np.hypot(*(x[liq] - c).T).max()) + 2.5 * h
    rs = np.arange(0.0, r_out, dx / 20)
    th = -math.pi + (np.arange(n_bins) + 0.5) * 2 * math.pi / n_bins
    rays = np.column_stack([np.cos(th), np.sin(th)])
    pts = (c + rs[None, :, None] * rays[:, None, :]).reshape(-1, 2)
    col = colour_field(pts, x, phase, V, h).reshape(n_bins, rs.size)
    out = np.full(n_bins, np.nan)
    inside = col >= level
    for k in range(n_bins):
        down = np.flatnonzero(inside[k, :-1] & ~inside[k, 1:])
        if down.size:
            i = down[-1]
            a, b = col[k, i], col[k, i + 1]
            out[k] = rs[i] + (a - level) / (a - b) * (rs[i + 1] - rs[i])
    return out


def roundness(x, phase, m, dx, n_bins: int = 36, rho=None, method: str = "contour") -> float:
    """max/min of the interface radius over ``n_bins`` directions (1 for a circle):
    ``method`` "contour" (:func:`interface_radii`, default) or "particles"
    (:func:`particle_radii`, the outermost particle per sector)."""
    if method == "particles":
        r = particle_radii(x, phase, m, dx, n_bins)
    elif method == "contour":
        r = interface_radii(x, phase, m, dx, n_bins, rho=rho)
    else:
        raise ValueError(f'roundness: method must be "contour" or "particles", not {method!r}')
    return float(np.nanmax(r) / np.nanmin(r))


def gas_penetration(x, phase, m, dx, n_bins: int = 72, centre=None, rho=None) -> float:
    """Deepest gas particle inside the liquid, measured from the interface
    (:func:`interface_radii`) along its ray from the centre (for liquid bodies
    star-shaped about that centre; 0 if none, or if there is no liquid)."""
    if not (phase == LIQUID).any():
        return 0.0
    c = liquid_centroid(x, phase, m) if centre is None else np.asarray(centre)
    r_int = interface_radii(x, phase, m, dx, n_bins, centre=c, rho=rho)
    gas = phase == GAS
    d = x[gas] - c
    r = np.hypot(d[:, 0], d[:, 1])
    depth = r_int[_sector(d, n_bins)] - r
    depth = depth[np.isfinite(depth)]
    return float(max(depth.max(), 0.0)) if depth.size else 0.0


def gas_depths(x, phase, m, dx, rho=None, h_factor: float = 1.3, level: float = 0.5,
               spacing: float | None = None) -> np.ndarray:
    """Depth of each gas particle inside the liquid, for any shape: its distance to the
    gas connected to the outside. The colour (:func:`colour_field`) is sampled on a grid
    of ``spacing`` (dx/10) that covers the liquid with 3 h to spare; the samples below
    ``level`` that connect to the grid's edge are the outside gas; a gas particle in it
    (a dimple or fold of the surface open to the gas) has depth 0, one enclosed by the
    liquid (alone, or in a bubble) the distance from its grid node to the nearest outside
    sample. Unlike :func:`gas_penetration`, which measures along rays from the centroid,
    it does not count the gas beside a tip or in an open dimple as inside. Returns an
    array over the gas particles (in the order of ``phase == GAS``), in metres."""
    from scipy import ndimage

    liq = phase == LIQUID
    gas = phase == GAS
    if not liq.any() or not gas.any():
        return np.zeros(int(gas.sum()))
    h = h_factor * dx
    step = dx / 10 if spacing is None else spacing
    lo = x[liq].min(axis=0) - 3 * h
    hi = x[liq].max(axis=0) + 3 * h
    nx, ny = (np.ceil((hi - lo) / step).astype(int) + 1)
    gx = lo[0] + step * np.arange(nx)
    gy = lo[1] + step * np.arange(ny)
    G = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1).reshape(-1, 2)
    V = m / rho if rho is not None else np.full(len(m), dx * dx)
    low = (colour_field(G, x, phase, V, h) < level).reshape(nx, ny)
    labels, _ = ndimage.label(low)
    edge = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    outside = np.isin(labels, edge[edge > 0])
    dist = ndimage.distance_transform_edt(~outside) * step
    xg = x[gas]
    i = np.rint((xg[:, 0] - lo[0]) / step).astype(int)
    j = np.rint((xg[:, 1] - lo[1]) / step).astype(int)
    ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
    out = np.zeros(xg.shape[0])
    out[ok] = dist[i[ok], j[ok]]
    return out


def meridian_plane(x, phase, m):
    """An axisymmetric state as a planar one: the rings and their mirror images (-r, z)
    across the axis, each with its areal mass m / r (so m / rho is its area), for the
    planar diagnostics (:func:`gas_depths`, :func:`colour_field`)."""
    mirror = x * np.array([-1.0, 1.0])
    areal = m / np.maximum(x[:, 0], 1e-300)
    return np.concatenate([x, mirror]), np.concatenate([phase, phase]), np.concatenate([areal, areal])


def sphere_moment(x, phase, m, zc: float) -> float:
    """The ring-mass moment sum m (z - zc)^2 - r^2 / 2 of the liquid: the signal of an
    axisymmetric drop's mode 2 about z = zc (the Legendre P_2 shape, r^2 P_2(cos theta))."""
    liq = phase == LIQUID
    z = x[liq, 1] - zc
    r = x[liq, 0]
    return float((m[liq] * (z * z - 0.5 * r * r)).sum())


def pressure_jump(x, phase, p, centre, radius, margin):
    """Mean liquid minus mean gas pressure, each over particles at least ``margin`` from
    the interface r = radius (the gas also ``margin`` from the box walls is not
    required: walls are far in the verification cases)."""
    r = np.hypot(x[:, 0] - centre[0], x[:, 1] - centre[1])
    inner = (phase == LIQUID) & (r < radius - margin)
    outer = (phase == GAS) & (r > radius + margin)
    return float(p[inner].mean() - p[outer].mean())


def mode_moment(x, phase, m, n: int, angle: float = 0.0):
    """sum m r^n cos(n (theta - angle)) / sum m of the liquid about its centroid, angle in
    degrees: the signal of a surface mode n with a crest at ``angle`` (n = 2, angle 0:
    I_xx - I_yy)."""
    liq = phase == LIQUID
    c = liquid_centroid(x, phase, m)
    z = ((x[liq, 0] - c[0]) + 1j * (x[liq, 1] - c[1])) * np.exp(-1j * np.radians(angle))
    return float((m[liq] * (z ** n).real).sum() / m[liq].sum())


def nonaffine_displacement(x0, x, select, dx, reach: float = 1.5):
    """Falk & Langer's D^2_min of each selected particle, in units of dx^2: the mean squared
    residual of its neighbours' offsets after the best local affine map from the reference
    positions ``x0`` to ``x``, D^2 = min_F (1/N) sum_j |d_j - F d0_j|^2 / dx^2, over the
    N particles within ``reach`` dx of it in ``x0`` (8 on a square lattice at 1.5 dx).
    Zero while the arrangement only deforms (a strained lattice keeps its neighbours and
    its shear stress); it grows where particles rearrange, which is how a particle lattice
    yields and forgets its stress. Particles keep their index between states (no sort)."""
    from scipy.spatial import cKDTree

    x0 = np.asarray(x0, dtype=float)
    x = np.asarray(x, dtype=float)
    idx = np.flatnonzero(select)
    # every (selected i, neighbour j) pair within reach in x0, self excluded
    near = cKDTree(x0[idx]).sparse_distance_matrix(cKDTree(x0), reach * dx, output_type="ndarray")
    i, j = near["i"], near["j"]
    keep = idx[i] != j
    i, j = i[keep], j[keep]
    d0 = x0[j] - x0[idx[i]]
    d = x[j] - x[idx[i]]
    count = np.bincount(i, minlength=idx.size)

    def per_particle(a, b):  # sum over i's pairs of the outer products a (x) b, (n, 2, 2)
        return np.stack([np.bincount(i, a[:, p] * b[:, q], idx.size) for p in (0, 1) for q in (0, 1)],
                        axis=1).reshape(-1, 2, 2)

    X, Y = per_particle(d0, d0), per_particle(d, d0)
    ok = count >= 3
    F = np.zeros_like(X)
    F[ok] = Y[ok] @ np.linalg.inv(X[ok])  # the best affine map: d ~ F d0
    r = d - np.einsum("kab,kb->ka", F[i], d0)
    out = np.bincount(i, np.sum(r * r, axis=1), idx.size) / np.maximum(count, 1) / (dx * dx)
    out[~ok] = np.nan
    return out
