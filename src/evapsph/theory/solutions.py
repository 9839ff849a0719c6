"""Reference solutions that nobody tuned (docs/theory.md, reference solutions), callable by users
and drawn as lines on the evaporation plots.

Evaporation of a drop in stagnant gas with a Spalding number B = (Y_s - Y_inf)/(1 - Y_s):

* :func:`d2_law_rate`, :func:`d2_law_lifetime` -- the **3D** D^2 law (Turns) that the
  paper compares with: d^2 = d0^2 - K t, K = 8 rho_g D ln(1+B)/rho_l.
* :func:`rate_2d`, :func:`lifetime_2d`, :func:`radius_2d` -- the **2D** quasi-steady law
  for a cylinder inside a Dirichlet circle of radius R_inf, the right reference for a
  2D simulation: mdot' = 2 pi rho_g D ln(1+B) / ln(R_inf/R).
* :func:`conformal_radius_square` -- R_inf of a square Dirichlet box (0.5394 a).
* :func:`rate_sphere`, :func:`lifetime_sphere`, :func:`radius_sphere` -- the **3D**
  quasi-steady sphere inside a Dirichlet sphere of radius R_inf (the D^2 law as R_inf -> inf),
  and the sphere's capillarity: :func:`laplace_jump_sphere`, :func:`lamb_frequency_sphere`,
  :func:`lamb_decay_rate_sphere` (the references of an axisymmetric run).

Why the paper's comparison is 3D theory against a 2D simulation: the paper simulates a
plane (a cylinder of infinite length) but compares with the spherical D^2 law. In 2D
the diffusion field of a cylinder has no steady state in unbounded gas (the logarithm
grows without limit), so the rate depends on the distance to the Dirichlet boundary,
ln(R_inf/R), and d^2 is not linear in time. In the paper's 2.4 mm box the 2D lifetime
is about twice the 3D one (8.40 s against 4.28 s at Y_s = 0.3545).

Also: the wet-bulb temperature, the Stefan tube flux, transient 1D Stefan diffusion, the
thermocapillary flow of two layers (:func:`thermocapillary_layers`),
the contact temperature of two media and the erf profiles.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import erf, erfc

# inner conformal radius of a square of side a about its centre, from the Schwarz-
# Christoffel map of the unit disk f(z) = C int dz / sqrt(1 + z^4): the corner
# a/sqrt(2) = C K, K = int_0^1 dt/sqrt(1 - t^4) = Gamma(1/4)^2 / (4 sqrt(2 pi)), and
# the conformal radius is |f'(0)| = C. (0.59017 a, often quoted, is the square's
# logarithmic capacity: the exterior problem, not a source inside the box.)
SQUARE_CONFORMAL = 1.0 / (math.sqrt(2.0) * math.gamma(0.25) ** 2 / (4.0 * math.sqrt(2.0 * math.pi)))  # 0.53935


def spalding(Y_s: float, Y_inf: float = 0.0) -> float:
    """B = (Y_s - Y_inf) / (1 - Y_s)."""
    return (Y_s - Y_inf) / (1.0 - Y_s)


# --- 3D D^2 law ------------------------------------------------------------------------
def d2_law_rate(rho_l, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """K in d^2 = d0^2 - K t [m^2/s]."""
    return 8.0 * rho_g * D * math.log1p(spalding(Y_s, Y_inf)) / rho_l


def d2_law_lifetime(d0, rho_l, rho_g, D, Y_s, Y_inf=0.0) -> float:
    return d0 * d0 / d2_law_rate(rho_l, rho_g, D, Y_s, Y_inf)


def d2_law(t, d0, rho_l, rho_g, D, Y_s, Y_inf=0.0):
    """d^2(t), clipped at zero."""
    return np.maximum(d0 * d0 - d2_law_rate(rho_l, rho_g, D, Y_s, Y_inf) * np.asarray(t), 0.0)


# --- 2D quasi-steady law -----------------------------------------------------------------
def conformal_radius_square(side: float) -> float:
    """The radius of the Dirichlet circle equivalent to a square of this side."""
    return SQUARE_CONFORMAL * side


def rate_2d(R, R_inf, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """Evaporation rate per unit depth [kg/(m s)] of a cylinder of radius R."""
    return 2.0 * math.pi * rho_g * D * math.log1p(spalding(Y_s, Y_inf)) / math.log(R_inf / R)


def lifetime_2d(R0, R_inf, rho_l, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """t = rho_l R0^2 (2 ln(R_inf/R0) + 1) / (4 rho_g D ln(1+B))."""
    return rho_l * R0 * R0 * (2.0 * math.log(R_inf / R0) + 1.0) / (4.0 * rho_g * D * math.log1p(spalding(Y_s, Y_inf)))


def radius_2d(t, R0, R_inf, rho_l, rho_g, D, Y_s, Y_inf=0.0):
    """R(t) from d/dt [R^2 (ln(R_inf/R) + 1/2)] = -2 rho_g D ln(1+B)/rho_l (0 after the lifetime)."""
    c = 2.0 * rho_g * D * math.log1p(spalding(Y_s, Y_inf)) / rho_l

    def G(R):
        return R * R * (math.log(R_inf / R) + 0.5)

    G0 = G(R0)
    out = []
    for tk in np.atleast_1d(np.asarray(t, dtype=float)):
        target = G0 - c * tk
        out.append(0.0 if target <= 0 else brentq(lambda R: G(R) - target, 1e-12 * R0, R0 * (1 + 1e-12)))
    out = np.array(out)
    return out if np.ndim(t) else float(out[0])


# --- 3D: the sphere (the references of the axisymmetric mode) ----------------------
def laplace_jump_sphere(sigma: float, R: float) -> float:
    """Pressure jump across a spherical interface, 2 sigma / R (the planar drop's is sigma / R)."""
    return 2.0 * sigma / R


def lamb_frequency_sphere(n: int, sigma, rho_l, rho_g, R) -> float:
    """Angular frequency of a drop's mode n in another fluid (Lamb 1932, section 275):
    omega^2 = n (n-1) (n+1) (n+2) sigma / (R^3 ((n+1) rho_l + n rho_g)); n = 2 gives
    24 sigma / (R^3 (3 rho_l + 2 rho_g)), and rho_g = 0 Rayleigh's n (n-1) (n+2) sigma / (rho_l R^3)."""
    return math.sqrt(n * (n - 1) * (n + 1) * (n + 2) * sigma / (R**3 * ((n + 1) * rho_l + n * rho_g)))


def lamb_period_sphere(n: int, sigma, rho_l, rho_g, R) -> float:
    return 2.0 * math.pi / lamb_frequency_sphere(n, sigma, rho_l, rho_g, R)


def lamb_decay_rate_sphere(n: int, nu, R) -> float:
    """Amplitude decay rate of a liquid sphere's mode n by its own viscosity (Lamb 1932,
    section 355): (n-1) (2n+1) nu / R^2, 5 nu / R^2 for n = 2."""
    return (n - 1) * (2 * n + 1) * nu / (R * R)


def rate_sphere(R, R_inf, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """Quasi-steady evaporation rate [kg/s] of a sphere of radius R with Stefan flow inside a
    Dirichlet sphere of radius R_inf: 4 pi rho_g D ln(1+B) / (1/R - 1/R_inf) (R_inf = inf: the
    D^2 law's 2 pi rho_g D d ln(1+B))."""
    return 4.0 * math.pi * rho_g * D * math.log1p(spalding(Y_s, Y_inf)) / (1.0 / R - 1.0 / R_inf)


def two_sphere_rate_ratio(C: float, terms: int = 10000, tol: float = 1e-15) -> float:
    """Quasi-steady evaporation rate of each of two equal spheres whose centres are
    L = 2 C R apart (C = L/d, as the paper's spacing), over an isolated sphere's, in
    unbounded gas. With Stefan flow the vapour flux is rho D grad ln(1 - Y), so ln(1 - Y)
    obeys Laplace's equation for any arrangement and the ratio is that of capacitances:
    the two spheres held at one potential, by Kelvin's images (each sphere's image of the
    other's charges, q' = -q R / s at R^2 / s from its centre). C = 1 (touching) gives
    ln 2; large C gives 1 - 1/(2C) + ..."""
    if C < 1.0:
        raise ValueError(f"spacing ratio C = {C:g} < 1: the spheres overlap")
    L = 2.0 * C  # in units of R
    q, d, total = 1.0, 0.0, 1.0  # the charge at the centre, then its images (distance d from the centre)
    for _ in range(terms):
        s = L - d  # distance of the other sphere's image (mirror of this one) from this centre
        q, d = -q / s, 1.0 / s
        total += q
        if abs(q) < tol * abs(total):
            break
    return total


def lifetime_sphere(R0, R_inf, rho_l, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """t = rho_l R0^2 (1/2 - R0 / (3 R_inf)) / (rho_g D ln(1+B)): the integral of
    rho_l 4 pi R^2 dR/dt = -rate_sphere(R); R_inf = inf gives the D^2 law's lifetime."""
    return rho_l * R0 * R0 * (0.5 - R0 / (3.0 * R_inf)) / (rho_g * D * math.log1p(spalding(Y_s, Y_inf)))


def radius_sphere(t, R0, R_inf, rho_l, rho_g, D, Y_s, Y_inf=0.0):
    """R(t) from d/dt [R^2/2 - R^3/(3 R_inf)] = -rho_g D ln(1+B)/rho_l (0 after the lifetime)."""
    c = rho_g * D * math.log1p(spalding(Y_s, Y_inf)) / rho_l

    def G(R):
        return R * R * (0.5 - R / (3.0 * R_inf))

    G0 = G(R0)
    out = []
    for tk in np.atleast_1d(np.asarray(t, dtype=float)):
        target = G0 - c * tk
        out.append(0.0 if target <= 0 else brentq(lambda R: G(R) - target, 0.0, R0 * (1 + 1e-12), xtol=1e-15 * R0))
    out = np.array(out)
    return out if np.ndim(t) else float(out[0])


# --- surface temperature ---------------------------------------------------------------
def wet_bulb(T_inf, cp_g, h_v, Le, Y_s_of_T, Y_inf=0.0) -> tuple[float, float]:
    """(T_s, Y_s) solving ln(1 + cp_g (T_inf - T_s)/h_v) = ln(1 + B(T_s)) / Le.

    The root is bracketed from T_inf downward in doubling spans (at a small Lewis number
    it lies far below T_inf); ValueError where there is none above 1 K, or where the gas
    is saturated at T_inf (no evaporation to cool the drop)."""
    def f(T):
        return math.log1p(cp_g * (T_inf - T) / h_v) - math.log1p(spalding(Y_s_of_T(T), Y_inf)) / Le

    hi = T_inf - 1e-9
    if f(hi) >= 0.0:
        raise ValueError(f"no wet bulb: the gas at T_inf = {T_inf:g} K is saturated (Y_inf = {Y_inf:g})")
    lo, span = hi, 1.0
    while f(lo) <= 0.0:
        if lo <= 1.0:
            raise ValueError(f"no wet-bulb temperature between 1 K and T_inf = {T_inf:g} K")
        span *= 2.0
        lo = max(T_inf - span, 1.0)
    T_s = brentq(f, lo, hi)
    return T_s, float(Y_s_of_T(T_s))


# --- 1D transport ------------------------------------------------------------------------
def stefan_tube_flux(L, rho_g, D, Y_s, Y_inf=0.0) -> float:
    """Steady vapour flux [kg/(m^2 s)] through stagnant gas of length L."""
    return rho_g * D / L * math.log((1.0 - Y_inf) / (1.0 - Y_s))


def stefan_phi(Y_s, Y_inf=0.0) -> float:
    """phi of transient 1D Stefan diffusion: sqrt(pi) phi exp(phi^2) erfc(-phi) = B."""
    B = spalding(Y_s, Y_inf)
    return brentq(lambda p: math.sqrt(math.pi) * p * math.exp(p * p) * erfc(-p) - B, 0.0, 5.0)


def stefan_transient_flux(t, rho_g, D, Y_s, Y_inf=0.0):
    return rho_g * stefan_phi(Y_s, Y_inf) * np.sqrt(D / np.asarray(t))


def effusivity(k, rho, cp) -> float:
    return math.sqrt(k * rho * cp)


def contact_temperature(T1, e1, T2, e2) -> float:
    """Interface temperature of two semi-infinite media in contact."""
    return (e1 * T1 + e2 * T2) / (e1 + e2)


def contact_profile(x, t, T_far, T_c, alpha):
    """T(x) in one medium: T_c + (T_far - T_c) erf(|x| / (2 sqrt(alpha t)))."""
    return T_c + (T_far - T_c) * erf(np.abs(x) / (2.0 * math.sqrt(alpha * t)))


def diffusion_step(x, t, Y_left, Y_right, D):
    """1D diffusion of a step at x = 0."""
    return 0.5 * (Y_left + Y_right) + 0.5 * (Y_right - Y_left) * erf(np.asarray(x) / (2.0 * math.sqrt(D * t)))


def thermocapillary_layers(s, H_l, H_g, mu_l, mu_g, tau):
    """The steady parallel flow u(s) of two layers in a closed channel driven by a uniform
    surface-tension gradient tau = d sigma / dx along their flat interface (s = 0; the liquid
    in -H_l <= s <= 0 on a wall, the gas in 0 <= s <= H_g under one), away from the channel's
    ends: Stokes flow with no slip on both walls, the tangential stress balance
    mu_g u_g'(0) - mu_l u_l'(0) + tau = 0, continuous u at the interface and no net flux in
    either layer (the ends are closed). Each layer's pressure gradient makes its profile a
    parabola:

        u_l = u_s (1 + 4 s/H_l + 3 s^2/H_l^2),  u_g = u_s (1 - 4 s/H_g + 3 s^2/H_g^2),
        u_s = tau / (4 (mu_l/H_l + mu_g/H_g)),

    the interface moving toward higher sigma at u_s, each layer returning beneath it."""
    s = np.asarray(s, dtype=np.float64)
    u_s = tau / (4.0 * (mu_l / H_l + mu_g / H_g))
    a = np.where(s < 0.0, s / H_l, -s / H_g)
    return u_s * (1.0 + 4.0 * a + 3.0 * a * a)
