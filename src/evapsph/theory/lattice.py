"""Elasticity of a particle lattice under the pair pressure of eq. (4).

A uniform pressure p acting through the volume-form pair pressure -(V_i^2 + V_j^2) p
grad_i W_ij gives a lattice particle the stress (virial)

    sigma_ab = p V sum_j W'(r_j) r_j,a r_j,b / r_j      (r_j the neighbour offsets)

which tends to -p delta_ab in the continuum, whatever the arrangement. On a lattice the sum
depends on how the lattice is strained: the arrangement responds to a pure shear of strain e
along a direction n with a deviatoric stress (n.sigma.n - t.sigma.t)/2 = G e, an elastic
shear modulus G in proportion to p that the continuum does not have. A drop oscillating in
mode 2 strains its liquid homogeneously, so G adds to the capillary stiffness; that is the
period deficit of the square lattice at h = 1.3 dx (geometry.py, docs/verification.md).

Pure geometry and kernel: no solver state. ``shear_modulus("square", "hyperbolic", 1.3)``
returns G / p.
"""
from __future__ import annotations

import math

import numpy as np

from evapsph.physics.kernels import KERNEL_IDS, kernel_values, normalisation, support_radius
from evapsph.theory.sound_speeds import background_pressure


def hexagonal_spacing(dx: float) -> float:
    """Nearest-neighbour spacing of the triangular lattice with the area dx^2 per site."""
    return dx * math.sqrt(2.0 / math.sqrt(3.0))


def lattice_offsets(kind: str, dx: float, reach: float) -> tuple[np.ndarray, float]:
    """Offsets from one site to every other site within ``reach`` of a square lattice
    (spacing dx) or a triangular ("hexagonal") one with the same area dx^2 per site;
    returns the offsets and the area per site."""
    if kind == "square":
        a1, a2 = np.array([dx, 0.0]), np.array([0.0, dx])
    elif kind == "hexagonal":
        a = hexagonal_spacing(dx)
        a1, a2 = np.array([a, 0.0]), np.array([0.5 * a, 0.5 * math.sqrt(3.0) * a])
    else:
        raise ValueError(f"unknown lattice {kind!r}: use 'square' or 'hexagonal'")
    n = int(math.ceil(reach / (0.5 * dx))) + 2
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
    pts = i.reshape(-1, 1) * a1 + j.reshape(-1, 1) * a2
    r = np.hypot(pts[:, 0], pts[:, 1])
    return pts[(r > 0) & (r < reach)], float(abs(a1[0] * a2[1] - a1[1] * a2[0]))


def pair_pressure_stress(offsets: np.ndarray, area: float, kernel: str, h: float,
                         F: np.ndarray | None = None) -> np.ndarray:
    """sigma / p = V sum_j W'(r_j) r_j r_j / r_j of a site whose neighbours sit at ``offsets``
    mapped by the deformation gradient F (default: none)."""
    kid = KERNEL_IDS[kernel]
    q = offsets if F is None else offsets @ np.asarray(F).T
    r = np.hypot(q[:, 0], q[:, 1])
    _, dw = kernel_values(kid, r, h, normalisation(kid, h))
    V = area * (1.0 if F is None else abs(np.linalg.det(F)))
    return V * np.einsum("k,ka,kb->ab", dw / r, q, q)


def shear_modulus(kind: str, kernel: str, h_factor: float, angle: float = 0.0, strain: float = 1e-4) -> float:
    """G / p of the lattice for a pure shear (stretch 1 + e along ``angle`` degrees from
    the lattice's first axis, 1 / (1 + e) across it), by central differences."""
    dx = 1.0
    h = h_factor * dx
    offsets, area = lattice_offsets(kind, dx, support_radius(KERNEL_IDS[kernel], h) * 1.1)
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    Rm = np.array([[c, -s], [s, c]])
    n, t = Rm[:, 0], Rm[:, 1]

    def deviator(e):
        F = Rm @ np.diag([1.0 + e, 1.0 / (1.0 + e)]) @ Rm.T
        sig = pair_pressure_stress(offsets, area, kernel, h, F)
        return 0.5 * (n @ sig @ n - t @ sig @ t)

    return float((deviator(strain) - deviator(-strain)) / (2.0 * strain))


