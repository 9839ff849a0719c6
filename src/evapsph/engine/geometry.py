"""Initial particle layouts: a lattice filling the box, drops cut out of it, and the
fixed wall layers around it (docs/model.md section 8).

``domain.lattice = "square"``: particles at the centres of a square lattice of spacing dx,
each with the volume dx^2 and the mass rho0 dx^2. ``"hexagonal"``: rows of a triangular
lattice with the same area per particle (nearest neighbours 1.075 dx apart, rows 0.931 dx
apart), its spacings stretched by less than half a spacing over the box so that it fills
the box exactly; each particle carries that cell's area (within a few per cent of dx^2).
A drop claims the lattice sites inside its shape, a pool (``liquid_depth``) those below its
surface; the walls are the sites outside the box,
at least ``boundary_layers`` dx deep on every side.

Why a choice of lattice: under a uniform pressure p the pair pressure of eq. 4 makes the
arrangement an elastic solid (:mod:`evapsph.theory.lattice`). For the hyperbolic kernel at
h = 1.3 dx its shear modulus is 0.235 p on the square lattice for a pure shear along its
axes and 0.070 p along its diagonals, against 0.030 p in any direction on the hexagonal
lattice. A drop's mode-2 oscillation strains the liquid homogeneously, so that modulus adds
to the capillary stiffness: on the square lattice the period comes out 11 % short, on the
hexagonal 2.2 % (R/dx = 10) to 4.3 % (R/dx = 15). The hexagonal lattice is softer everywhere, and its static drop has about
4x the spurious speed, so the square lattice (the paper's) stays the default
(docs/verification.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from evapsph.config import Config, Droplet
from evapsph.physics.equation_of_state import density_for_pressure
from evapsph.physics.kernels import KERNEL_IDS, SUPPORT
from evapsph.theory.lattice import hexagonal_spacing
from evapsph.theory.sound_speeds import sound_speeds
from evapsph.engine.state import BOUNDARY, GAS, LIQUID, Particles


@dataclass
class Layout:
    n_layers: int
    lo: np.ndarray  # bounding box of all particles, walls included
    hi: np.ndarray
    cell_area: float  # area per particle of the initial lattice (dx^2 on the square one)


def wall_layers(cfg: Config) -> int:
    """Number of wall layers: as configured, or enough to cover the kernel support (>= 3)."""
    if cfg.domain.boundary_layers:
        return cfg.domain.boundary_layers
    support = SUPPORT[KERNEL_IDS[cfg.numerics.kernel]] * cfg.h
    return max(3, math.ceil(support / cfg.domain.dx - 1e-9))


def lattice(nx: int, ny: int, dx: float, pad: int = 0) -> np.ndarray:
    """Cell-centred lattice points, ``pad`` extra rows on every side."""
    i = np.arange(-pad, nx + pad)
    j = np.arange(-pad, ny + pad)
    X, Y = np.meshgrid((i + 0.5) * dx, (j + 0.5) * dx, indexing="xy")
    return np.column_stack([X.ravel(), Y.ravel()])


def hexagonal_lattice(width: float, height: float, dx: float, depth: float) -> tuple[np.ndarray, float]:
    """Rows of a triangular lattice with about dx^2 per particle, fitted to the box
    [0, width] x [0, height] (whole columns, an even number of rows) and continued at least
    ``depth`` beyond it on every side; returns the points and the area per particle.
    Alternate rows are offset by a quarter and three quarters of a spacing, so the
    lattice is symmetric about each wall."""
    ax0 = hexagonal_spacing(dx)
    ay0 = dx * dx / ax0
    nx = max(1, round(width / ax0))
    ny = max(2, 2 * round(height / (2.0 * ay0)))
    ax, ay = width / nx, height / ny
    px, py = math.ceil(depth / ax), math.ceil(depth / ay)
    px += px % 2  # keep the row parity of the box's first row
    py += py % 2
    I, J = np.meshgrid(np.arange(-px, nx + px), np.arange(-py, ny + py), indexing="xy")
    pts = np.column_stack([((I + 0.25 + 0.5 * (J % 2)) * ax).ravel(), ((J + 0.5) * ay).ravel()])
    return pts, ax * ay


def inside(drop: Droplet, pts: np.ndarray) -> np.ndarray:
    dx = pts[:, 0] - drop.x
    dy = pts[:, 1] - drop.y
    if drop.shape == "circle":
        return dx * dx + dy * dy < drop.radius**2
    a = 0.5 * drop.side
    return (np.abs(dx) < a) & (np.abs(dy) < a)


def mode_velocity(drop: Droplet, pts: np.ndarray) -> np.ndarray:
    """Potential-flow velocity of surface mode n: u_r = A (r/R)^(n-1) cos(n (theta - theta0)),
    u_theta = -A (r/R)^(n-1) sin(n (theta - theta0)), theta0 = ``mode_angle`` (for n = 2,
    theta0 = 0: u = (A/R)(x, -y))."""
    n, A, R = drop.mode, drop.amplitude, drop.equivalent_radius
    rx = pts[:, 0] - drop.x
    ry = pts[:, 1] - drop.y
    r = np.hypot(rx, ry)
    th = np.arctan2(ry, rx)
    fac = A * (r / R) ** (n - 1)
    phase = n * (th - np.radians(drop.mode_angle))
    ur = fac * np.cos(phase)
    ut = -fac * np.sin(phase)
    return np.column_stack([ur * np.cos(th) - ut * np.sin(th), ur * np.sin(th) + ut * np.cos(th)])


def mode2_velocity_axisymmetric(drop: Droplet, pts: np.ndarray) -> np.ndarray:
    """Potential flow of a sphere's axisymmetric mode 2 (phi ~ r^2 P_2(cos theta)):
    u = (A/R) (r, -2 z) about the drop's centre, A the radial speed at the equator;
    divergence-free in 3D, (1/r) d(r u_r)/dr + du_z/dz = 2A/R - 2A/R = 0."""
    A, R = drop.amplitude, drop.equivalent_radius
    return np.column_stack([A / R * (pts[:, 0] - drop.x), -2.0 * A / R * (pts[:, 1] - drop.y)])


def _far_field(cfg: Config, nb: int, pts, phase, rho, v):
    """``[domain] far_field_radius``: the fluid beyond R_inf from the first drop's centre
    becomes wall (Dirichlet at the gas's T0 and Y0, as the box's walls are), and only a
    shell of ``nb`` spacings of it is kept, so the box's walls drop out. With
    ``matched_radius`` R_c the wall starts at R_c instead (physics/far_field.py holds it
    at the outer solution)."""
    R_inf = cfg.domain.matched_radius or cfg.domain.far_field_radius
    c = cfg.droplets[0]
    dist = np.hypot(pts[:, 0] - c.x, pts[:, 1] - c.y)
    phase = np.where((dist > R_inf) & (phase != LIQUID), BOUNDARY, phase)
    rho = np.where(phase == BOUNDARY, cfg.gas.rho, rho)
    keep = (dist <= R_inf + nb * cfg.domain.dx) | (phase == LIQUID)
    return pts[keep], phase[keep], rho[keep], v[keep]


def build_particles(cfg: Config) -> tuple[Particles, Layout]:
    d = cfg.domain
    dx = d.dx
    nx = round(d.width / dx)
    ny = round(d.height / dx)
    nb = wall_layers(cfg)
    if d.lattice == "hexagonal":
        pts, area = hexagonal_lattice(d.width, d.height, dx, nb * dx)
    else:
        pts, area = lattice(nx, ny, dx, pad=nb), dx * dx
    axis = d.geometry == "axisymmetric"
    if axis:
        pts = pts[pts[:, 0] > 0]  # no wall on the axis: the mirror images stand there (neighbours.py)
    in_box = (pts[:, 0] > 0) & (pts[:, 0] < d.width) & (pts[:, 1] > 0) & (pts[:, 1] < d.height)
    phase = np.where(in_box, GAS, BOUNDARY).astype(np.int64)
    n = pts.shape[0]
    rho = np.full(n, cfg.gas.rho)
    v = np.zeros((n, 2))
    num = cfg.numerics
    speeds = sound_speeds(cfg)
    if d.liquid_depth:  # a pool at rest: its flat surface has no Laplace jump
        sel = in_box & (pts[:, 1] < d.liquid_depth)
        phase[sel] = LIQUID
        rho[sel] = density_for_pressure(speeds.p_ref, cfg.liquid.rho, speeds.liquid, speeds.p_ref)
    for drop in cfg.droplets:
        sel = in_box & inside(drop, pts) & (phase != LIQUID)
        phase[sel] = LIQUID
        p0 = speeds.p_ref
        if num.initial_pressure == "laplace" and num.surface_tension:
            p0 += (2.0 if axis else 1.0) * cfg.liquid.sigma / drop.equivalent_radius  # 2 sigma / R for a sphere
        rho[sel] = density_for_pressure(p0, cfg.liquid.rho, speeds.liquid, speeds.p_ref)
        v[sel] = drop.velocity
        if drop.mode > 0 and drop.amplitude > 0:
            v[sel] += mode2_velocity_axisymmetric(drop, pts[sel]) if axis else mode_velocity(drop, pts[sel])
    if d.far_field_radius:
        pts, phase, rho, v = _far_field(cfg, nb, pts, phase, rho, v)
        n = pts.shape[0]
    # fluid first, walls last: keeps the fluid block contiguous for output and loops
    order = np.argsort(phase == BOUNDARY, kind="stable")
    pts, phase, rho, v = pts[order], phase[order], rho[order], v[order]
    m = rho * area
    if axis:
        m = m * pts[:, 0]  # a ring's mass per radian: rho A r (solver.py: the areal mass m / r)
    T = np.where(phase == LIQUID, cfg.liquid.T0, cfg.gas.T0).astype(np.float64)
    gx, gy = d.temperature_gradient
    if gx or gy:
        T += gx * (pts[:, 0] - 0.5 * d.width) + gy * (pts[:, 1] - 0.5 * d.height)
    Y = np.where(phase == LIQUID, 0.0, cfg.gas.Y0).astype(np.float64)
    p = np.empty(n)
    for ph, rref, c in ((GAS, cfg.gas.rho, speeds.gas), (LIQUID, cfg.liquid.rho, speeds.liquid)):
        sel = phase == ph
        p[sel] = c * c * (rho[sel] - rref) + speeds.p_ref
    p[phase == BOUNDARY] = speeds.p_ref
    parts = Particles(x=pts.copy(), v=v, rho=rho, m=m, p=p, phase=phase, T=T, Y=Y, M=m * Y)
    lo = pts.min(axis=0) - 1.5 * dx  # on the square lattice -(nb + 1) dx, as before
    hi = pts.max(axis=0) + 1.5 * dx
    return parts, Layout(n_layers=nb, lo=lo, hi=hi, cell_area=area)


def mirror_map(x: np.ndarray, phase: np.ndarray, width: float, height: float, dx: float,
               sides: str = "x") -> np.ndarray:
    """For each wall particle beyond the ``sides`` ("x": left/right, "y": bottom/top,
    "xy": all) the index of the particle at its mirror image (-1 elsewhere). A wall that
    copies T and Y from its image is a zero-flux (symmetry) boundary for the transport
    pass; the others stay Dirichlet. Used by the 1D verification problems."""
    key = {tuple(np.round(p / dx * 2).astype(np.int64)): i for i, p in enumerate(x)}
    out = np.full(x.shape[0], -1, np.int64)
    for i in np.flatnonzero(phase == BOUNDARY):
        px, py = x[i]
        mx, my = px, py
        if "x" in sides:
            mx = -px if px < 0 else (2 * width - px if px > width else px)
        if "y" in sides:
            my = -py if py < 0 else (2 * height - py if py > height else py)
        if (mx, my) != (px, py):
            out[i] = key.get(tuple(np.round(np.array([mx, my]) / dx * 2).astype(np.int64)), -1)
    return out
