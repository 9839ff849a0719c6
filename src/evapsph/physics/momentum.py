"""Momentum, paper eq. (4), in the inter-particle-averaged form for large density
ratios (Hu & Adams), docs/model.md section 4:

    du_i/dt = (1/m_i) sum_j (V_i^2 + V_j^2) [ -p~_ij grad_i W_ij + mu~_ij F_ij u_ij ] + g

    p~_ij  = (rho_j p_i + rho_i p_j) / (rho_i + rho_j)       (density-weighted pressure)
    mu~_ij = 2 mu_i mu_j / (mu_i + mu_j)                       (harmonic viscosity)
    F_ij   = r_ij . grad_i W_ij / (|r_ij|^2 + eta^2),  eta^2 = 0.01 h^2

The pair force is antisymmetric, so momentum is conserved pair by pair.

Pair pressure (``numerics.pressure_average``). The default is Hu & Adams' (2006) volume
form V_i^2 p_i + V_j^2 p_j in place of (V_i^2 + V_j^2) p~_ij. With the density-weighted
p~_ij a gas-liquid pair feels almost only the gas pressure
(p~ = p_g + (rho_g/rho_l) p_l), so nothing keeps gas out of the liquid: measured on the
square drop at the paper's resolution, the drop disintegrates within 1.5 ms at density
ratio 1000 (and at 100), while the volume form keeps it round (max/min radius 1.096 at
3 ms, no gas inside). At density ratio 10 both forms work. ``"density"`` stays available.

Viscous pair term (``numerics.viscosity``). ``"laplacian"`` (default) is eq. 4's
mu~ F_ij u_ij, which dissipates mu |grad u|^2: right for a shear, half of 2 mu e:e for the
irrotational strain of a drop oscillation, and it damps a rigid rotation. ``"full"`` is the
Monaghan-Cleary term along r_ij, (d + 2) mu~ (u_ij . r_ij) grad_i W_ij / (r^2 + eta^2),
which dissipates 2 mu e:e (docs/theory.md; tests/test_viscosity.py). Measured on a mode-2
drop (R/dx = 10, mu_l = 0.01 Pa s): decay rates 255 and 485 1/s against Lamb's 444.

Cross-phase pair pressure (``numerics.cross_phase_pressure``). At rest the liquid sits at
p_g + sigma kappa and the gas at p_g. In the volume form a gas particle next to the liquid
then feels -(V^2/m_g) sum_j p_j grad W, i.e. the Laplace jump sigma kappa over one kernel
width divided by rho_g (4e6 m/s^2 at t = 0 for R = 0.3 mm), which nothing on the gas side
balances: the band's gas is blown outwards and the jump comes out 17-21 % low (``"plain"``,
the paper). ``"balanced"`` (default) uses p_l - sigma kappa_l for the liquid member of a
gas-liquid pair, so that the gas sees the liquid at its own side's pressure, and never less
than the gas member's pressure, so that the pair never attracts: the interface carries no
tension and a liquid particle whose curvature is overestimated (a corner of the square
drop) cannot suck gas into the liquid. The pair force stays antisymmetric (momentum is
exact). The liquid band is then balanced by the CSF with the raw-colour gradient
(:mod:`evapsph.physics.surface_tension`). ``"capillary"`` is the same shift without the limit:
the static drop is as good, but the square drop ends at max/min radius 1.35 with a liquid
particle 3.8 h out of its surface (5 ms, measured).

The background pressure p_r is not inert in this volume-weighted form: a uniform p_r
pushes each particle like a pressure proportional to V^2, i.e. with the negative
stiffness -2 p_r / rho, so a phase is stable only if rho c^2 > 2 p_r. It also keeps the
particles ordered. For the gas (rho_g = 1.2, p_r = 150 Pa) this needs c_g > 15.8 m/s:
measured on a mode-2 drop (then with the density-weighted pair pressure), c_g = 5
and 12 m/s blow up within 2 ms, 15 m/s is marginal, 20 m/s (the default) is stable. Dropping p_r from the momentum equation
instead removes the ordering, and the interface then disorders under the CSF noise.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def pressure_viscous_pair(Vi2, Vj2, rho_i, rho_j, p_i, p_j, mu_t, g, rx, ry, qx, qy,
                          uijx, uijy, eta2, density_weighted, full_stress):
    """Force (times m_i) on i from j: returns (fx, fy); mu_t from :func:`harmonic_mean`.
    The pressure acts along g (qx, qy): (qx, qy) = r_ij for eq. 4's grad_i W_ij, or the
    corrected offset of :mod:`evapsph.physics.gradient_correction`.

    ``density_weighted``: (V_i^2 + V_j^2) p~_ij; otherwise Hu & Adams'
    2006 form V_i^2 p_i + V_j^2 p_j. For a gas-liquid pair the caller passes the liquid's
    pressure as :func:`cross_phase_liquid_pressure` gives it.

    ``full_stress``: the viscous pair term along r_ij, (d + 2) mu~ (u_ij . r_ij) grad_i W /
    (r^2 + eta^2), in place of eq. 4's mu~ F_ij u_ij (``numerics.viscosity = "full"``)."""
    c = Vi2 + Vj2
    if density_weighted:
        pp = c * (rho_j * p_i + rho_i * p_j) / (rho_i + rho_j)
    else:
        pp = Vi2 * p_i + Vj2 * p_j
    r2 = rx * rx + ry * ry
    if full_stress:
        s = 4.0 * c * mu_t * g * (uijx * rx + uijy * ry) / (r2 + eta2)
        return s * rx - pp * g * qx, s * ry - pp * g * qy
    F = g * r2 / (r2 + eta2)
    return -pp * g * qx + c * mu_t * F * uijx, -pp * g * qy + c * mu_t * F * uijy


@njit(cache=True, inline="always")
def cross_phase_liquid_pressure(p_liquid, sigma_kappa, p_gas, limited):
    """The liquid pressure a gas-liquid pair uses: p_l - sigma kappa_l, at least p_g if ``limited``."""
    p = p_liquid - sigma_kappa
    return max(p, p_gas) if limited else p


def harmonic_mean(a, b):
    """2ab/(a+b), 0 if both vanish: mu~_ij per pair of phases (a 3 x 3 table)."""
    return 2.0 * a * b / (a + b) if a + b > 0 else 0.0


def pair_table(values):
    """Harmonic means of a per-phase viscosity for every pair of phases; a pair with a wall
    takes its fluid member's (a no-slip wall of the fluid that touches it: a pool's liquid
    on its walls; the walls' own entry, the gas's, is the wall-wall pair's)."""
    import numpy as np

    from evapsph.physics.phases import BOUNDARY

    n = len(values)

    def of(a, b):
        if b == BOUNDARY and a != BOUNDARY:
            b = a
        elif a == BOUNDARY and b != BOUNDARY:
            a = b
        return harmonic_mean(values[a], values[b])

    return np.array([[of(a, b) for b in range(n)] for a in range(n)])
