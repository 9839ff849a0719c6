"""Initial particle layouts: a lattice filling the box, drops cut out of it, and the
fixed wall layers around it (physics.md section 8).

Particles sit at the centres of a square lattice of spacing dx, so each carries the
volume dx^2 and mass rho0 dx^2. A drop claims the lattice sites inside its shape; the
walls are ``boundary_layers`` rows of sites outside the box on every side.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .config import Config, Droplet
from .equation_of_state import density_for_pressure
from .kernels import KERNEL_IDS, SUPPORT
from .state import BOUNDARY, GAS, LIQUID, Particles


@dataclass
class Layout:
    n_layers: int
    lo: np.ndarray  # bounding box of all particles, walls included
    hi: np.ndarray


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


def inside(drop: Droplet, pts: np.ndarray) -> np.ndarray:
    dx = pts[:, 0] - drop.x
    dy = pts[:, 1] - drop.y
    if drop.shape == "circle":
        return dx * dx + dy * dy < drop.radius**2
    a = 0.5 * drop.side
    return (np.abs(dx) < a) & (np.abs(dy) < a)


def mode_velocity(drop: Droplet, pts: np.ndarray) -> np.ndarray:
    """Potential-flow velocity of surface mode n: u_r = A (r/R)^(n-1) cos(n theta),
    u_theta = -A (r/R)^(n-1) sin(n theta) (for n = 2: u = (A/R)(x, -y))."""
    n, A, R = drop.mode, drop.amplitude, drop.equivalent_radius
    rx = pts[:, 0] - drop.x
    ry = pts[:, 1] - drop.y
    r = np.hypot(rx, ry)
    th = np.arctan2(ry, rx)
    fac = A * (r / R) ** (n - 1)
    ur = fac * np.cos(n * th)
    ut = -fac * np.sin(n * th)
    return np.column_stack([ur * np.cos(th) - ut * np.sin(th), ur * np.sin(th) + ut * np.cos(th)])


def build_particles(cfg: Config) -> tuple[Particles, Layout]:
    d = cfg.domain
    dx = d.dx
    nx = round(d.width / dx)
    ny = round(d.height / dx)
    nb = wall_layers(cfg)
    pts = lattice(nx, ny, dx, pad=nb)
    in_box = (pts[:, 0] > 0) & (pts[:, 0] < d.width) & (pts[:, 1] > 0) & (pts[:, 1] < d.height)
    phase = np.where(in_box, GAS, BOUNDARY).astype(np.int64)
    n = pts.shape[0]
    rho = np.full(n, cfg.gas.rho)
    v = np.zeros((n, 2))
    num = cfg.numerics
    for drop in cfg.droplets:
        sel = in_box & inside(drop, pts) & (phase != LIQUID)
        phase[sel] = LIQUID
        p0 = num.p_ref
        if num.initial_pressure == "laplace" and num.surface_tension:
            p0 += cfg.liquid.sigma / drop.equivalent_radius
        rho[sel] = density_for_pressure(p0, cfg.liquid.rho, num.sound_speed_liquid, num.p_ref)
        v[sel] = drop.velocity
        if drop.mode > 0 and drop.amplitude > 0:
            v[sel] += mode_velocity(drop, pts[sel])
    # fluid first, walls last: keeps the fluid block contiguous for output and loops
    order = np.argsort(phase == BOUNDARY, kind="stable")
    pts, phase, rho, v = pts[order], phase[order], rho[order], v[order]
    m = rho * dx * dx
    T = np.where(phase == LIQUID, cfg.liquid.T0, cfg.gas.T0).astype(np.float64)
    Y = np.where(phase == LIQUID, 0.0, cfg.gas.Y0).astype(np.float64)
    p = np.empty(n)
    for ph, rref, c in ((GAS, cfg.gas.rho, num.sound_speed_gas), (LIQUID, cfg.liquid.rho, num.sound_speed_liquid)):
        sel = phase == ph
        p[sel] = c * c * (rho[sel] - rref) + num.p_ref
    p[phase == BOUNDARY] = num.p_ref
    parts = Particles(x=pts.copy(), v=v, rho=rho, m=m, p=p, phase=phase, T=T, Y=Y, M=m * Y)
    lo = np.array([-(nb + 1) * dx, -(nb + 1) * dx])
    hi = np.array([d.width + (nb + 1) * dx, d.height + (nb + 1) * dx])
    return parts, Layout(n_layers=nb, lo=lo, hi=hi)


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
