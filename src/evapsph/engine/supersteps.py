"""Super-time-stepping of the sub-cycled transport: RKL2 (Meyer, Balsara & Aslam 2014,
J. Comput. Phys. 257, 594-626, eqs. 17-22).

Under the evaporation clock one flow step dt carries K dt of transport, which can exceed
the transport's explicit limit dt_e (the conduction and diffusion limits of
docs/model.md section 9) many times over. Forward-Euler sub-cycling then takes
n = ceil(K dt / dt_e) transport passes. The s-stage Runge-Kutta-Legendre scheme of second
order is stable for a super-step of up to dt_e (s^2 + s - 2)/4, so it needs only
s ~ 2 sqrt(K dt / dt_e) passes: 7 instead of 12 at the paper's finest resolution.

The scheme is the three-term recursion

    Y_0 = u,   Y_1 = Y_0 + mu~_1 tau L(Y_0),
    Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + (1 - mu_j - nu_j) Y_0 + mu~_j tau L(Y_{j-1})
          + gamma~_j tau L(Y_0),      j = 2 .. s,      u_new = Y_s,

with b_0 = b_1 = b_2 = 1/3, b_j = (j^2 + j - 2)/(2 j (j + 1)), a_j = 1 - b_j,
w_1 = 4/(s^2 + s - 2), mu~_1 = b_1 w_1, mu_j = (2j - 1)/j b_j/b_{j-1},
nu_j = -(j - 1)/j b_j/b_{j-2}, mu~_j = mu_j w_1, gamma~_j = -a_{j-1} mu~_j.

Every stage is linear in the rates evaluated so far, Y_j = Y_0 + tau sum_k W[j, k] L(Y_k)
(:func:`rkl2_weights`), and the solver writes the stages that way: the rates are the
transport pass's conservative pair sums, so every budget (mass, vapour, energy, momentum)
is the same weighted sum of the passes' tallies and closes to round-off as the single
pass does. The stages evolve the conserved variables m, M and E = m c_p T.

RKL1 (Meyer, Balsara & Aslam 2012, MNRAS 422, 2102), first order, is the same recursion
without the Y_0 terms (mu_j = (2j - 1)/j, nu_j = -(j - 1)/j, mu~_j = mu_j 2/(s^2 + s)),
stable over (s^2 + s)/2 explicit steps: fewer passes still (``transport_stepping =
"rkl1"``).
"""
from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from evapsph.engine.integrate import wall_uptake
from evapsph.physics.continuity import density_source
from evapsph.physics.enthalpy import enthalpy, heat_capacity, temperature
from evapsph.physics.phases import BOUNDARY, GAS


class SuperstepScratch(NamedTuple):
    """Work arrays of an RKL super-step: each stage's mass, energy and vapour rates, and
    the step's initial mass, energy and vapour mass."""
    Lm: np.ndarray
    LE: np.ndarray
    LM: np.ndarray
    m0: np.ndarray
    E0: np.ndarray
    M0: np.ndarray


def rkl2_span(s: int) -> float:
    """The longest stable super-step of s stages, in explicit steps: (s^2 + s - 2)/4."""
    return (s * s + s - 2) / 4.0


def _fewest_stages(span, need: float) -> int:
    """The fewest stages (at least 2) whose ``span`` covers ``need`` explicit steps."""
    s = 2
    while span(s) < need * (1 - 1e-12):
        s += 1
    return s


def rkl2_stages(need: float) -> int:
    """The fewest RKL2 stages (at least 2) whose super-step spans ``need`` explicit steps."""
    return _fewest_stages(rkl2_span, need)


def rkl1_span(s: int) -> float:
    """RKL1's longest stable super-step of s stages, in explicit steps: (s^2 + s)/2."""
    return (s * s + s) / 2.0


def rkl1_stages(need: float) -> int:
    """The fewest RKL1 stages (at least 2) whose super-step spans ``need`` explicit steps."""
    return _fewest_stages(rkl1_span, need)


@functools.lru_cache(maxsize=64)
def rkl1_weights(s: int) -> np.ndarray:
    """RKL1 (Meyer, Balsara & Aslam 2012, first order): Y_j = mu_j Y_{j-1} + nu_j Y_{j-2}
    + mu~_j tau L(Y_{j-1}), mu_j = (2j - 1)/j, nu_j = -(j - 1)/j, mu~_j = mu_j 2/(s^2 + s);
    the same weight form as :func:`rkl2_weights`."""
    if s < 2:
        raise ValueError("RKL1 needs at least 2 stages")
    w1 = 2.0 / (s * s + s)
    W = np.zeros((s + 1, s))
    W[1, 0] = w1
    for j in range(2, s + 1):
        mu = (2 * j - 1) / j
        nu = -(j - 1) / j
        W[j] = mu * W[j - 1] + nu * W[j - 2]
        W[j, j - 1] += mu * w1
    W.setflags(write=False)
    return W


