"""The heat and mass transfer of a step and its stepping: a part of
:class:`evapsph.engine.solver.Simulation`.

With ``[evaporation] enabled`` the step also sets Y_s(T_l) on the liquid
(:mod:`evapsph.physics.saturation`), evaluates the transport pass (conduction and latent heat,
eq. 5; gas-liquid and gas-gas transfer, eqs. 6, 10, 12) before the kick, adds the mass
source to the continuity rate, integrates T, m and the vapour mass M, and after the
Shepard filter merges light liquid particles and splits as many heavy gas particles
(section 3.2). The walls are Dirichlet in T and Y; the heat and vapour they absorb are
tallied (``absorbed_mass``, ``wall_heat``), so liquid + gas + absorbed mass and the
energy budget (:meth:`Simulation.energy_total`) are constant to round-off. With
``frozen`` nothing moves: only T, Y and the masses evolve (verification mode); frozen gas
particles are fixed cells of stagnant gas at rho_g, so their mass and density stay put
and only their vapour mass M changes (the vapour displaces air, as the Stefan flow
would carry it away; trapping the air instead raises rho_g to rho_g/(1 - Y) and the
rate by B/ln(1+B), +25 % at Y_s = 0.354).

The evaporation clock (``[evaporation] acceleration = K``, :mod:`evapsph.engine.clock`): every
transport rate (conduction and the latent-heat sink, the gas-liquid and gas-gas vapour
transfer, the walls' uptake and the mass source of continuity) is multiplied by K, so
one flow step dt carries K dt of transport. ``Simulation.t`` is the transport (physical)
time; the flow has advanced ``flow_time`` (the sum of the flow steps; t / K past the ramp's
end). The clock starts at 1 and rises linearly to K over ``acceleration_ramp`` of transport
time (not in frozen mode): at full K from t = 0 the start's vapour burst sent a corner gas
particle out of the box (K = 50 at dx = 0.05 mm, 11 ms). The conduction and diffusion limits
bound K dt; past them (K > 1 only) the transport is sub-cycled within the flow step:
n sub-steps of K dt / n, each a full transport pass on the flow step's pair list, or
(``transport_stepping = "rkl2"``, the default, where it saves passes) one RKL2 super-step
of s ~ 2 sqrt(n) passes (:mod:`evapsph.engine.supersteps`).
K = 1 is the paper's model bit for bit.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from evapsph.theory.outflow import surface_bound
from evapsph.theory.start_up import surface_ramp
from evapsph.config import ConfigError
from evapsph.engine.integrate import force_sums, kick_transfer, wall_sum, wall_uptake
from evapsph.engine.records import TransportModel, TransportRates
from evapsph.engine.state import BOUNDARY, GAS, LIQUID
from evapsph.engine.supersteps import (SuperstepScratch, rkl1_stages, rkl1_weights, rkl2_stages, rkl2_weights,
                                      stage_rates, stage_state)
from evapsph.engine.timestep import TRANSPORT_LIMITS, fixed_limits
from evapsph.physics.continuity import VOLUME_MODES, density_source
from evapsph.physics.energy import conductivity_table
from evapsph.physics.enthalpy import enthalpies, heat_capacities, heat_capacity, temperature
from evapsph.physics.enthalpy import enthalpy as h_of
from evapsph.physics.far_field import MatchedFarField
from evapsph.physics.mass_transfer import STEFAN_Y
from evapsph.physics.saturation import NO_TABLE, Saturation, ramp_liquid_Y

# Most transport sub-steps one flow step may take (engine/clock.py): past it
# a run would crawl (each sub-step is a full transport pass); the paper's drop at K = 100 takes 6
SUBSTEPS_MAX = 1000


class SubstepScratch(NamedTuple):
    """Work arrays of the sub-cycled transport: the step's initial mass, the summed mass
    rate and carried momentum, the density source, and two temporaries."""
    m0: np.ndarray
    mdot_sum: np.ndarray
    ptr_sum: np.ndarray
    src: np.ndarray
    tmp: np.ndarray
    tmp2: np.ndarray


@njit(cache=True)
def integrate_transfer(dt, f, fl, rates, cp, frozen, drho, vcp, ht):
    """T, m, M, Y of the fluid ``fl`` (walls are Dirichlet) over dt with the transport
    ``rates`` (:class:`evapsph.engine.records.TransportRates`) times f (the evaporation
    clock; ``vdot`` the vapour part of ``mdot``); the mass source of eq. (3) goes into
    ``drho`` (or, frozen, straight into rho); ``vcp``: c_p(T) from the enthalpy tables ``ht``
    (the energy integrated as h). Returns the budget increments (mass and
    vapour absorbed by the walls, heat conducted into them, evaporated mass, sum of
    mdot c_p T_new, latent heat of the evaporated mass at each particle's ``hv_used``)."""
    m = fl.m
    rho = fl.rho
    T = fl.T
    Y = fl.Y
    M = fl.M
    phase = fl.phase
    mdot, vdot, dT, hv_used = rates.mdot, rates.vdot, rates.dT, rates.hv_used
    absorbed, vapour, wall_heat = wall_uptake(dt, f, rates, phase)
    evaporated = 0.0
    enthalpy = 0.0
    latent = 0.0
    for i in range(m.size):
        ph = phase[i]
        if ph == BOUNDARY:
            continue
        md = f * mdot[i]
        if vcp:  # c_p(T): h += dt c_p dT/dt, T = h^-1 (physics/enthalpy.py)
            T[i] = temperature(h_of(T[i], ht[ph]) + dt * (f * dT[i]) * heat_capacity(T[i], ht[ph]), ht[ph])
        else:
            T[i] += dt * (f * dT[i])
        if ph == GAS:
            M[i] += dt * (f * vdot[i])
            if frozen:
                # a fixed cell of stagnant gas at rho_g: the vapour displaces air
                Y[i] = M[i] / m[i]
                continue
        else:
            evaporated -= dt * md
            latent -= dt * md * hv_used[i]
        src = density_source(rho[i], m[i], f * rates.mrho[i])
        if frozen:
            rho[i] += dt * src
        else:
            drho[i] += src
        m[i] += dt * md
        if vcp:
            enthalpy += dt * md * h_of(T[i], ht[ph])
        else:
            enthalpy += dt * md * cp[ph] * T[i]
        if ph == GAS:
            Y[i] = M[i] / m[i]
    return absorbed, vapour, wall_heat, evaporated, enthalpy, latent


@njit(cache=True)
def largest_liquid_Y(Y, phase):
    """The largest Y (the surface's Y_s) over the liquid particles; 0 without liquid."""
    top = 0.0
    for i in range(Y.size):
        if phase[i] == LIQUID and Y[i] > top:
            top = Y[i]
    return top


class Transport:
    """The heat and mass transfer of a :class:`Simulation`: its set-up, the transport pass,
    the tallies of its budgets, and the stepping of K dt of transport in one flow step (one
    pass, Euler sub-steps or an RKL super-step)."""

    def _init_transfer(self):
        cfg, s = self.cfg, self.state
        ev = cfg.evaporation
        self.evaporation = bool(ev.enabled)
        self.frozen = self.evaporation and ev.frozen
        self.absorbed_mass = 0.0      # mass taken up by the Dirichlet walls (and the outlet) [kg/m]
        self.absorbed_vapour = 0.0    # its vapour [kg/m]
        self.outlet = 0               # gas particles that left through the open far field
        self.evaporated_mass = 0.0    # liquid mass turned to vapour [kg/m]
        self.wall_heat = 0.0          # heat conducted into the walls [J/m]
        self.transfer_enthalpy = 0.0  # sum of mdot c_p T dt: sensible heat moved with mass [J/m]
        self.latent_released = 0.0    # sum of h_v(T) dm over the evaporated mass [J/m] (h_v(T) tabulated)
        self.hv_table = NO_TABLE      # h_v(T) of the library's saturation law; empty: latent_heat
        self.radiation_heat = 0.0     # heat the surface absorbed from the surroundings [J/m] (physics/radiation.py)
        self.emissivity = float(cfg.liquid.emissivity) if ev.enabled else 0.0
        self.rad_power = 0.0          # the last transport pass's absorbed radiation [W/m]
        self.vapour_heat = 0.0        # sensible heat the gas took with the vapour [J/m] (vapour_enthalpy)
        self.vapour_heat_power = 0.0  # its rate in the last transport pass [W/m]
        self.merges = 0
        self.mass0 = float(s.m[s.phase != BOUNDARY].sum())
        n = s.n
        self.qdot = np.zeros(n)
        self.mdot = np.zeros(n)
        self.vdot = np.zeros(n)       # the vapour part of mdot
        self.mrho = np.zeros(n)       # the part of mdot that changes the density (phase_change_volume)
        self.hv_used = np.zeros(n)    # the latent heat each liquid particle's transfer took
        self.surface_area = np.zeros(n)  # the interface area each liquid particle carries (radiation)
        self.qrad = np.zeros(n)       # the radiation each liquid particle absorbs [W/m]
        self.band = np.zeros(n)       # V |grad c| of the colour band, and the gas side's hand-over weights
        self.band_share = np.zeros(n)
        self.dT = np.zeros(n)
        self.interface = np.zeros(n, np.int8)
        self.lap_corr = np.ones(n)    # the transport's Laplacian normalisation c_i (laplacian_correction)
        self.laplacian_correction = False
        self.ptr = np.zeros((n, 2))
        self.reservoir = 1.0
        self.mirror = None            # optional symmetry walls (see geometry.mirror_map)
        # [domain] matched_radius: the walls beyond R_c follow the outer solution (physics/far_field.py)
        self.matched = MatchedFarField(cfg, BOUNDARY) if cfg.domain.matched_radius else None
        self.K = float(ev.acceleration) if self.evaporation else 1.0  # the clock's factor (its ramp: clock_factor)
        self.ramp = float(ev.acceleration_ramp) if self.evaporation and not ev.frozen else 0.0
        self.substeps = 1             # transport passes of the last step
        self.stepping = ev.transport_stepping if self.evaporation else "euler"
        d = cfg.domain
        # the open far field (physics/open_far_field.py): an ambient reservoir at the walls
        self.open_far = bool(self.evaporation and ev.mass_transfer and not self.frozen and d.far_field_radius
                             and d.far_field_open)
        self.far_radius = d.matched_radius or d.far_field_radius
        self.far_centre = (cfg.droplets[0].x, cfg.droplets[0].y) if cfg.droplets else (0.0, 0.0)
        self.exchange = self.h * float(self.props.c[GAS]) if self.open_far else 0.0
        # an open far field's walls are the ambient's: they take the fluid's pressure, as
        # wall_pressure = "fluid" gives any wall (p_r walls slowed the strong drop's rate further)
        self.fluid_walls = cfg.numerics.wall_pressure == "fluid" or self.open_far
        ramp = surface_ramp(cfg) if self.evaporation else None
        self.surface_ramp = ramp.time if ramp else 0.0  # start-up of Y_s (theory/start_up.py)
        self.surface_ramp_note = ramp.note if ramp else ""
        if not self.evaporation:
            return
        self.saturation = Saturation.from_config(cfg)
        self.hv_table = self.saturation.latent_table
        self.saturation.update(s)
        self.k_pair = conductivity_table(self.props.k)
        self.laplacian_correction = bool(ev.laplacian_correction)
        self.reservoir = 2.0 if ev.reservoir_exchange == "interface" else 1.0
        if self.reservoir != 1.0:
            self.k_pair[GAS, BOUNDARY] = self.k_pair[BOUNDARY, GAS] = 4.0 * self.props.k[GAS]
            self.k_pair[LIQUID, BOUNDARY] = self.k_pair[BOUNDARY, LIQUID] = 4.0 * self.props.k[LIQUID]
        self.transport_model = TransportModel(
            self.k_pair, self.props.cp, self.props.D, self.eta2, self.reservoir, ev.heat_transfer, ev.mass_transfer,
            STEFAN_Y[ev.stefan_Y], cfg.liquid.latent_heat, ev.vapour_enthalpy,
            0 if self.frozen else VOLUME_MODES[ev.phase_change_volume], self.props.rho_ref[GAS], self.hv_table,
            self.variable_properties, self.variable_cp, self.h_tables)
        self.limits = fixed_limits(cfg, self.h, heat=ev.heat_transfer, mass=ev.mass_transfer)
        if self.frozen:
            self.limits = {k: v for k, v in self.limits.items() if k in TRANSPORT_LIMITS}
        # the diffusion limit holds the Stefan factor of the surface Y it was set for
        # (fixed_limits); a surface that heats past it tightens the limit (update_transport_limit)
        self.diffusion_limit = self.limits.get("diffusion", math.inf)
        self.surface_Y_bound = surface_bound(cfg, ev.heat_transfer) if "diffusion" in self.limits else 1.0
        K = self.K
        transport = [v for k, v in self.limits.items() if k in TRANSPORT_LIMITS]
        self.dt_transport = min(transport) if transport else math.inf  # bound on K dt of one transport pass
        if K == 1.0 or self.frozen:
            # the transport limits bound the flow step itself (K = 1: the paper's step, unchanged)
            self.flow_limits = {k: (v / K if k in TRANSPORT_LIMITS else v) for k, v in self.limits.items()}
        else:
            # K > 1 sub-cycles the transport instead (see step())
            self.flow_limits = {k: v for k, v in self.limits.items() if k not in TRANSPORT_LIMITS} or {
                k: v / K for k, v in self.limits.items()}
        self.dt_fixed = min(self.flow_limits.values())
        if K != 1.0 and not self.frozen:
            self._check_substeps()
        # scratch of the sub-cycled step: mass before the step, summed scaled rates, source
        self._sub = SubstepScratch(np.empty(n), np.empty(n), np.empty((n, 2)), np.empty(n), np.empty(n),
                                   np.empty((n, 2)))
        self._stages = None           # the super-step's stored rates and start of step (allocated on first use)
        area = self.layout.cell_area  # the paper's V = (spacing)^2 on the square lattice
        self.m_ref = (cfg.liquid.rho * area, cfg.gas.rho * area)
        self.energy0 = self.energy_total()
        self.liquid_mass0 = float(s.m[s.phase == LIQUID].sum())
        self.vapour0 = float(s.M[s.phase == GAS].sum())

    def update_transport_limit(self) -> None:
        """The diffusion limit at the surface's Y now: 0.125 h^2 (1 - Y_top) / D holds the
        Stefan factor 1/(1 - Y) of eqs. 10 and 12 at the largest liquid Y_s (the largest Y
        any pair's Y* can take). It is set at the start for the initial or wet-bulb Y_s
        (:func:`evapsph.theory.outflow.surface_bound`); a drop that heats past its wet bulb
        toward the saturation cap needs up to (1 - Y_bound)/(1 - cap) times more transport
        passes (6.6 for the 1 MPa heptane sphere, wet bulb 0.67, cap 0.95); a strip held at
        the start's limit went unstable (tests/test_transport_limit.py). A surface at or below the bound leaves every limit as it was."""
        if not math.isfinite(self.diffusion_limit):
            return
        s = self.state
        top = largest_liquid_Y(s.Y, s.phase)
        scale = (1.0 - top) / (1.0 - self.surface_Y_bound) if top > self.surface_Y_bound else 1.0
        limit = self.diffusion_limit * scale
        if limit == self.limits["diffusion"]:
            return
        self.limits["diffusion"] = limit
        self.dt_transport = min(v for k, v in self.limits.items() if k in TRANSPORT_LIMITS)
        if "diffusion" in self.flow_limits and (self.K == 1.0 or self.frozen):
            self.flow_limits["diffusion"] = limit / self.K
            self.dt_fixed = min(self.flow_limits.values())

    def _check_substeps(self) -> None:
        """Refuse a clock whose transport would take more than SUBSTEPS_MAX sub-steps per
        flow step: the run would crawl with no gain over K = 1 (one line, naming the key)."""
        need = self.K * self.dt_fixed / self.dt_transport
        if need > SUBSTEPS_MAX:
            name = min((k for k in self.limits if k in TRANSPORT_LIMITS), key=self.limits.get)
            raise ConfigError(f"[evaporation] acceleration = {self.K:g} needs {need:.3g} transport sub-steps "
                              f"per flow step (at most {SUBSTEPS_MAX}): the {name} limit "
                              f"({self.dt_transport:.3g} s) is far below the flow's ({self.dt_fixed:.3g} s); "
                              f"lower the acceleration, or check the conductivities, heat capacities "
                              f"and diffusivity")

    def rates(self) -> TransportRates:
        """The transport pass's outputs (:class:`evapsph.engine.records.TransportRates`)."""
        return TransportRates(self.qdot, self.mdot, self.vdot, self.dT, self.interface, self.ptr, self.hv_used, self.mrho)

    def compute_transfer(self):
        """Y_s(T_l), then the transport pass (eqs. 5, 6, 10, 12)."""
        s, ev = self.state, self.cfg.evaporation
        self.saturation.update(s)
        if self.t < self.surface_ramp:
            ramp_liquid_Y(s.Y, s.phase, self.cfg.gas.Y0, self.t / self.surface_ramp)
        if self.matched is not None:
            self.matched.apply(s)
        phase = s.phase
        if self.mirror is not None:
            # symmetry walls take the state and the phase of their image (transport only)
            w = np.flatnonzero(self.mirror >= 0)
            src = self.mirror[w]
            for arr in (s.T, s.Y, s.m, s.rho):
                arr[w] = arr[src]
            phase = s.phase.copy()
            phase[w] = s.phase[src]
        rows, fl = self.neighbours.rows, self.fields(phase=phase)
        if self.variable_properties:  # k and D at the temperatures of this pass (the viscosity: compute_rates)
            self.local_property("k", phase, self.k_local)
            self.local_property("D", phase, self.D_local)
        self.passes.transport_pass(rows, fl, self.lap_corr, self.transport_model, self.local(),
                                   self.exchange / self.clock_factor() if self.exchange else 0.0, self.rates())
        if self.emissivity > 0.0:
            self.passes.surface_band_pass(rows, fl, self.band, self.band_share)
            self.passes.radiation_pass(rows, fl, self.band, self.band_share,
                                       self.h_tables[LIQUID] if self.variable_cp else self.props.cp[LIQUID:LIQUID + 1],
                                       self.emissivity, self.cfg.gas.T0, ev.heat_transfer, self.surface_area,
                                       self.qrad, self.dT)
            self.rad_power = float(self.qrad.sum()) if ev.heat_transfer else 0.0
        if ev.vapour_enthalpy and ev.heat_transfer:
            # the gas's dT beyond conduction: (mdot / m_g)(T_l - T_g), heat the tallies do not hold
            gas = s.phase == GAS
            if self.variable_cp:
                cp_gas = np.empty(int(gas.sum()))
                heat_capacities(s.T[gas], s.phase[gas], self.h_tables, cp_gas)
            else:
                cp_gas = self.props.cp[GAS]
            self.vapour_heat_power = float((s.m[gas] * cp_gas * self.dT[gas] - self.qdot[gas]).sum())
        if self.matched is not None:
            self.matched.absorb(s, self.vdot, self.qdot)

    def _heat_in(self, weight: float) -> tuple[float, float]:
        """The heat from outside the particles over a pass of ``weight`` (dt times the clock's
        factor): radiation and the vapour's sensible heat, the last two entries of a budget."""
        return weight * self.rad_power, weight * self.vapour_heat_power

    def _tally(self, budget) -> None:
        """Add a transport pass's budget: the transfer's six increments, then the heat in."""
        absorbed, vapour, wall_heat, evaporated, enthalpy, latent, radiation, vapour_heat = budget
        self.absorbed_mass += absorbed
        self.absorbed_vapour += vapour
        self.wall_heat += wall_heat
        self.evaporated_mass += evaporated
        self.transfer_enthalpy += enthalpy
        self.latent_released += latent
        self.radiation_heat += radiation
        self.vapour_heat += vapour_heat

    def transport_plan(self, K_dt: float) -> tuple[str, int]:
        """How a flow step's K dt of transport is taken, and in how many passes: one pass
        ("single") within the explicit limit; past it (K > 1, not frozen) the super-step of
        ``transport_stepping`` ("rkl2", "rkl1") where it takes fewer passes than the
        ceil(K dt / limit) Euler sub-steps, else those ("euler")."""
        if not (self.evaporation and not self.frozen and self.K != 1.0 and K_dt > self.dt_transport):
            return "single", 1
        need = K_dt / self.dt_transport
        nsub = math.ceil(need * (1 - 1e-12))
        if nsub > 2 and self.stepping in ("rkl2", "rkl1"):
            stages = rkl2_stages(need) if self.stepping == "rkl2" else rkl1_stages(need)
            if stages < nsub:
                return self.stepping, stages
        return ("euler", nsub) if nsub > 1 else ("single", 1)

    def _integrate_pass(self, dt: float, f: float, frozen: bool, drho: np.ndarray) -> None:
        """Integrate one transport pass's rates times f over dt (:func:`integrate_transfer`),
        its mass source into ``drho``, and tally its budget."""
        self._tally(integrate_transfer(dt, f, self.fields(), self.rates(), self.props.cp, frozen, drho,
                                       self.variable_cp, self.h_tables)
                    + self._heat_in(dt * f))

    def _step_multipass(self, how: str, dt: float, passes: int, K: float) -> None:
        """One flow step dt whose K dt of transport takes ``passes`` passes: an RKL
        super-step (``how`` "rkl2" or "rkl1") or Euler sub-steps ("euler")."""
        if how == "euler":
            self._step_subcycled(dt, passes, K)
        else:
            self._step_superstep(dt, passes, K)

    def _step_subcycled(self, dt: float, nsub: int, K: float) -> None:
        """One flow step dt with ``nsub`` transport sub-steps of K dt / nsub each.

        The sub-steps run first, on the positions and velocities at the start of the
        step (the first uses the rates already computed): each updates T, m, M and Y
        and adds its share of the mass source to the density rate. The kick then uses
        the whole step's transferred mass and the momentum it carried,
        (m v)_new = m_0 v + dt m_0 a + sum of the sub-steps' carried momentum,
        so mass, vapour, energy and momentum budgets hold as in the single-pass step."""
        s = self.state
        f = K / nsub
        sub = self._sub
        m0, mdot_sum, ptr_sum, src, tmp, tmp2 = sub.m0, sub.mdot_sum, sub.ptr_sum, sub.src, sub.tmp, sub.tmp2
        m0[:] = s.m
        mdot_sum[:] = 0.0
        ptr_sum[:] = 0.0
        src[:] = 0.0
        for k in range(nsub):
            if k:
                self.compute_transfer()
            mdot_sum += np.multiply(self.mdot, f, out=tmp)
            ptr_sum += np.multiply(self.ptr, f, out=tmp2)
            self._integrate_pass(dt, f, False, src)
        self._kick_and_drift_transferred(dt, m0, mdot_sum, ptr_sum, src)

    def _kick_and_drift_transferred(self, dt, m0, mdot_sum, ptr_sum, src) -> None:
        """The end of a step whose transport ran in several passes: the kick with the whole
        step's transferred mass (m0 + dt mdot_sum) and the momentum it carried (ptr_sum),
        the wall and CSF impulses, continuity and XSPH, the density source, the drift."""
        s = self.state
        wall, csf = force_sums(m0, self.acc, self.acc_st, s.phase)
        self.wall_impulse += dt * wall + dt * wall_sum(ptr_sum, s.phase, 1.0)
        self.csf_impulse += dt * csf
        kick_transfer(dt, 1.0, s.v, m0, mdot_sum, ptr_sum, s.phase, self.acc, self.acc_st, *self.gravity)
        self._kinematics()
        self.drho += src
        self._drift(dt)

    def _step_superstep(self, dt: float, stages: int, K: float) -> None:
        """One flow step dt whose transport (K dt) is one RKL2 (or RKL1) super-step of
        ``stages`` passes (:mod:`evapsph.engine.supersteps`), on the positions and velocities at the
        start of the step (the first pass uses the rates already computed). The stages
        evolve m, M and E = m c_p T; the kick then uses the super-step's mass and carried
        momentum as in :meth:`_step_subcycled`, and every tally is the same weighted sum
        of the passes', so the budgets hold as with sub-steps."""
        s, n = self.state, self.state.n
        W = rkl2_weights(stages) if self.stepping == "rkl2" else rkl1_weights(stages)
        if self._stages is None or self._stages[0].shape[0] < stages or self._stages[0].shape[1] != n:
            self._stages = SuperstepScratch(*(np.zeros((stages, n)) for _ in range(3)), *(np.empty(n) for _ in range(3)))
        st, sub = self._stages, self._sub
        m0, E0, M0 = st.m0, st.E0, st.M0
        msum, ptr_sum, src, tmp2 = sub.mdot_sum, sub.ptr_sum, sub.src, sub.tmp2
        cp, vcp, ht = self.props.cp, self.variable_cp, self.h_tables
        m0[:] = s.m
        M0[:] = s.M
        if vcp:
            enthalpies(s.m, s.T, s.phase, ht, E0)  # m h(T), as energy_total sums it
        else:
            np.multiply(s.m, cp[s.phase], out=E0)  # (m c_p) T, as energy_total sums it
            E0 *= s.T
        ptr_sum[:] = 0.0
        src[:] = 0.0
        budget = np.zeros(8)
        for k in range(stages):
            if k:
                stage_state(dt, W[k], k, st, self.fields(), cp, msum, vcp, ht)
                self.compute_transfer()
            wk = W[stages, k]
            budget += stage_rates(k, K, wk, self.fields(), cp, self.rates(), st, src, vcp, ht) + self._heat_in(wk * K)
            ptr_sum += np.multiply(self.ptr, wk * K, out=tmp2)
        stage_state(dt, W[stages], stages, st, self.fields(), cp, msum, vcp, ht)
        self._tally(tuple(dt * budget))
        self._kick_and_drift_transferred(dt, m0, msum, ptr_sum, src)
