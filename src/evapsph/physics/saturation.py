"""Saturation vapour mass fraction at a liquid temperature (docs/model.md section 6).

Clausius-Clapeyron, with the latent heat h_v, the vapour and carrier molar masses M_v,
M_a, the boiling point T_b at the ambient pressure p_atm and the gas pressure p:

    X_s = exp[-(h_v M_v / R_u) (1/T - 1/T_b)] p_atm / p
    Y_s = X_s M_v / (X_s M_v + (1 - X_s) M_a)

Or Antoine's law (``[liquid] saturation = "antoine"``), with its coefficients in the units
they were fitted in (``antoine_A``, ``antoine_B``, ``antoine_C``, the pressure unit, the
logarithm's base and the temperature scale of T + C):

    log_base(p_sat / unit) = A - B / (T + C),    X_s = p_sat / p,

written X_s = (unit / p) exp(A ln(base) - B ln(base) / (T + C')), C' = C - 273.15 for a
fit in degrees Celsius.

Or the property library's vapour-pressure curve of the named liquid
(``saturation = "library"``, docs/fluids.md): ln p_sat tabulated on a uniform grid of 1/T
from the fluid's lowest temperature to 1 K below its critical point (1024 points; ln p_sat
is nearly linear in 1/T, so linear interpolation is close), extrapolated linearly from the
end intervals, X_s = p_sat / p.

The energy equation's latent heat is ``latent_heat`` under the first two laws; under the
library's it is the library's h_v(T), tabulated on the same grid, at each liquid particle's
temperature (the budget sums h_v(T) dm), unless the case types ``latent_heat``.

Liquid particles carry Y_l = Y_s(T_l); it is not evolved. Y_s -> 1 as T -> T_b, where
the quasi-steady model breaks down: Y_s is capped (``evaporation.saturation_cap``,
default 0.95). Water (h_v = 2.3e6 J/kg): Y_s(353 K) = 0.3544, Y_s(321 K) = 0.0747.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from evapsph.physics.phases import LIQUID

R_U = 8.314  # J/(mol K), the value the paper's numbers imply
P_ATM = 101325.0


#: the saturation laws (``[liquid] saturation``)
LAWS = {"clausius-clapeyron": 0, "antoine": 1, "library": 2}
#: the table of laws 0 and 1, which read none
NO_TABLE = np.zeros(0)
#: Antoine's pressure units in Pa
PRESSURE_UNITS = {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6, "atm": P_ATM, "mmHg": P_ATM / 760.0}


class SaturationLaw(NamedTuple):
    """A saturation law as the particle loops take it: the law's id (:data:`LAWS`), the
    latent heat, the molar masses of vapour and carrier, the boiling point, the pressure
    ratio (p_atm / p; Antoine: unit / p; the library: 1 / p), the cap, Antoine's A, B (in
    natural logarithms) and C (kelvin), and the library's table of ln p_sat."""
    law: int
    h_v: float
    M_v: float
    M_a: float
    T_b: float
    p_ratio: float
    cap: float
    A: float
    B: float
    C: float
    table: np.ndarray


@njit(cache=True)
def tabulated(u, table):
    """Linear interpolation in ``table`` = [u_0, 1/du, f_0, f_1, ...] (f on u_0 + k du),
    extrapolated linearly from the end intervals."""
    n = table.size - 2
    s = (u - table[0]) * table[1]
    k = min(max(int(math.floor(s)), 0), n - 2)
    w = s - k
    return (1.0 - w) * table[2 + k] + w * table[3 + k]


@njit(cache=True, inline="always")
def tabulated_held(u, table):
    """:func:`tabulated` held at the grid's ends instead of extrapolated, for a grid in either
    order (the property tables' T rises; the library's 1/T falls)."""
    a = table[0]
    b = table[0] + (table.size - 3) / table[1]
    return tabulated(min(max(u, min(a, b)), max(a, b)), table)


@njit(cache=True, inline="always")
def latent_heat(T, table):
    """h_v(T) from the library's ``table`` on its grid of 1/T, held at the grid's ends: the
    library's curve stops at the critical point, beyond which a linear extrapolation turns
    negative."""
    return tabulated_held(1.0 / T, table)


def make_table(u, f) -> np.ndarray:
    """The ``table`` of :func:`tabulated` for f on the uniform grid u."""
    u = np.asarray(u, dtype=np.float64)
    return np.concatenate(([u[0], (u.size - 1) / (u[-1] - u[0])], np.asarray(f, dtype=np.float64)))


