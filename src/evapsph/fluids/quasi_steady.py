"""The quasi-steady evaporation constant of a drop in stagnant gas, with the properties
of the named fluids at a reference state: the estimate a variable-property run is read
against.

The drop sits at its wet bulb T_s, where the heat conducted in is all spent on
vaporisation (no convection, Nu = Sh = 2; Abramzon & Sirignano 1989 without their film
corrections):

    B_M = (Y_s - Y_inf) / (1 - Y_s),       B_T = c_p,v (T_inf - T_s) / h_v(T_s),
    1 + B_T = (1 + B_M)^phi,               phi = (c_p,v / c_p) / Le,  Le = k / (rho c_p D),
    K = d(d^2)/dt = -8 rho D ln(1 + B_M) / rho_l.

The gas properties are those of the vapour-gas mixture at the 1/3 rule's reference state
(Hubbard, Denny & Mills 1975): T_r = T_s + (T_inf - T_s) / 3, Y_r = Y_s + (Y_inf - Y_s) / 3.
The mixture rules: rho = p M / (R_u T_r) with M = 1 / (Y_r / M_v + (1 - Y_r) / M_a) (ideal
gas); c_p, k and mu mass-fraction weighted; D from Fuller's correlation at T_r and p. The
vapour's own properties are taken at T_r and its partial pressure X_r p, the carrier's at
T_r and p. Y_s comes from the library's vapour pressure, X_s = p_sat(T_s) / p.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from evapsph.fluids import library

R_U = 8.314462618  # J/(mol K)


@dataclass
class Estimate:
    T_s: float        # wet-bulb surface temperature [K]
    Y_s: float        # surface vapour mass fraction
    B_M: float        # Spalding mass-transfer number
    B_T: float        # Spalding heat-transfer number
    K: float          # evaporation constant -d(d^2)/dt [m^2/s]
    T_r: float        # the reference state's temperature [K] and vapour fraction
    Y_r: float
    rho: float        # the mixture's density, c_p, k, D at the reference state
    cp: float
    k: float
    D: float
    rho_l: float      # the liquid's density at T_s

    @property
    def K_mm2_s(self) -> float:
        return self.K * 1e6


def _mass_fraction(X: float, M_v: float, M_a: float) -> float:
    return X * M_v / (X * M_v + (1.0 - X) * M_a)


def _mole_fraction(Y: float, M_v: float, M_a: float) -> float:
    return (Y / M_v) / (Y / M_v + (1.0 - Y) / M_a)


def reference_state(liquid: str, gas: str, T_s: float, T_inf: float, p: float, Y_inf: float = 0.0,
                    rule: float = 1.0 / 3.0) -> tuple[Estimate, float]:
    """The estimate's quantities at a surface temperature T_s, and the residual
    ln(1 + B_T) - phi ln(1 + B_M) of the wet-bulb balance (zero at the wet bulb)."""
    lq, gs = library.canonical_name(liquid), library.canonical_name(gas)
    M_v, M_a = library.molar_mass(lq), library.molar_mass(gs)
    X_s = min(library.vapour_pressure(lq, T_s) / p, 1.0 - 1e-12)
    Y_s = _mass_fraction(X_s, M_v, M_a)
    T_r = T_s + rule * (T_inf - T_s)
    Y_r = Y_s + rule * (Y_inf - Y_s)
    X_r = _mole_fraction(Y_r, M_v, M_a)
    p_v = max(X_r * p, 1.0)
    cp_v = library.props("C", lq, "T", T_r, "P", p_v)
    k_v = library.props("L", lq, "T", T_r, "P", p_v)
    cp_a = library.props("C", gs, "T", T_r, "P", p)
    k_a = library.props("L", gs, "T", T_r, "P", p)
    cp = Y_r * cp_v + (1.0 - Y_r) * cp_a
    k = Y_r * k_v + (1.0 - Y_r) * k_a
    M = 1.0 / (Y_r / M_v + (1.0 - Y_r) / M_a)
    rho = p * M / (R_U * T_r)
    D = library.pair_diffusivity(lq, gs, T_r, p, M_v, M_a)
    B_M = (Y_s - Y_inf) / (1.0 - Y_s)
    B_T = cp_v * (T_inf - T_s) / library.latent_heat(lq, T_s)
    phi = (cp_v / cp) * rho * cp * D / k
    rho_l = library.props("D", lq, "T", T_s, "Q", 0)
    K = 8.0 * rho * D * math.log1p(B_M) / rho_l
    est = Estimate(T_s, Y_s, B_M, B_T, K, T_r, Y_r, rho, cp, k, D, rho_l)
    return est, math.log1p(B_T) - phi * math.log1p(B_M)


def evaporation_constant(liquid: str, gas: str, T_inf: float, p: float, Y_inf: float = 0.0,
                         rule: float = 1.0 / 3.0) -> Estimate:
    """The quasi-steady estimate at the wet bulb (the root of the balance between the
    liquid's lowest temperature and its boiling point at p, or 1 K below T_inf)."""
    lq = library.canonical_name(liquid)
    T_sat = library.saturation_temperature(lq, p)
    hi = min(T_inf, T_sat if T_sat is not None else library.critical_point(lq)[0]) - 0.05
    lo = library.props("Tmin", lq) + 0.5

    def residual(T):
        return reference_state(liquid, gas, T, T_inf, p, Y_inf, rule)[1]

    T_s = brentq(residual, lo, hi, xtol=1e-9)
    return reference_state(liquid, gas, T_s, T_inf, p, Y_inf, rule)[0]
