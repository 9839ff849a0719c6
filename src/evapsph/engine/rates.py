"""The fused pair loops: each gather pass over the neighbour list evaluates the pair
functions of several models for every particle i (docs/model.md section 10). Each pass is
built twice from one source, for planar and for axisymmetric runs; :func:`passes` gives a
geometry's set (the passes below by name).

1. :func:`normals_pass`  -- colour gradient and unit normal, eq. (14)
   (the smoothed colour of eq. 13 is summed during the neighbour build);
2. :func:`curvature_pass` -- eq. (15), then :func:`smooth_curvature_pass` (band average);
   with a variable sigma, :func:`marangoni_pass` -- the band's tangential grad sigma
   (:mod:`evapsph.physics.marangoni`);
3. :func:`force_pass`    -- before the velocity kick:
   CSF (eq. 16, with the band-smoothed curvature, :mod:`evapsph.physics.surface_tension`),
   pressure and viscosity (eq. 4, :mod:`evapsph.physics.momentum`; optionally with the corrected
   gradient of :mod:`evapsph.physics.gradient_correction`, its L_i summed with the kernel refresh),
   artificial stress (eqs. 17-19, same phase, :mod:`evapsph.physics.artificial_stress`);
4. :func:`kinematic_pass` -- after the kick, with the new velocities:
   continuity (eq. 3, :mod:`evapsph.physics.continuity`) and XSPH (eq. 21, :mod:`evapsph.physics.xsph`),
   and with particle shifting its concentration gradient (:mod:`evapsph.physics.shifting`);
5. :func:`transport_pass` -- heat and mass transfer (evaporation only; its Laplacian
   normalisation c_i is summed with the kernel refresh, :mod:`evapsph.engine.neighbours`): conduction and
   the latent-heat sink (eq. 5, :mod:`evapsph.physics.energy`), gas-liquid and gas-gas transfer
   (eqs. 6, 10, 12, :mod:`evapsph.physics.mass_transfer`).

Evaluating the continuity equation with the kicked velocity makes the pressure-density
(acoustic) coupling a symplectic Euler step, stable up to the CFL limit; evaluating it
with the old velocity would be forward Euler, which amplifies sound waves every step.
Fusing reads each pair once per pass instead of once per model. Wall particles are
evaluated in the force pass too (their rates are not integrated): the force on the walls
is what the momentum audit needs.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

from numba import njit, prange

from evapsph.engine.neighbours import entry, image
from evapsph.physics.artificial_stress import artificial_stress_pair, stress_coefficient
from evapsph.physics.artificial_viscosity import artificial_viscosity_pair
from evapsph.physics.continuity import density_mass, density_rate_pair
from evapsph.physics.energy import conduction_pair, latent_rate
from evapsph.physics.enthalpy import heat_capacity
from evapsph.physics.radiation import net_flux
from evapsph.physics.gradient_correction import corrected_offset
from evapsph.physics.marangoni import marangoni_acceleration
from evapsph.physics.mass_transfer import stefan_Y, transfer_pair
from evapsph.physics.momentum import cross_phase_liquid_pressure, pressure_viscous_pair
from evapsph.physics.open_far_field import exchange_pair
from evapsph.physics.phases import BOUNDARY, GAS, LIQUID
from evapsph.physics.properties import pair_conductivity, pair_viscosity
from evapsph.physics.saturation import latent_heat
from evapsph.physics.shifting import concentration_gradient_pair
from evapsph.physics.surface_tension import csf_acceleration, curvature_pair, normal_pair
from evapsph.physics.xsph import xsph_pair


def _normals_pass(AXIS):
    @njit(cache=True, parallel=True)
    def normals_pass(rows, fl, cbar, colour, threshold, kgc, L, normal, unit_normal, cgrad):
        """Eq. (14): colour gradient n_i and the thresholded unit normal; ``cgrad``: eq. (14)
        on the raw colour instead of c_bar (the force distribution of ``csf_gradient = "colour"``),
        with the corrected gradient if ``kgc`` (:mod:`evapsph.physics.gradient_correction`);
        axisymmetric: ``cgrad`` halved for a liquid ring (its share of the gas-liquid pair pressure)."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        g = rows.g
        x = fl.x
        V = fl.V
        phase = fl.phase
        for i in prange(V.size):
            nx = 0.0
            ny = 0.0
            gx = 0.0
            gy = 0.0
            ci = cbar[i]
            c0 = colour[i]
            xi = x[i, 0]
            yi = x[i, 1]
            wall_i = phase[i] == BOUNDARY
            lxx = L[i, 0]
            lxy = L[i, 1]
            lyy = L[i, 2]
            for k in range(start[i], end[i]):
                if g[k] == 0.0:  # listed but beyond the support (the Verlet skin)
                    continue
                j, sj = entry(nbr[k], AXIS)
                rx = xi - sj * x[j, 0]
                ry = yi - x[j, 1]
                a, b = normal_pair(V[j], ci, cbar[j], g[k], rx, ry)
                nx += a
                ny += b
                if kgc:
                    rx, ry = corrected_offset(lxx, lxy, lyy, L, j, wall_i, phase[j] == BOUNDARY, rx, ry)
                a, b = normal_pair(V[j], c0, colour[j], g[k], rx, ry)
                if AXIS and c0 > 0.5:
                    # a liquid ring's gas-liquid pairs carry its own half of the pair pressure only
                    # (the force pass), so its CSF takes half the colour gradient (physics.axisymmetric)
                    a *= 0.5
                    b *= 0.5
                gx += a
                gy += b
            normal[i, 0] = nx
            normal[i, 1] = ny
            cgrad[i, 0] = gx
            cgrad[i, 1] = gy
            mag = math.sqrt(nx * nx + ny * ny)
            if mag > threshold:
                unit_normal[i, 0] = nx / mag
                unit_normal[i, 1] = ny / mag
            else:
                unit_normal[i, 0] = 0.0
                unit_normal[i, 1] = 0.0
    return normals_pass


