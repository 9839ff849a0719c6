"""Saturation vapour mass fraction at a liquid temperature (physics.md section 6).

Clausius-Clapeyron, with the latent heat h_v, the vapour and carrier molar masses M_v,
M_a, the boiling point T_b at the ambient pressure p_atm and the gas pressure p:

    X_s = exp[-(h_v M_v / R_u) (1/T - 1/T_b)] p_atm / p
    Y_s = X_s M_v / (X_s M_v + (1 - X_s) M_a)

Or Antoine's law (``[liquid] saturation = "antoine"``), with its coefficients in the units
they were fitted in (``antoine_A``, ``antoine_B``, ``antoine_C``, the pressure unit, the
logarithm's base and the temperature scale of T + C):

    log_base(p_sat / unit) = A - B / (T + C),    X_s = p_sat / p,

written X_s = (unit / p) exp(A ln(base) - B ln(base) / (T + C')), C' = C - 273.15 for a
fit in degrees Celsius. The latent heat (the energy equation's) stays ``latent_heat``.

Liquid particles carry Y_l = Y_s(T_l); it is not evolved. Y_s -> 1 as T -> T_b, where
the quasi-steady model breaks down: Y_s is capped (``evaporation.saturation_cap``,
default 0.95). Water (h_v = 2.3e6 J/kg): Y_s(353 K) = 0.3544, Y_s(321 K) = 0.0747.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from evapsph.physics.phases import LIQUID

R_U = 8.314  # J/(mol K), the value the paper's numbers imply
P_ATM = 101325.0


#: the saturation laws (``[liquid] saturation``)
LAWS = {"clausius-clapeyron": 0, "antoine": 1}
#: Antoine's pressure units in Pa
PRESSURE_UNITS = {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6, "atm": P_ATM, "mmHg": P_ATM / 760.0}


@njit(cache=True)
def mole_fraction(T, law, h_v, M_v, T_b, p_ratio, A, B, C):
    """Saturation mole fraction X_s. Clausius-Clapeyron (law 0): ``p_ratio`` = p_atm / p;
    Antoine (law 1): X_s = p_ratio exp(A - B / (T + C)), with ``p_ratio`` = unit / p and A, B
    in natural logarithms."""
    if law == 1:
        return math.exp(A - B / (T + C)) * p_ratio
    return math.exp(-(h_v * M_v / R_U) * (1.0 / T - 1.0 / T_b)) * p_ratio


@njit(cache=True)
def mass_fraction(T, law, h_v, M_v, M_a, T_b, p_ratio, cap, A, B, C):
    """Y_s(T), capped at ``cap``."""
    X = min(mole_fraction(T, law, h_v, M_v, T_b, p_ratio, A, B, C), 1.0)
    Y = X * M_v / (X * M_v + (1.0 - X) * M_a)
    return min(Y, cap)


@njit(cache=True)
def update_liquid_Y(T, phase, law, h_v, M_v, M_a, T_b, p_ratio, cap, A, B, C, Y):
    """Y_i <- Y_s(T_i) on every liquid particle (step 'Y_s(T_l)' of section 10)."""
    for i in range(T.size):
        if phase[i] == LIQUID:
            Y[i] = mass_fraction(T[i], law, h_v, M_v, M_a, T_b, p_ratio, cap, A, B, C)


@njit(cache=True)
def ramp_liquid_Y(Y, phase, Y0, frac):
    """The surface start-up (analysis/start_up.py): the liquid's Y_s moved to
    Y0 + frac (Y_s - Y0), frac = t / t_r < 1."""
    for i in range(Y.size):
        if phase[i] == LIQUID:
            Y[i] = Y0 + frac * (Y[i] - Y0)


class Saturation:
    """Y_s(T) for a configuration: ``Saturation.from_config(cfg)(353.0)``."""

    def __init__(self, h_v, M_v, M_a, T_b, p_ratio=1.0, cap=0.95, antoine=None):
        """Clausius-Clapeyron; with ``antoine`` = (A, B, C, unit [Pa], base, Celsius) and
        ``p_ratio`` = 1 / p [1/Pa], Antoine's law."""
        law, A, B, C = 0, 0.0, 0.0, 0.0
        if antoine is not None:
            a, b, c, unit, base, celsius = antoine
            ln_base = math.log(base)
            law, A, B, C = 1, a * ln_base, b * ln_base, c - (273.15 if celsius else 0.0)
            p_ratio = unit * p_ratio
        self.args = (law, float(h_v), float(M_v), float(M_a), float(T_b), float(p_ratio), float(cap),
                     float(A), float(B), float(C))

    @classmethod
    def from_config(cls, cfg) -> "Saturation":
        liq, gas = cfg.liquid, cfg.gas
        if liq.saturation == "antoine":
            base = 10.0 if liq.antoine_log == "log10" else math.e
            antoine = (liq.antoine_A, liq.antoine_B, liq.antoine_C, PRESSURE_UNITS[liq.antoine_pressure], base,
                       liq.antoine_temperature == "C")
            return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point, 1.0 / gas.pressure,
                       cfg.evaporation.saturation_cap, antoine)
        return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point,
                   P_ATM / gas.pressure, cfg.evaporation.saturation_cap)

    def __call__(self, T):
        T = np.asarray(T, dtype=np.float64)
        out = np.vectorize(lambda t: mass_fraction(t, *self.args))(T)
        return float(out) if out.ndim == 0 else out

    def update(self, state) -> None:
        update_liquid_Y(state.T, state.phase, *self.args, state.Y)