@functools.lru_cache(maxsize=64)
def rkl2_weights(s: int) -> np.ndarray:
    """W (s + 1 rows, s columns): stage j is Y_0 + tau sum_k W[j, k] L(Y_k)."""
    if s < 2:
        raise ValueError("RKL2 needs at least 2 stages")
    b = np.empty(s + 1)
    b[:3] = 1.0 / 3.0
    for j in range(3, s + 1):
        b[j] = (j * j + j - 2) / (2.0 * j * (j + 1))
    w1 = 4.0 / (s * s + s - 2)
    W = np.zeros((s + 1, s))
    W[1, 0] = b[1] * w1
    for j in range(2, s + 1):
        mu = (2 * j - 1) / j * b[j] / b[j - 1]
        nu = -(j - 1) / j * b[j] / b[j - 2]
        mut = mu * w1
        gam = -(1.0 - b[j - 1]) * mut
        W[j] = mu * W[j - 1] + nu * W[j - 2]
        W[j, j - 1] += mut
        W[j, 0] += gam
    W.setflags(write=False)
    return W


@njit(cache=True, parallel=True)
def stage_state(dt, w, k, st, fl, cp, msum, vcp, ht):
    """Write stage ``k``'s state into ``fl``: m, M, E = m c_p T from the start of the step
    (``st``, a :class:`SuperstepScratch`) plus dt times the first k stored rates weighted by
    ``w``; T = E/(m c_p), Y = M/m (gas); with ``vcp`` E = m h(T) and T = h^-1(E/m) from the
    phases' enthalpy tables ``ht`` (physics/enthalpy.py). ``msum`` receives sum_k w_k Lm_k, the stage's mean
    mass rate. Walls are Dirichlet: untouched."""
    Lm = st.Lm
    LE = st.LE
    LM = st.LM
    m0 = st.m0
    E0 = st.E0
    M0 = st.M0
    m = fl.m
    T = fl.T
    Y = fl.Y
    M = fl.M
    phase = fl.phase
    for i in prange(phase.size):
        ph = phase[i]
        if ph == BOUNDARY:
            continue
        sm = 0.0
        se = 0.0
        sM = 0.0
        for l in range(k):
            sm += w[l] * Lm[l, i]
            se += w[l] * LE[l, i]
            sM += w[l] * LM[l, i]
        msum[i] = sm
        mi = m0[i] + dt * sm
        m[i] = mi
        if vcp:  # E = m h(T) (physics/enthalpy.py)
            T[i] = temperature((E0[i] + dt * se) / mi, ht[ph])
        else:
            T[i] = (E0[i] + dt * se) / (mi * cp[ph])
        if ph == GAS:
            Mi = M0[i] + dt * sM
            M[i] = Mi
            Y[i] = Mi / mi


@njit(cache=True)
def stage_rates(k, f, wk, fl, cp, rates, st, src, vcp, ht):
    """Store the k-th pass's ``rates`` times the clock's factor f (mass, vapour mass and
    E = m c_p T: m c_p dT/dt + c_p mdot T) in ``st`` (a :class:`SuperstepScratch`), add its share wk of the density source, and
    return its tallies per unit time weighted by wk: mass and vapour absorbed by the walls, heat
    conducted into them, evaporated mass, sum of mdot c_p T, latent heat of the evaporated
    mass at ``hv_used``."""
    m = fl.m
    rho = fl.rho
    T = fl.T
    phase = fl.phase
    mdot, vdot, dT, hv_used = rates.mdot, rates.vdot, rates.dT, rates.hv_used
    Lm = st.Lm
    LE = st.LE
    LM = st.LM
    absorbed, vapour, wall_heat = wall_uptake(wk, f, rates, phase)
    evaporated = 0.0
    sensible = 0.0
    latent = 0.0
    for i in range(phase.size):
        ph = phase[i]
        if ph == BOUNDARY:
            continue
        md = f * mdot[i]
        Lm[k, i] = md
        if vcp:
            c = heat_capacity(T[i], ht[ph])
            h = enthalpy(T[i], ht[ph])
            LE[k, i] = f * (m[i] * c * dT[i]) + md * h
            sensible += wk * md * h
        else:
            c = cp[ph]
            LE[k, i] = f * (m[i] * c * dT[i]) + md * c * T[i]
            sensible += wk * md * c * T[i]
        LM[k, i] = f * vdot[i] if ph == GAS else 0.0
        if ph != GAS:
            evaporated -= wk * md
            latent -= wk * md * hv_used[i]
        src[i] += density_source(wk * rho[i], m[i], f * rates.mrho[i])  # its share wk
    return absorbed, vapour, wall_heat, evaporated, sensible, latent