def _curvature_pass(AXIS):
    @njit(cache=True, parallel=True)
    def curvature_pass(rows, fl, unit_normal, corrected, kappa):
        """Eq. (15), with the reproducing normalisation if ``corrected``; zero off the band."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        g = rows.g
        x = fl.x
        V = fl.V
        phase = fl.phase
        for i in prange(V.size):
            nix = unit_normal[i, 0]
            niy = unit_normal[i, 1]
            if phase[i] == BOUNDARY or (nix == 0.0 and niy == 0.0):
                kappa[i] = 0.0
                continue
            xi = x[i, 0]
            yi = x[i, 1]
            kap = 0.0
            mom = 0.0
            for k in range(start[i], end[i]):
                if g[k] == 0.0:  # listed but beyond the support (the Verlet skin)
                    continue
                j, sj = entry(nbr[k], AXIS)
                njx = sj * unit_normal[j, 0]
                njy = unit_normal[j, 1]
                if corrected and njx == 0.0 and njy == 0.0:
                    continue
                dk, dm = curvature_pair(V[j], g[k], xi - sj * x[j, 0], yi - x[j, 1], nix, niy, njx, njy)
                kap += dk
                mom += dm
            if corrected:
                kap = 2.0 * kap / mom if mom > 0.0 else 0.0
            kappa[i] = kap
    return curvature_pass


def _smooth_curvature_pass(AXIS):
    @njit(cache=True, parallel=True)
    def smooth_curvature_pass(rows, fl, normal, unit_normal, kappa, w0, out):
        """|n|-weighted kernel average of kappa over the band (zero off the band)."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        V = fl.V
        for i in prange(V.size):
            if unit_normal[i, 0] == 0.0 and unit_normal[i, 1] == 0.0:
                out[i] = 0.0
                continue
            wi = V[i] * math.sqrt(normal[i, 0] ** 2 + normal[i, 1] ** 2) * w0
            ks = wi * kappa[i]
            kw = wi
            for k in range(start[i], end[i]):
                j = entry(nbr[k], AXIS)[0]
                if unit_normal[j, 0] != 0.0 or unit_normal[j, 1] != 0.0:
                    wgt = V[j] * math.sqrt(normal[j, 0] ** 2 + normal[j, 1] ** 2) * w[k]
                    ks += wgt * kappa[j]
                    kw += wgt
            out[i] = ks / kw
    return smooth_curvature_pass


