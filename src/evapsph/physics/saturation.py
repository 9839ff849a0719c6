"""Saturation vapour mass fraction at a liquid temperature (physics.md section 6).

Clausius-Clapeyron, with the latent heat h_v, the vapour and carrier molar masses M_v,
M_a, the boiling point T_b at the ambient pressure p_atm and the gas pressure p:

    X_s = exp[-(h_v M_v / R_u) (1/T - 1/T_b)] p_atm / p
    Y_s = X_s M_v / (X_s M_v + (1 - X_s) M_a)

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


@njit(cache=True)
def mole_fraction(T, h_v, M_v, T_b, p_ratio):
    """Saturation mole fraction X_s; ``p_ratio`` = p_atm / p."""
    return math.exp(-(h_v * M_v / R_U) * (1.0 / T - 1.0 / T_b)) * p_ratio


@njit(cache=True)
def mass_fraction(T, h_v, M_v, M_a, T_b, p_ratio, cap):
    """Y_s(T), capped at ``cap``."""
    X = min(mole_fraction(T, h_v, M_v, T_b, p_ratio), 1.0)
    Y = X * M_v / (X * M_v + (1.0 - X) * M_a)
    return min(Y, cap)


@njit(cache=True)
def update_liquid_Y(T, phase, h_v, M_v, M_a, T_b, p_ratio, cap, Y):
    """Y_i <- Y_s(T_i) on every liquid particle (step 'Y_s(T_l)' of section 10)."""
    for i in range(T.size):
        if phase[i] == LIQUID:
            Y[i] = mass_fraction(T[i], h_v, M_v, M_a, T_b, p_ratio, cap)


@njit(cache=True)
def ramp_liquid_Y(Y, phase, Y0, frac):
    """The surface start-up (analysis/start_up.py): the liquid's Y_s moved to
    Y0 + frac (Y_s - Y0), frac = t / t_r < 1."""
    for i in range(Y.size):
        if phase[i] == LIQUID:
            Y[i] = Y0 + frac * (Y[i] - Y0)


class Saturation:
    """Y_s(T) for a configuration: ``Saturation.from_config(cfg)(353.0)``."""

    def __init__(self, h_v, M_v, M_a, T_b, p_ratio=1.0, cap=0.95):
        self.args = (float(h_v), float(M_v), float(M_a), float(T_b), float(p_ratio), float(cap))

    @classmethod
    def from_config(cls, cfg) -> "Saturation":
        liq, gas = cfg.liquid, cfg.gas
        return cls(liq.latent_heat, liq.molar_mass, gas.molar_mass, liq.boiling_point,
                   P_ATM / gas.pressure, cfg.evaporation.saturation_cap)

    def __call__(self, T):
        T = np.asarray(T, dtype=np.float64)
        out = np.vectorize(lambda t: mass_fraction(t, *self.args))(T)
        return float(out) if out.ndim == 0 else out

    def update(self, state) -> None:
        update_liquid_Y(state.T, state.phase, *self.args, state.Y)
