"""The flow's particle updates of the symplectic Euler step (docs/model.md section 10):
the kick (with mass transfer, in momentum form), the drift, and the sums of the forces
on the walls and of the CSF force for the momentum audit. Walls are not integrated."""
from __future__ import annotations

import numpy as np
from numba import njit

from evapsph.physics.phases import BOUNDARY


@njit(cache=True)
def wall_uptake(weight, f, rates, phase):
    """What the Dirichlet walls took up in a transport pass, times ``weight`` (dt, or a
    super-step stage's weight): mass and vapour (f mdot, f vdot) and the heat conducted
    into them (f qdot)."""
    mdot = rates.mdot
    vdot = rates.vdot
    qdot = rates.qdot
    absorbed = 0.0
    vapour = 0.0
    wall_heat = 0.0
    for i in range(phase.size):
        if phase[i] == BOUNDARY:
            absorbed += weight * (f * mdot[i])
            vapour += weight * (f * vdot[i])
            wall_heat += weight * (f * qdot[i])
    return absorbed, vapour, wall_heat


@njit(cache=True)
def kick(dt, v, phase, acc, acc_st, gx, gy):
    for i in range(phase.size):
        if phase[i] != BOUNDARY:
            v[i, 0] += dt * (acc[i, 0] + acc_st[i, 0] + gx)
            v[i, 1] += dt * (acc[i, 1] + acc_st[i, 1] + gy)


@njit(cache=True)
def kick_transfer(dt, f, v, m, mdot, ptr, phase, acc, acc_st, gx, gy):
    """The kick with mass transfer, in momentum form: (m v)_new = m v + dt (m a + f p_tr),
    v = (m v)_new / (m + dt f mdot); p_tr carries each transferred mass's momentum and f
    is the evaporation clock's factor on the transport rates (1: none)."""
    for i in range(phase.size):
        if phase[i] != BOUNDARY:
            mi = m[i]
            mn = mi + dt * (f * mdot[i])
            v[i, 0] = (mi * v[i, 0] + dt * (mi * (acc[i, 0] + acc_st[i, 0] + gx) + f * ptr[i, 0])) / mn
            v[i, 1] = (mi * v[i, 1] + dt * (mi * (acc[i, 1] + acc_st[i, 1] + gy) + f * ptr[i, 1])) / mn


@njit(cache=True)
def wall_sum(a, phase, f):
    """sum over the wall particles of f a_i."""
    out = np.zeros(a.shape[1])
    for i in range(phase.size):
        if phase[i] == BOUNDARY:
            for d in range(a.shape[1]):
                out[d] += f * a[i, d]
    return out


@njit(cache=True)
def drift(dt, x, v, rho, phase, drho, xsph):
    for i in range(phase.size):
        if phase[i] != BOUNDARY:
            rho[i] += dt * drho[i]
            x[i, 0] += dt * (v[i, 0] + xsph[i, 0])
            x[i, 1] += dt * (v[i, 1] + xsph[i, 1])


@njit(cache=True)
def force_sums(m, acc, acc_st, phase):
    """Net pair force on the walls and net CSF force on the fluid (for the momentum audit)."""
    wall = np.zeros(2)
    csf = np.zeros(2)
    for i in range(m.size):
        if phase[i] == BOUNDARY:
            wall[0] += m[i] * acc[i, 0]
            wall[1] += m[i] * acc[i, 1]
        else:
            csf[0] += m[i] * acc_st[i, 0]
            csf[1] += m[i] * acc_st[i, 1]
    return wall, csf