def _force_pass(AXIS):
    @njit(cache=True, parallel=True)
    def force_pass(rows, fl, L, surface, model, local, out):
        """Pressure, viscous and artificial-stress acceleration, and the CSF acceleration
        (eq. 16 with the colour gradient ``surface.csf_grad``; ``surface.unit_normal`` marks
        the band) into ``out`` (:class:`evapsph.engine.records.Forces`); the constants in
        ``model`` (:class:`evapsph.engine.records.ForceModel`); the pair pressure with the
        corrected gradient ``L`` if ``model.kgc``; with ``model.variable`` the pair viscosity
        from each particle's ``local.mu`` (:mod:`evapsph.physics.properties`); with
        ``model.marangoni`` each particle's ``surface.sigma`` in the CSF and the Laplace jump, and
        the band's Marangoni acceleration ``surface.acc_marangoni`` added to the CSF's
        (:mod:`evapsph.physics.marangoni`); with ``model.av_alpha`` > 0 the artificial viscosity
        of same-phase fluid pairs (:mod:`evapsph.physics.artificial_viscosity`).

        ``fl.ring_r`` (read only by the axisymmetric variant): the radius r in axisymmetric runs, where ``m`` is the ring's mass per radian and the
        pair terms take the ring-conservative form (:mod:`evapsph.physics.axisymmetric`):
        the pressure p r of each member, the viscosity times the pair's mid radius
        (r_i + r_j) / 2 (signed for a mirror image: no flux across the axis), the artificial
        stress times the unsigned mean radius (a repulsion, toward an image too). The axisymmetric variant adds
        the hoop pressure p_i V_i sum_j V_j r_j grad_i W_ij (so that a uniform pressure exerts
        no force on a lattice, the ordering force stays, and the sum is -grad p / rho where
        the ring areas vary), and writes its pressure-free weight sum to ``hoop`` (the
        continuity's hoop term, :func:`evapsph.physics.axisymmetric.hoop_density_rate`)."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        g = rows.g
        x = fl.x
        v = fl.v
        rho = fl.rho
        m = fl.m
        V = fl.V
        p = fl.p
        phase = fl.phase
        ring_r = fl.ring_r
        unit_normal = surface.unit_normal
        kappa = surface.kappa
        csf_grad = surface.csf_grad
        sigma_loc = surface.sigma
        acc_m = surface.acc_marangoni
        mu_pair = model.mu_pair
        eta2 = model.eta2
        density_weighted = model.density_weighted
        full_stress = model.full_stress
        kgc = model.kgc
        cross_shift = model.cross_shift
        limited = model.limited
        as_eps = model.as_eps
        as_eps2 = model.as_eps2
        as_n = model.as_n
        as_p0 = model.as_p0
        inv_w_dx = model.inv_w_dx
        csf = model.csf
        sigma = model.sigma
        rho_liquid = model.rho_liquid
        rho_gas = model.rho_gas
        variable = model.variable
        marangoni = model.marangoni
        mu_loc = local.mu
        acc = out.acc
        acc_st = out.acc_st
        hoop = out.hoop
        use_as = as_eps > 0.0 or as_eps2 > 0.0
        av_alpha = model.av_alpha
        av_c = model.av_c
        h = model.h
        use_av = av_alpha > 0.0
        for i in prange(rho.size):
            rho_i = rho[i]
            p_i = p[i]
            ph_i = phase[i]
            V_i = V[i]
            Vi2 = V_i * V_i
            S_i = stress_coefficient(p_i - as_p0, as_eps, as_eps2)
            vix = v[i, 0]
            viy = v[i, 1]
            xi = x[i, 0]
            yi = x[i, 1]
            nix = unit_normal[i, 0]
            niy = unit_normal[i, 1]
            do_csf = csf and ph_i != BOUNDARY and (nix != 0.0 or niy != 0.0)
            wall_i = ph_i == BOUNDARY
            lxx = L[i, 0]
            lxy = L[i, 1]
            lyy = L[i, 2]
            fx = 0.0
            fy = 0.0
            hx = 0.0
            hy = 0.0
            w_i = ring_r[i] if AXIS else 1.0
            w_j = 1.0
            w_ij = 1.0
            w_as = 1.0
            for k in range(start[i], end[i]):
                if g[k] == 0.0:  # listed but beyond the support (the Verlet skin)
                    continue
                j, sj = entry(nbr[k], AXIS)
                if AXIS:  # the ring weights (planar: all 1, so the products below are exact)
                    w_j = sj * ring_r[j]
                    w_ij = 0.5 * (w_i + w_j)
                    w_as = 0.5 * (w_i + ring_r[j])  # unsigned: the repulsion of a ring's far side stays one
                rho_j = rho[j]
                gk = g[k]
                rxk = xi - sj * x[j, 0]
                ryk = yi - x[j, 1]
                Vj2 = V[j] * V[j]
                p_a = p_i
                p_b = p[j]
                p_h = p_i  # the hoop's pressure (axisymmetric runs)
                if cross_shift and phase[j] != ph_i and ph_i != BOUNDARY and phase[j] != BOUNDARY:
                    # gas-liquid pair: the liquid's pressure less its Laplace jump (momentum.py).
                    # Axisymmetric: no signed neighbour weight across the interface, where it
                    # would multiply the jump (physics.axisymmetric): a liquid ring's hoop takes
                    # the gas's pressure, which cancels the pair's gas half (the ring feels its own
                    # half, weight r_i); a gas ring takes the pair with its own weight r_i
                    if ph_i == LIQUID:
                        p_a = cross_phase_liquid_pressure(p_a, (sigma_loc[i] if marangoni else sigma) * kappa[i],
                                                          p_b, limited)
                        p_h = p_b
                    else:
                        p_b = cross_phase_liquid_pressure(p_b, (sigma_loc[j] if marangoni else sigma) * kappa[j],
                                                          p_a, limited)
                        if AXIS:
                            w_j = w_i
                qx = rxk
                qy = ryk
                if kgc:
                    qx, qy = corrected_offset(lxx, lxy, lyy, L, j, wall_i, phase[j] == BOUNDARY, rxk, ryk)
                if variable:  # a pair with a wall takes its fluid member's (physics.momentum.pair_table)
                    mu_ij = pair_viscosity(mu_loc[j] if wall_i else mu_loc[i],
                                           mu_loc[i] if phase[j] == BOUNDARY else mu_loc[j])
                else:
                    mu_ij = mu_pair[ph_i, phase[j]]
                ax, ay = pressure_viscous_pair(Vi2, Vj2, rho_i, rho_j, p_a * w_i, p_b * w_j, mu_ij * w_ij,
                                               gk, rxk, ryk, qx, qy, vix - sj * v[j, 0], viy - v[j, 1], eta2,
                                               density_weighted, full_stress)
                fx += ax
                fy += ay
                if AXIS:
                    # the hoop's weight V_i V_j r_j (not V_j^2 r_j): with the ordering term it
                    # sums to -grad p / rho also where the volumes vary (physics.axisymmetric);
                    # a wall's pair keeps V_j^2 r_j, the variant measured (docs/axisymmetric.md)
                    c = (V_i * V[j] if phase[j] != BOUNDARY else Vj2) * w_j * gk
                    hx += c * qx
                    hy += c * qy
                    fx += p_h * c * qx
                    fy += p_h * c * qy
                if use_av and phase[j] == ph_i and not wall_i:
                    vx, vy = artificial_viscosity_pair(av_alpha, av_c[ph_i], h, eta2, rho_i, rho_j, V_i, V[j], gk,
                                                       rxk, ryk, vix - sj * v[j, 0], viy - v[j, 1])
                    fx += vx * w_ij
                    fy += vy * w_ij
                if use_as and phase[j] == ph_i:
                    sx, sy = artificial_stress_pair(Vi2, Vj2, rho_i, rho_j, S_i,
                                                    stress_coefficient(p[j] - as_p0, as_eps, as_eps2),
                                                    w[k], inv_w_dx, as_n, gk, rxk, ryk)
                    fx += sx * w_as
                    fy += sy * w_as
            acc[i, 0] = fx / m[i]
            acc[i, 1] = fy / m[i]
            if AXIS:
                hoop[i, 0] = hx
                hoop[i, 1] = hy
            if do_csf:
                ax, ay = csf_acceleration(sigma_loc[i] if marangoni else sigma, kappa[i], csf_grad[i, 0],
                                          csf_grad[i, 1], rho_liquid, rho_gas)
                if marangoni:
                    ax += acc_m[i, 0]
                    ay += acc_m[i, 1]
                acc_st[i, 0] = ax
                acc_st[i, 1] = ay
            else:
                acc_st[i, 0] = 0.0
                acc_st[i, 1] = 0.0
    return force_pass


def _marangoni_pass(AXIS):
    @njit(cache=True, parallel=True)
    def marangoni_pass(rows, fl, sigma, unit_normal, cgrad, liquid_scale, rho_sum, kgc, L, acc):
        """The Marangoni acceleration ``acc`` of each band particle (where the unit normal is
        not zero; zero elsewhere): grad sigma_i = sum_j V_j (sigma_j - sigma_i) grad_i W_ij
        (through ``L`` if ``kgc``), its tangential part spread by |cgrad_i| (the force's colour
        gradient, times ``liquid_scale`` on a liquid particle: 2 where the axisymmetric colour
        gradient is halved for the pair pressure, which does not answer a tangential stress).
        A mirror image across the axis (axisymmetric runs) carries its particle's sigma."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        g = rows.g
        x = fl.x
        V = fl.V
        phase = fl.phase
        for i in prange(sigma.size):
            ax = 0.0
            ay = 0.0
            nix = unit_normal[i, 0]
            niy = unit_normal[i, 1]
            if (nix != 0.0 or niy != 0.0) and phase[i] != BOUNDARY:
                s_i = sigma[i]
                xi = x[i, 0]
                yi = x[i, 1]
                lxx = L[i, 0]
                lxy = L[i, 1]
                lyy = L[i, 2]
                gx = 0.0
                gy = 0.0
                for k in range(start[i], end[i]):
                    if g[k] == 0.0:  # listed but beyond the support (the Verlet skin)
                        continue
                    j, sj = entry(nbr[k], AXIS)
                    qx = xi - sj * x[j, 0]
                    qy = yi - x[j, 1]
                    if kgc:
                        qx, qy = corrected_offset(lxx, lxy, lyy, L, j, False, phase[j] == BOUNDARY, qx, qy)
                    c = V[j] * (sigma[j] - s_i) * g[k]
                    gx += c * qx
                    gy += c * qy
                delta = (cgrad[i, 0] ** 2 + cgrad[i, 1] ** 2) ** 0.5
                if phase[i] == LIQUID:
                    delta *= liquid_scale
                ax, ay = marangoni_acceleration(gx, gy, nix, niy, delta, rho_sum)
            acc[i, 0] = ax
            acc[i, 1] = ay
    return marangoni_pass


