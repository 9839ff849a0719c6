"""The matched far field: the gas beyond a radius R_c replaced by the quasi-steady outer
solution with Stefan flow, out to the Dirichlet far field at R_inf (``[domain]
matched_radius``; docs/axisymmetric.md, "The matched far field").

Why. An evaporating drop's far field at R_inf = 10 R holds most of the particles: in the
meridian half-plane of the paper's sphere 8760 gas rings against 86 liquid ones. Far from
the drop the gas only carries the vapour and the heat outward, slowly and steadily. There
the quasi-steady solution is exact for a drop's slow shrinking (the same assumption as
the references of :mod:`evapsph.theory.solutions`), so the particles can end at R_c and
the shell R_c < r < R_inf becomes a boundary condition.

The outer solution. In steady, radially symmetric flow with a total outward mass flow Q
(kg/s for a sphere, kg/(m s) per unit depth for a cylinder) of which all is vapour (the
carrier gas stagnant), let g(r) be the resistance from r out to R_inf,

    sphere:    g(r) = (1/r - 1/R_inf) / (4 pi),     cylinder: g(r) = ln(R_inf / r) / (2 pi),

so that dg/dr = -1/A(r), A the area of the shell (4 pi r^2, 2 pi r). The vapour flux
rho D grad ln(1 - Y) is divergence-free (the references' Stefan flow), so

    Lambda(r) := ln((1 - Y_inf) / (1 - Y(r))) = Q g(r) / (rho_g D).

The energy balance Q c_p dT/dr = d/dr(A k dT/dr) in the coordinate s = g(r) reads
T'' + beta T' = 0 with beta = Q c_p / k, so with T(R_inf) = T_inf

    T(r) - T_inf = b (1 - exp(-beta g(r))).

Matching (a Robin condition). The outer solution has two constants, Q and the
conductive heat flow H_c out through R_c (b = H_c exp(beta g_c) / (k beta)). Both are
set from what the walls beyond R_c absorbed in the transport passes so far: the vapour
(2 pi sum of mdot over the wall rings, or the sum per unit depth) is Q, and the heat
conducted into them is H_c, so the shell carries on exactly what reaches it. The wall
particles then take the outer solution's Y and T at their own distance,

    Y = 1 - (1 - Y_inf) exp(-Q g / (rho_g D)),   T = T_inf + (H_c / (k beta)) exp(beta g_c) (1 - exp(-beta g)).

Read directly, this is an explicit fixed point whose gain is about the ratio of the
shell's resistance to the walls' contact resistance, R_c / dx >> 1, and it would ring.
So Q and H_c relax toward what was absorbed by a factor omega = 1 / (1 + 4 A_c g_c / dx)
a pass (A_c g_c / dx estimates that gain, the 4 a margin; A_c the shell's area at R_c): the error then
shrinks every pass, and the fixed point is the same. At t = 0 nothing has been absorbed
and the walls hold T_inf and Y_inf, as the particle far field's do. (Matching Y and T to
the gas a few spacings inside R_c instead amplifies the walls' own discretisation offset
by R_c / depth: +2.3 to +2.7 % on the frozen sphere at R_c = 4 R.)

What it assumes: the field between R_c and R_inf is quasi-steady and radially symmetric
about the first drop's centre, so one drop (a config check). Its steady rate is the
reference's for R_inf exactly, which tests/test_far_field.py checks on the frozen sphere.
The storage of vapour and heat in the shell during the start-up transient is what it
leaves out (measured against the particle far field in docs/axisymmetric.md).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit, prange


class Shell(NamedTuple):
    """The outer solution's constants: the centre, R_c and R_inf, the geometry (sphere or
    planar), the gas's rho, D, k and c_p, and the far field's Y_inf and T_inf."""
    cx: float
    cy: float
    R_c: float
    R_inf: float
    sphere: bool
    rho: float
    D: float
    k: float
    cp: float
    Y_inf: float
    T_inf: float


@njit(cache=True)
def resistance(r, R_inf, sphere):
    """g(r): the outer solution's resistance from r to R_inf (see the module's docstring)."""
    if sphere:
        return (1.0 / r - 1.0 / R_inf) / (4.0 * math.pi)
    return math.log(R_inf / r) / (2.0 * math.pi)


@njit(cache=True)
def outer_at(g, g_c, Q, H_c, rho, D, k, beta, Y_inf, T_inf):
    """(Y, T) of the outer solution at resistance g, carrying the vapour flow Q and the
    conductive heat flow H_c out through the resistance g_c (R_c)."""
    Y = 1.0 - (1.0 - Y_inf) * math.exp(-Q * g / (rho * D))
    if abs(beta * g_c) < 1e-12:  # no net flow: conduction alone, T linear in g
        return Y, T_inf + H_c * g / k
    return Y, T_inf - H_c * math.exp(beta * g_c) * math.expm1(-beta * g) / (k * beta)


@njit(cache=True, parallel=True)
def hold_walls(x, phase, wall, shell, Q, H_c, Y, T):
    """The wall particles beyond R_c take the outer solution of ``shell`` (a :class:`Shell`)
    carrying the vapour flow Q and the conductive heat flow H_c through R_c."""
    cx = shell.cx
    cy = shell.cy
    R_c = shell.R_c
    R_inf = shell.R_inf
    sphere = shell.sphere
    rho = shell.rho
    D = shell.D
    k = shell.k
    cp = shell.cp
    Y_inf = shell.Y_inf
    T_inf = shell.T_inf
    beta = Q * cp / k
    g_c = resistance(R_c, R_inf, sphere)
    for i in prange(x.shape[0]):
        if phase[i] != wall:
            continue
        d = math.hypot(x[i, 0] - cx, x[i, 1] - cy)
        if d >= R_c:
            Y[i], T[i] = outer_at(resistance(d, R_inf, sphere), g_c, Q, H_c, rho, D, k, beta, Y_inf, T_inf)


class MatchedFarField:
    """The closure of one run: ``apply(state)`` before each transport pass sets the walls
    beyond R_c from the outer solution's Q and H_c; ``absorb(state, mdot, qdot)`` after it
    relaxes Q and H_c toward what the walls took up. Q and H_c are all its state (a
    checkpoint keeps them, so a resumed run repeats the uninterrupted one)."""

    def __init__(self, cfg, wall_id: int):
        d, g = cfg.domain, cfg.gas
        c = cfg.droplets[0]
        self.R_c, self.R_inf = float(d.matched_radius), float(d.far_field_radius)
        self.sphere = d.geometry == "axisymmetric"
        self.ring = 2.0 * math.pi if self.sphere else 1.0  # a ring's rates are per radian
        self.shell = Shell(float(c.x), float(c.y), self.R_c, self.R_inf, self.sphere, float(g.rho), float(g.D),
                           float(g.k), float(g.cp), float(g.Y0), float(g.T0))
        self.wall = wall_id
        area = 4.0 * math.pi * self.R_c**2 if self.sphere else 2.0 * math.pi * self.R_c
        self.omega = 1.0 / (1.0 + 4.0 * area * resistance(self.R_c, self.R_inf, self.sphere) / d.dx)
        self.Q, self.H = 0.0, 0.0  # vapour flow [kg/s or kg/(m s)] and conducted heat [W or W/m] through R_c

    def apply(self, s) -> None:
        hold_walls(s.x, s.phase, self.wall, self.shell, self.Q, self.H, s.Y, s.T)

    def absorb(self, s, mdot, qdot) -> None:
        walls = s.phase == self.wall
        self.Q += self.omega * (self.ring * float(mdot[walls].sum()) - self.Q)
        self.H += self.omega * (self.ring * float(qdot[walls].sum()) - self.H)