def mode2_period_ratio(modulus: float, radius: float, sigma: float) -> float:
    """T / T_Rayleigh of a 2D drop's mode 2 when its liquid arrangement has the shear
    modulus ``modulus`` (Pa, G/p from :func:`shear_modulus` times the liquid's pressure).
    The mode strains the liquid homogeneously, x (1 + e), y / (1 + e): the arrangement
    stores G e^2 pi R^2 against the capillary (3/2) pi sigma R e^2, so
    omega^2 / omega_Rayleigh^2 = 1 + 2 G R / (3 sigma). The gas's share is left out."""
    return (1.0 + 2.0 * modulus * radius / (3.0 * sigma)) ** -0.5


def mode2_period_ratio_sphere(modulus: float, radius: float, sigma: float) -> float:
    """T / T_Lamb of a sphere's axisymmetric mode 2 (axisymmetric runs) when the liquid's
    meridian arrangement has the shear modulus ``modulus`` (Pa). The mode strains the liquid
    homogeneously, z (1 + e), r (1 - e/2), whose surface moves by e R P2(cos theta); its
    capillary energy is (l - 1)(l + 2) / (2 (2l + 1)) 4 pi sigma R^2 e^2 = (8/5) pi sigma R^2 e^2
    at l = 2 (the spheroid's area to second order in e). The meridian plane, where the
    lattice lives, sees diag(1 - e/2, 1 + e): an area change (1 + e/4) that the hoop strain
    -e/2 compensates and a pure shear 3e/4, which
    stores G (3e/4)^2 per unit volume over (4/3) pi R^3: (3/4) pi G R^3 e^2. The rings have
    no lattice along the azimuth, and the meridian lattice's response to the area change is
    left out (as is the gas's share), so omega^2 / omega_Lamb^2 = 1 + (15/32) G R / sigma.
    Measured at R/dx = 15 (-11.9 % predicted): -12.4 / -10.9 % (crossings / fit) with the
    hoop weight V_j^2 r_j, but -4.1 / -4.0 % with the kept V_i V_j r_j, whose pressure sum
    is -grad p / rho where the rings' areas change (docs/axisymmetric.md). So the old match
    owed part of itself to that weight's stiffening of the rings' radial motion, and this
    prediction no longer describes the sphere (the two shares not measured apart)."""
    return (1.0 + 15.0 * modulus * radius / (32.0 * sigma)) ** -0.5


def predicted_mode2_error(cfg, radius: float, angle: float = 0.0, lattice: str | None = None,
                          p_ref: float | None = None) -> float:
    """T / T_Rayleigh - 1 that the liquid lattice's modulus predicts for a mode-2 drop of
    ``radius`` under the config ``cfg`` (its lattice, kernel, h/dx, p_r and sigma; ``lattice``
    and ``p_ref`` override the config's): G = (G/p)(p_r + sigma/R) into
    :func:`mode2_period_ratio`; for an axisymmetric config (a sphere, the mode's axis along
    the lattice's z axis) G = (G/p)(p_r + 2 sigma/R) into :func:`mode2_period_ratio_sphere`."""
    sigma = cfg.liquid.sigma
    sphere = cfg.domain.geometry == "axisymmetric"
    p = (background_pressure(cfg) if p_ref is None else p_ref) + (2.0 if sphere else 1.0) * sigma / radius
    G = shear_modulus(lattice or cfg.domain.lattice, cfg.numerics.kernel, cfg.domain.h_factor, angle) * p
    ratio = mode2_period_ratio_sphere if sphere else mode2_period_ratio
    return ratio(G, radius, sigma) - 1
