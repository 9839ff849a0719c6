"""The axisymmetric (r, z) mode: what the 3D operators add to the meridian-plane sums.

In an axisymmetric run (``[domain] geometry = "axisymmetric"``) x is the radius r >= 0
and y the axis z; each particle is a ring about the axis. Its state mass ``m`` is the
ring's mass per radian, m = rho A r (A its area in the meridian plane), so the total
mass is 2 pi sum m and ``m`` is conserved as the ring moves. Sums that estimate a field
(the smoothed colour, normals, curvature, continuity's divergence, XSPH, Shepard) run in
the meridian plane with the areal mass m / r and the volume V = A = m / (rho r). The
force and the continuity equations take the ring-weighted forms that keep the scheme's
energy balance (the planar one's, with every pair weighted by its radii; cf. the
axisymmetric SPH of Brookshaw 2003 and Omang, Borve & Trulsen 2006), with these terms
that cylindrical coordinates add (no swirl):

* momentum, pressure (eq. 4): -(1/rho) grad p = -(1/(rho r)) grad(p r) + (p / (rho r)) e_r.
  The pair sum takes p_i r_i and p_j r_j in place of eq. 4's pressures and divides by the
  ring mass; the hoop pressure p/(rho r) e_r is added as p_i V_i sum_j V_j r_j grad_i W_ij
  / m_i (a wall neighbour's term with V_j^2 in place of V_i V_j), which is p_i A_i e_r / m_i
  in the continuum (sum_j V_j r_j grad_i W_ij = grad r).
  The pressure force is then -V_i^2 r_i p_i sum_j grad_i W_ij - sum_j V_j r_j (V_j p_j -
  V_i p_i) grad_i W_ij: the first term is the planar scheme's ordering force (zero on a
  lattice, and up to the axis with the mirror images), so a uniform pressure exerts no
  force on a lattice of equal rings and a ring displaced from its place is pushed back,
  toward the axis as elsewhere. Where the ring areas vary (a ring moved in r keeps its
  mass per radian, so its area goes as 1/r; an evaporating ring loses mass), the two
  terms sum to -grad p / rho in the continuum, as the planar pair does: the ordering term
  is -r p grad V there (the particles' number density goes as 1/V) and the second
  grad(V r p) - p V e_r. The earlier hoop weight V_j^2 r_j (the neighbours' half of the
  pair sum at i's own pressure) left -grad p / rho + p grad V / (rho V), a force of the
  absolute pressure (p_r included) toward larger rings: the evaporating sphere's rings,
  thinned in the liquid and swollen in the gas, drove its mode 2 until the run broke at
  1.4-1.7 s of its 3 s, and a drop whose surface rings start at 0.7 of their area (the gas's
  at 1.3) broke up within 1 ms; now both settle (docs/axisymmetric.md). (The hoop over both
  members' weights, p_i sum_j (V_i^2 r_i + V_j^2 r_j) grad_i W_ij, also balances a uniform
  pressure, on any arrangement, but cancels the ordering force: the rings next to the
  axis then drifted onto it.) Across the interface (gas-liquid pairs, with the balanced
  cross-phase pressure of momentum.py) no pair takes the neighbour's signed weight r_j
  with a jump of pressure: near the axis that weight turns the jump of a field into a
  radial force of order jump x (r_j - r_i) / r_i, which the CSF balanced only where the
  curvature estimate was exact, so the curvature's noise at the poles pushed the rings
  there off their places. A liquid ring's hoop takes the gas member's pressure, which
  cancels the pair's gas half up to the area term -p_g V_j r_j (V_j - V_i), so the ring
  feels its own half, -V_i^2 r_i p~_l grad W with p~_l = p_l - sigma kappa; a gas ring
  takes the pair with its own weight r_i for both members (engine.rates.force_pass);
* momentum, viscosity (eq. 4, the Laplacian form mu lap v): the pair term weighted by the
  pair's mid radius (r_i + r_j)/2 and divided by the ring mass is Brookshaw's estimate of
  (mu / (rho r)) div(r grad v) = (mu/rho)(lap_m v + (1/r) d_r v); the vector Laplacian
  adds a_r -= (mu / rho) u_r / r^2                           (:func:`hoop_viscous`);
  the artificial stress (eqs. 17-19) is weighted by the unsigned mean radius (a repulsion,
  toward a mirror image too);
* continuity (eq. 3): div v = div_m v + u_r / r, so d rho/dt += -rho u_r / r, written as
  -rho_i (u_i . H_i) / (A_i r_i) with H_i the weight sum of the hoop pressure above
  (A_i e_r in the continuum): the discrete conjugate of the hoop force, so that the
  pressure's work and the internal energy balance pair by pair (:func:`hoop_density_rate`).
  The meridian divergence takes, toward a mirror image j', the sum u_i + u_j' in place of
  the difference (engine.rates, the kinematic pass): the pressure pair gives the image the
  signed weight -r_j, and the conjugate of that weight is the sum, so the pressure's
  power and the internal energy's rate cancel to round-off up to the axis (with the
  difference they did not: 1.6e-3 of the power, beside the axis; tests/test_axisymmetric.py).
  The price is the first rows' divergence of a radial flow: the images then read u_r as an
  even field, so div_m u is underestimated within a kernel of the axis;
* CSF force (eq. 16) with the raw-colour gradient (``csf_gradient = "colour"``): the plain
  meridian gradient, halved for a liquid ring, whose gas-liquid pairs carry its own half of
  the pair pressure only (above), so that the two cancel particle by particle for a sphere
  at rest, as the planar CSF and pair pressure do (a planar liquid particle feels both
  halves and the whole gradient). Measured on the lattice sphere at R/dx = 15: the band's
  net acceleration -607 to -687 m/s^2 by 30-degree sector (planar drop: -344 to -1010),
  and the pole ring pushed back when moved radially (tests/test_axisymmetric.py). The
  balance needs both defaults: with ``csf_gradient = "smoothed"`` or
  ``cross_phase_pressure = "plain"`` the band is not balanced in ring form;
* CSF curvature (eqs. 15, 16): the mean curvature of a surface of revolution is the meridian
  curvature plus the azimuthal one, kappa = -div n = kappa_m - n_r / r with the unit
  normal n pointing into the liquid (a sphere: 1/R + 1/R = 2/R), the azimuthal part as a
  ratio of band averages (:func:`evapsph.engine.rates.hoop_curvature_pass`).

* conduction and vapour diffusion (eqs. 5, 6, 10, 12): rho c_p dT/dt = (1/r) div(r k grad T)
  and the same for rho D grad Y: each pair term of the planar transport pass weighted by
  |r_i + r_j| / (2 r_i r_j), i.e. A_i A_j times the pair's mid radius in place of V_i V_j
  (Brookshaw's form again), unsigned toward a mirror image so that every pair exchange is
  antisymmetric and the ring's heat, mass and vapour are conserved to round-off
  (:func:`evapsph.engine.rates.transport_pass`). Exact for quadratic fields away from the
  axis; within 5 % (T = r^2) and 2 % (T = z^2) of the exact Laplacian in the rows within
  2.6 dx of it (measured, tests/test_axisymmetric.py);
* merging and splitting (section 3.2): "light" compares the areal mass m / r with
  merge_ratio rho dx^2, the merged ring keeps the mass, volume m / rho, momentum and
  m c_p T of the two, a split halves the ring's mass per radian at the same density and
  keeps its daughters off the axis (:mod:`evapsph.physics.merge_split`).

Not yet in this mode (refused with a one-line error): the full viscous stress and the
gradient correction.

The axis (r < support): mirror particles. Every particle within a kernel support of the
axis sees the mirror images of its neighbours across it, (r, z) -> (-r, z) with
(u_r, u_z) -> (-u_r, u_z) and the same scalars (:mod:`evapsph.engine.neighbours`). Why
mirrors rather than the kernel corrections of Garcia-Senz & Relano (2009) or Omang et al.
(2006): with the areal mass the fields summed near the axis (rho, T, Y, p) are even in r,
and a mirror reproduces an even field exactly, so a uniform block stays uniform up to the
axis with no correction table and no tuning; every gradient of an even field vanishes on
the axis by construction; and the pair sums stay the planar ones, so the axis adds no new
kernel code. The hoop terms divide by r: the lattice's first rings start at r = dx / 2, and
a ring that would cross the axis is reflected (the axis is a symmetry line); the ordering
force of the pair pressure (above) keeps the first rings at their places (0.49 dx in the
static sphere to 8 ms).
"""
from __future__ import annotations