def _kinematic_pass(AXIS):
    @njit(cache=True, parallel=True)
    def kinematic_pass(rows, fl, xsph_eps, shifting, drho, xsph, grad_c):
        """Density rate (eq. 3) and the XSPH position-velocity correction (eq. 21); with
        ``shifting`` (:data:`evapsph.physics.shifting.SHIFT_PHASES`: 1 the liquid, 2 both
        fluids; 0 off, ``grad_c`` untouched) the concentration gradient grad C of particle
        shifting on the particles it moves, zero on the others and on a particle with a wall
        in its support."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        g = rows.g
        x = fl.x
        v = fl.v
        rho = fl.rho
        m = fl.m
        V = fl.V
        phase = fl.phase
        for i in prange(rho.size):
            rho_i = rho[i]
            vix = v[i, 0]
            viy = v[i, 1]
            xi = x[i, 0]
            yi = x[i, 1]
            dr = 0.0
            xx = 0.0
            xy = 0.0
            ph = phase[i]
            shifted = shifting != 0 and ph != BOUNDARY and (shifting == 2 or ph == LIQUID)
            gcx = 0.0
            gcy = 0.0
            for k in range(start[i], end[i]):
                if g[k] == 0.0 and w[k] == 0.0:  # listed but beyond the support (the Verlet skin)
                    continue
                j, sj = entry(nbr[k], AXIS)
                uijx = vix - sj * v[j, 0]
                uijy = viy - v[j, 1]
                rx = xi - sj * x[j, 0]
                ry = yi - x[j, 1]
                # continuity takes u_i - (u_j, s v_j): toward a mirror image (s = -1) that is
                # u_i + u_j' (u_j' = (-u_j, v_j)), the conjugate of the ring-weighted pressure's
                # signed weight (physics.axisymmetric); for a particle, u_ij
                dr += density_rate_pair(rho_i, V[j], g[k], rx, ry, vix - v[j, 0], viy - sj * v[j, 1])
                cx, cy = xsph_pair(xsph_eps, m[j], rho_i, rho[j], w[k], uijx, uijy)
                xx += cx
                xy += cy
                if shifted and g[k] != 0.0:
                    if phase[j] == BOUNDARY:  # an open far field lets out what moves into its walls
                        shifted = False
                    else:
                        a, b = concentration_gradient_pair(V[j], g[k], rx, ry)
                        gcx += a
                        gcy += b
            drho[i] = dr
            xsph[i, 0] = xx
            xsph[i, 1] = xy
            if shifting != 0:
                grad_c[i, 0] = gcx if shifted else 0.0
                grad_c[i, 1] = gcy if shifted else 0.0
    return kinematic_pass


def _transport_pass(AXIS):
    @njit(cache=True, parallel=True)
    def transport_pass(rows, fl, corr, model, local, exchange, out):
        """The rates into ``out`` (:class:`evapsph.engine.records.TransportRates`), the
        constants in ``model`` (:class:`evapsph.engine.records.TransportModel`), ``corr`` the
        Laplacian normalisation c_i; with ``model.variable`` each particle's k and D from
        ``local`` (:class:`evapsph.engine.records.LocalProperties`,
        :mod:`evapsph.physics.properties`) instead of the phases'. Heat rate ``qdot_i`` = m_i c_p,i dT_i/dt of conduction [W/m], mass rate ``mdot_i``
        [kg/(m s)], the full dT_i/dt (conduction + latent + optional vapour enthalpy), the
        interface flag (1: liquid with a gas neighbour, 2: gas with a liquid neighbour) and
        ``ptr``, the momentum that the transferred mass carries in: each pair's mass
        arrives with the velocity of the particle it left (sum_j over incoming pairs of
        mdot v_j, minus mdot_out v_i), so sum m v is conserved pair by pair.
        Wall particles get their qdot and mdot too: what the Dirichlet walls absorb.

        ``exchange`` > 0 (the open far field's h c_g / K, :mod:`evapsph.physics.open_far_field`):
        gas-wall pairs also exchange mass by the gas's density excess over ``model.rho_ref_gas``;
        that mass carries the composition of the particle it leaves. ``vdot`` gets the
        vapour part of ``mdot`` (all of it without the exchange: the transfer of eqs. 10
        and 12 moves vapour only).

        ``model.hv_table``: empty, the latent heat is ``model.h_v``; else h_v(T) tabulated on a grid of
        1/T (the library's, :func:`evapsph.physics.saturation.latent_heat`, held at the table's
        ends). ``hv_used`` gets
        the liquid particles' latent heat, for the energy budget.

        ``fl.ring_r`` (read only by the axisymmetric variant): the radius r in axisymmetric runs, where ``m`` is the
        ring's mass per radian. Each pair term is then weighted by |r_i + r_j| / (2 r_i r_j)
        (r_j signed for a mirror image), which turns the planar V_i V_j of eqs. 5, 10, 12 into
        A_i A_j |r_i + r_j|/2 with A = m/(rho r) the meridian areas: Brookshaw's
        (1/r) div(r k grad T) and (1/r) div(r rho D grad Y). Unsigned toward an image, so that
        the pair (i, image of j) and the pair (j, image of i) exchange equal and opposite
        amounts and heat and vapour are conserved to round-off (the signed mid radius would
        make the first rows exact for quadratic fields but create heat and vapour there);
        :mod:`evapsph.physics.axisymmetric`."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        g = rows.g
        x = fl.x
        v = fl.v
        m = fl.m
        rho = fl.rho
        phase = fl.phase
        T = fl.T
        Y = fl.Y
        ring_r = fl.ring_r
        k_pair = model.k_pair
        cp = model.cp
        D = model.D
        eta2 = model.eta2
        reservoir = model.reservoir
        heat = model.heat
        mass = model.mass
        stefan_mode = model.stefan_mode
        h_v = model.h_v
        vapour_enthalpy = model.vapour_enthalpy
        volume_mode = model.volume_mode
        rho_ref_gas = model.rho_ref_gas
        hv_table = model.hv_table
        variable = model.variable
        variable_cp = model.variable_cp
        h_tables = model.h_tables
        k_loc = local.k
        D_loc = local.D
        qdot = out.qdot
        mdot = out.mdot
        vdot = out.vdot
        dT = out.dT
        interface = out.interface
        ptr = out.ptr
        hv_used = out.hv_used
        mrho = out.mrho
        for i in prange(m.size):
            ph_i = phase[i]
            m_i = m[i]
            rho_i = rho[i]
            T_i = T[i]
            Y_i = Y[i]
            xi = x[i, 0]
            yi = x[i, 1]
            q = 0.0
            md = 0.0
            hs = 0.0
            vix = v[i, 0]
            viy = v[i, 1]
            px = 0.0
            py = 0.0
            vd = 0.0
            mr = 0.0
            flag = 0
            for k in range(start[i], end[i]):
                gk = g[k]
                if gk == 0.0:
                    continue
                j, sj = entry(nbr[k], AXIS)
                ph_j = phase[j]
                rx = xi - sj * x[j, 0]
                ry = yi - x[j, 1]
                r2 = rx * rx + ry * ry
                F = 0.5 * (corr[i] + corr[j]) * gk * r2 / (r2 + eta2)
                if AXIS:
                    F *= 0.5 * abs(xi + sj * ring_r[j]) / (xi * ring_r[j])  # unsigned toward an image: conservative
                if heat:
                    k_ij = k_pair[ph_i, ph_j]
                    if variable:
                        k_ij = pair_conductivity(k_loc[i], k_loc[j], ph_i == BOUNDARY, ph_j == BOUNDARY, reservoir)
                    q += m_i * conduction_pair(m[j], rho_i, rho[j], k_ij, T_i, T[j], F)
                if ph_i == ph_j and ph_i != GAS:
                    continue
                if ph_i == LIQUID or ph_j == LIQUID:
                    if ph_i == BOUNDARY or ph_j == BOUNDARY:
                        continue
                    flag = 1 if ph_i == LIQUID else 2
                    if not mass:
                        continue
                    # gas-liquid (eq. 10): rho D of the pair and Y* from the gas side
                    liquid_pair = True
                    if ph_i == GAS:
                        ys = stefan_Y(stefan_mode, Y_i, Y[j])
                        rd = 2.0 * reservoir * (D_loc[i] if variable else D[GAS]) * rho_i
                    else:
                        ys = stefan_Y(stefan_mode, Y[j], Y_i)
                        rd = 2.0 * reservoir * (D_loc[j] if variable else D[GAS]) * rho[j]
                elif mass:
                    # gas-gas and gas-wall (eq. 12, pair-mean Stefan factor)
                    liquid_pair = False
                    ys = 0.5 * (Y_i + Y[j])
                    if variable:
                        rd = D_loc[i] * rho_i + D_loc[j] * rho[j]
                    else:
                        rd = D[ph_i] * rho_i + D[ph_j] * rho[j]
                    if ph_i == BOUNDARY or ph_j == BOUNDARY:
                        rd *= reservoir
                else:
                    continue
                dm = transfer_pair(m_i, m[j], rho_i, rho[j], rd, Y_i, Y[j], ys, F)
                md += dm
                vd += dm
                # the part that changes the density: with the exchange, the liquid's volume goes
                # with its mass (physics/continuity.py)
                mr += density_mass(dm, ph_i == GAS, rho_i, rho[j], volume_mode) if volume_mode and liquid_pair else dm
                if exchange > 0.0 and (ph_i == BOUNDARY or ph_j == BOUNDARY):
                    if ph_i == GAS:
                        de = exchange_pair(exchange, m_i / rho_i, m[j] / rho[j], F, rho_i, rho_ref_gas)
                    else:
                        de = -exchange_pair(exchange, m[j] / rho[j], m_i / rho_i, F, rho[j], rho_ref_gas)
                    md += de
                    mr += de
                    if de > 0.0:
                        vd += de * Y[j]
                        px += de * sj * v[j, 0]
                        py += de * v[j, 1]
                    else:
                        vd += de * Y_i
                        px += de * vix
                        py += de * viy
                if vapour_enthalpy and ph_i == GAS and ph_j == LIQUID:
                    hs += dm * (T[j] - T_i)
                # the transferred mass carries the velocity of the particle it leaves
                if dm > 0.0:
                    px += dm * sj * v[j, 0]
                    py += dm * v[j, 1]
                else:
                    px += dm * vix
                    py += dm * viy
            qdot[i] = q
            mdot[i] = md
            mrho[i] = mr
            vdot[i] = vd
            ptr[i, 0] = px
            ptr[i, 1] = py
            interface[i] = flag
            cp_i = heat_capacity(T_i, h_tables[ph_i]) if variable_cp else cp[ph_i]
            d = q / (m_i * cp_i)
            if ph_i == LIQUID:
                # the library's h_v(T), held at the table's ends (it stops at the critical point)
                hv = h_v if hv_table.size == 0 else latent_heat(T_i, hv_table)
                hv_used[i] = hv
                d += latent_rate(hv, md, m_i, cp_i)
            elif ph_i == GAS:
                d += hs / m_i
            dT[i] = d if heat else 0.0
    return transport_pass


def _surface_band_pass(AXIS):
    @njit(cache=True, parallel=True)
    def surface_band_pass(rows, fl, band, share):
        """Radiation's first pass (:mod:`evapsph.physics.radiation`): ``band`` = V_i |grad c|_i
        on every fluid particle (two-sided colour gradient) and, on gas particles, ``share``
        = sum over liquid neighbours of V_l W_il, the normaliser of the hand-over to them."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        g = rows.g
        x = fl.x
        m = fl.m
        rho = fl.rho
        phase = fl.phase
        for i in prange(m.size):
            band[i] = 0.0
            share[i] = 0.0
            ph_i = phase[i]
            if ph_i == BOUNDARY:
                continue
            c_i = 1.0 if ph_i == LIQUID else 0.0
            gx = 0.0
            gy = 0.0
            sw = 0.0
            xi = x[i, 0]
            yi = x[i, 1]
            for k in range(start[i], end[i]):
                gk = g[k]
                if gk == 0.0:
                    continue
                j, sj = entry(nbr[k], AXIS)
                ph_j = phase[j]
                if ph_j == BOUNDARY:
                    continue
                c_j = 1.0 if ph_j == LIQUID else 0.0
                if c_j == c_i:
                    continue
                A_j = m[j] / rho[j]
                if AXIS:
                    A_j /= abs(x[j, 0])  # the meridian area of a ring
                gx += A_j * (c_j - c_i) * gk * (xi - sj * x[j, 0])
                gy += A_j * (c_j - c_i) * gk * (yi - x[j, 1])
                if ph_i == GAS:
                    sw += (m[j] / rho[j]) * w[k]
            band[i] = (m[i] / rho[i]) * math.sqrt(gx * gx + gy * gy)
            share[i] = sw
    return surface_band_pass


def _radiation_pass(AXIS):
    @njit(cache=True, parallel=True)
    def radiation_pass(rows, fl, band, share, cp_l, eps, T_w, heat, area, qrad, dT):
        """Radiation's second pass: each liquid particle's surface area ``area`` (its own
        band plus its part of its gas neighbours', V_i W_ij / share_j of each), the grey-body
        heat it absorbs ``qrad`` [W/m, W/rad], and its share of dT/dt (added to ``dT`` when
        ``heat``): :mod:`evapsph.physics.radiation`."""
        start = rows.start
        end = rows.end
        nbr = rows.nbr
        w = rows.w
        m = fl.m
        rho = fl.rho
        phase = fl.phase
        T = fl.T
        for i in prange(m.size):
            area[i] = 0.0
            qrad[i] = 0.0
            if phase[i] != LIQUID:
                continue
            a = band[i]
            V_i = m[i] / rho[i]
            for k in range(start[i], end[i]):
                j, sj = entry(nbr[k], AXIS)
                if phase[j] == GAS and share[j] > 0.0 and w[k] > 0.0:
                    a += band[j] * V_i * w[k] / share[j]
            area[i] = a
            q = net_flux(eps, T_w, T[i]) * a
            qrad[i] = q
            if heat:  # cp_l: [c_p], or the liquid's enthalpy table (c_p(T), physics/enthalpy.py)
                dT[i] += q / (m[i] * (cp_l[0] if cp_l.size == 1 else heat_capacity(T[i], cp_l)))
    return radiation_pass


@njit(cache=True, parallel=True)
def hoop_curvature_pass(rows, fl, normal, unit_normal, w0, kappa):
    """Axisymmetric runs: the azimuthal curvature -n_r / r added to ``kappa`` on the band,
    as the ratio of two band averages with the curvature smoothing's weights V |n| W,
    -<n_r> / <r> (mirror images in both, with n_r and r signed). Far from the axis that
    is -n_r / r smoothed over the kernel; on the axis, where both vanish, it is their
    ratio's limit d n_r / d r, the meridian curvature, as a surface of revolution has
    (:mod:`evapsph.physics.axisymmetric`)."""
    start = rows.start
    end = rows.end
    nbr = rows.nbr
    w = rows.w
    x = fl.x
    V = fl.V
    for i in prange(V.size):
        if unit_normal[i, 0] == 0.0 and unit_normal[i, 1] == 0.0:
            continue
        wi = V[i] * math.sqrt(normal[i, 0] ** 2 + normal[i, 1] ** 2) * w0
        num = wi * unit_normal[i, 0]
        den = wi * x[i, 0]
        for k in range(start[i], end[i]):
            j, sj = image(nbr[k])
            if unit_normal[j, 0] != 0.0 or unit_normal[j, 1] != 0.0:
                wgt = V[j] * math.sqrt(normal[j, 0] ** 2 + normal[j, 1] ** 2) * w[k]
                num += wgt * sj * unit_normal[j, 0]
                den += wgt * sj * x[j, 0]
        if den > 0.0:
            kappa[i] -= num / den


#: each pair pass compiled twice: AXIS is a compile-time constant of its closure, so the
#: planar variant reads its neighbour entries as particles and multiplies by no ring
#: weight (with the decode in every pair the planar step cost 1.1 x more,
#: benchmarks/README.md), and the axisymmetric one decodes the mirror images
_FACTORIES = (_normals_pass, _curvature_pass, _smooth_curvature_pass, _force_pass, _marangoni_pass, _kinematic_pass,
              _transport_pass, _surface_band_pass, _radiation_pass)
PLANAR = SimpleNamespace(**{f.__name__[1:]: f(False) for f in _FACTORIES})
AXISYMMETRIC = SimpleNamespace(**{f.__name__[1:]: f(True) for f in _FACTORIES}, hoop_curvature_pass=hoop_curvature_pass)


def passes(axisymmetric: bool) -> SimpleNamespace:
    """The pair passes for a geometry: ``normals_pass``, ``curvature_pass``,
    ``smooth_curvature_pass``, ``force_pass``, ``marangoni_pass``, ``kinematic_pass``, ``transport_pass``,
    ``surface_band_pass``, ``radiation_pass`` (and, axisymmetric, ``hoop_curvature_pass``)."""
    return AXISYMMETRIC if axisymmetric else PLANAR