@njit(cache=True)
def mole_fraction(T, sat):
    """Saturation mole fraction X_s of the law ``sat`` (a :class:`SaturationLaw`).
    Clausius-Clapeyron (law 0): ``p_ratio`` = p_atm / p;
    Antoine (law 1): X_s = p_ratio exp(A - B / (T + C)), with ``p_ratio`` = unit / p and A, B
    in natural logarithms; the library (law 2): X_s = p_ratio exp(ln p_sat(T)), ``table`` of
    ln p_sat [Pa] on a uniform grid of 1/T and ``p_ratio`` = 1 / p."""
    law, h_v, M_v, T_b, p_ratio, A, B, C, table = sat.law, sat.h_v, sat.M_v, sat.T_b, sat.p_ratio, sat.A, sat.B, \
        sat.C, sat.table
    if law == 1:
        return math.exp(A - B / (T + C)) * p_ratio
    if law == 2:
        return math.exp(tabulated(1.0 / T, table)) * p_ratio
    return math.exp(-(h_v * M_v / R_U) * (1.0 / T - 1.0 / T_b)) * p_ratio


@njit(cache=True)
def mass_fraction(T, sat):
    """Y_s(T) of the law ``sat`` (a :class:`SaturationLaw`), capped at ``sat.cap``."""
    M_v = sat.M_v
    M_a = sat.M_a
    X = min(mole_fraction(T, sat), 1.0)
    Y = X * M_v / (X * M_v + (1.0 - X) * M_a)
    return min(Y, sat.cap)


@njit(cache=True)
def update_liquid_Y(T, phase, sat, Y):
    """Y_i <- Y_s(T_i) of the law ``sat`` on every liquid particle (step 'Y_s(T_l)' of section 10)."""
    for i in range(T.size):
        if phase[i] == LIQUID:
            Y[i] = mass_fraction(T[i], sat)


@njit(cache=True)
def ramp_liquid_Y(Y, phase, Y0, frac):
    """The surface start-up (theory/start_up.py): the liquid's Y_s moved to
    Y0 + frac (Y_s - Y0), frac = t / t_r < 1."""
    for i in range(Y.size):
        if phase[i] == LIQUID:
            Y[i] = Y0 + frac * (Y[i] - Y0)


class Saturation:
    """Y_s(T) for a configuration: ``Saturation.from_config(cfg)(353.0)``."""

    def __init__(self, h_v, M_v, M_a, T_b, p_ratio=1.0, cap=0.95, antoine=None, curve=None):
        """Clausius-Clapeyron; with ``antoine`` = (A, B, C, unit [Pa], base, Celsius) and
        ``p_ratio`` = 1 / p [1/Pa], Antoine's law; with ``curve`` = (T, p_sat [Pa], h_v [J/kg])
        on a uniform grid of 1/T and ``p_ratio`` = 1 / p, the tabulated curve and h_v(T)."""
        law, A, B, C, table = 0, 0.0, 0.0, 0.0, NO_TABLE
        #: h_v(T) of the library's law on the same grid (empty: the constant h_v)
        self.latent_table = NO_TABLE
        if antoine is not None:
            a, b, c, unit, base, celsius = antoine
            ln_base = math.log(base)
            law, A, B, C = 1, a * ln_base, b * ln_base, c - (273.15 if celsius else 0.0)
            p_ratio = unit * p_ratio
        elif curve is not None:
            u = 1.0 / np.asarray(curve[0], dtype=np.float64)
            law, table = 2, make_table(u, np.log(curve[1]))
            if len(curve) > 2 and curve[2] is not None:
                self.latent_table = make_table(u, curve[2])
        #: the law as the loops take it
        self.law = SaturationLaw(law, float(h_v), float(M_v), float(M_a), float(T_b), float(p_ratio), float(cap),
                                 float(A), float(B), float(C), table)

    @classmethod
    def from_config(cls, cfg) -> "Saturation":
        liq, gas = cfg.liquid, cfg.gas
        if liq.saturation == "antoine":
            base = 10.0 if liq.antoine_log == "log10" else math.e
            antoine = (liq.antoine_A, liq.antoine_B, liq.antoine_C, PRESSURE_UNITS[liq.antoine_pressure], base,
                       liq.antoine_temperature == "C")
            return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point, 1.0 / gas.pressure,
                       cfg.evaporation.saturation_cap, antoine)
        if liq.saturation == "library":
            return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point, 1.0 / gas.pressure,
                       cfg.evaporation.saturation_cap, curve=cfg.saturation_curve)
        return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point,
                   P_ATM / gas.pressure, cfg.evaporation.saturation_cap)

    def __call__(self, T):
        T = np.asarray(T, dtype=np.float64)
        out = np.vectorize(lambda t: mass_fraction(t, self.law))(T)
        return float(out) if out.ndim == 0 else out

    def update(self, state) -> None:
        update_liquid_Y(state.T, state.phase, self.law, state.Y)