from numba import njit, prange

from evapsph.physics.phases import BOUNDARY


@njit(cache=True, inline="always")
def image(code):
    """Decode a neighbour entry: (j, s) with s = 1.0 for particle j itself and s = -1.0
    for its mirror image across the axis x = 0 (entry -(j + 1); axisymmetric runs only).
    The image of j sits at (-x_j, y_j) with velocity (-u_j, v_j) and j's scalars."""
    if code < 0:
        return -code - 1, -1.0
    return code, 1.0


@njit(cache=True, parallel=True)
def hoop_density_rate(x, v, rho, V, phase, hoop, drho):
    """Continuity's hoop term, d rho_i/dt += -rho_i (u_i . H_i) / (V_i r_i) (fluid
    particles; H_i ~ V_i e_r, so this is -rho_i u_r,i / r_i)."""
    for i in prange(rho.size):
        if phase[i] != BOUNDARY:
            drho[i] -= rho[i] * (v[i, 0] * hoop[i, 0] + v[i, 1] * hoop[i, 1]) / (V[i] * x[i, 0])


@njit(cache=True, parallel=True)
def hoop_viscous(x, v, rho, phase, mu, per_particle, acc):
    """The vector Laplacian's hoop term, a_r -= (mu / rho) u_r / r^2 (``mu`` per phase, or
    per particle if ``per_particle``: the variable properties)."""
    for i in prange(rho.size):
        ph = phase[i]
        if ph != BOUNDARY:
            r = x[i, 0]
            mu_i = mu[i] if per_particle else mu[ph]
            acc[i, 0] -= mu_i / rho[i] * v[i, 0] / (r * r)


@njit(cache=True, parallel=True)
def reflect_at_axis(x, v, phase):
    """Reflect any fluid particle that crossed the axis (r < 0)."""
    for i in prange(x.shape[0]):
        if x[i, 0] < 0.0 and phase[i] != BOUNDARY:
            x[i, 0] = -x[i, 0]
            v[i, 0] = -v[i, 0]
