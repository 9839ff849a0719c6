"""The solver: orders the models of one step (docs/model.md section 10) and integrates.

One step:

1. neighbour search: cell-linked list and the CSR pair list with W and grad W;
2. surface tension: smoothed colour (eq. 13) -> normals (eq. 14) -> curvature and CSF
   force (eqs. 15-16);
3. forces in one fused pass: momentum (eq. 4) and artificial stress (eqs. 17-19);
4. time step from every limit of section 9;
5. symplectic (semi-implicit) Euler: kick u <- u + dt a; then, with the new velocity,
   the continuity (eq. 3) and XSPH (eq. 21) pass; drift rho <- rho + dt drho/dt and
   r <- r + dt (u + XSPH); p from eq. (8);
6. every ``shepard_every`` steps the same-phase Shepard filter (eq. 20).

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

The pair forces are antisymmetric and the walls' share is tallied in
``wall_impulse``, so fluid momentum + wall impulse is conserved to round-off (the CSF
force, which is not pairwise, is tallied separately in ``csf_impulse``).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from evapsph.physics import kernels
from evapsph.analysis.start_up import surface_ramp
from evapsph.config import Config, ConfigError
from evapsph.physics.equation_of_state import update_pressure
from evapsph.physics.far_field import MatchedFarField
from evapsph.engine.geometry import Layout, build_particles
from evapsph.engine.guard import SimulationUnstable, particle_bound  # noqa: F401 (SimulationUnstable: the engine's error)
from evapsph.engine.neighbours import NeighbourList
from evapsph.physics.momentum import pair_table
from evapsph.physics.energy import conductivity_table
from evapsph.physics.mass_transfer import STEFAN_Y
from evapsph.engine.rates import passes
from evapsph.physics.axisymmetric import hoop_density_rate, hoop_viscous, reflect_at_axis
from evapsph.physics.saturation import NO_TABLE, Saturation, ramp_liquid_Y
from evapsph.physics.shepard import shepard_filter
from evapsph.physics.wall_pressure import fluid_wall_pressure
from evapsph.engine.state import BOUNDARY, GAS, LIQUID, Particles, PhaseTable
from evapsph.engine.timestep import TRANSPORT_LIMITS, fixed_limits, force_limit, max_acceleration
from evapsph.engine.audit import Audits
from evapsph.engine.restart import Restart
from evapsph.engine.topology import Topology
from evapsph.engine.supersteps import rkl1_stages, rkl1_weights, rkl2_stages, rkl2_weights, stage_rates, stage_state


class SubstepScratch(NamedTuple):
    """Work arrays of the sub-cycled transport: the step's initial mass, the summed mass
    rate and carried momentum, the density source, and two temporaries."""
    m0: np.ndarray
    mdot_sum: np.ndarray
    ptr_sum: np.ndarray
    src: np.ndarray
    tmp: np.ndarray
    tmp2: np.ndarray


class SuperstepScratch(NamedTuple):
    """Work arrays of an RKL super-step: each stage's mass, energy and vapour rates, and
    the step's initial mass, energy and vapour mass."""
    Lm: np.ndarray
    LE: np.ndarray
    LM: np.ndarray
    m0: np.ndarray
    E0: np.ndarray
    M0: np.ndarray


# Most transport sub-steps one flow step may take (engine/clock.py): past it
# a run would crawl (each sub-step is a full transport pass); the paper's drop at K = 100 takes 6
SUBSTEPS_MAX = 1000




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
def integrate_transfer(dt, f, m, rho, T, Y, M, phase, mdot, vdot, qdot, dT, cp, frozen, drho, hv_used):
    """T, m, M, Y of the fluid (walls are Dirichlet) over dt with the transport rates
    times f (the evaporation clock; ``vdot`` the vapour part of ``mdot``); the mass source
    of eq. (3) goes into ``drho`` (or, frozen, straight into rho). Returns the budget
    increments (mass and vapour absorbed by the walls, heat conducted into them, evaporated
    mass, sum of mdot c_p T_new, latent heat of the evaporated mass at each particle's
    ``hv_used``)."""
    absorbed = 0.0
    vapour = 0.0
    wall_heat = 0.0
    evaporated = 0.0
    enthalpy = 0.0
    latent = 0.0
    for i in range(m.size):
        ph = phase[i]
        md = f * mdot[i]
        if ph == BOUNDARY:
            absorbed += dt * md
            vapour += dt * (f * vdot[i])
            wall_heat += dt * (f * qdot[i])
            continue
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
        src = rho[i] * md / m[i]
        if frozen:
            rho[i] += dt * src
        else:
            drho[i] += src
        m[i] += dt * md
        enthalpy += dt * md * cp[ph] * T[i]
        if ph == GAS:
            Y[i] = M[i] / m[i]
    return absorbed, vapour, wall_heat, evaporated, enthalpy, latent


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


class Simulation(Topology, Restart, Audits):
    """A configured particle system that can be stepped: the integration and the transport
    stepping here; particle topology (:mod:`evapsph.engine.topology`), checkpoints
    (:mod:`evapsph.engine.restart`) and audits (:mod:`evapsph.engine.audit`) in their parts.

    >>> sim = Simulation(load_config("static-droplet"))
    >>> sim.advance(1e-4)
    """

    def __init__(self, cfg: Config, particles: Particles | None = None, layout: Layout | None = None):
        self.cfg = cfg
        if particles is None:
            particles, layout = build_particles(cfg)
        self.state = particles
        self.layout = layout
        self.props = PhaseTable.from_config(cfg)
        num = cfg.numerics
        self.kernel_id = kernels.KERNEL_IDS[num.kernel]
        self.h = cfg.h
        self.norm = kernels.normalisation(self.kernel_id, self.h, 2)
        self.support = kernels.support_radius(self.kernel_id, self.h)
        self.w0 = kernels.w_and_dwdr(self.kernel_id, 0.0, self.h, self.norm)[0]
        self.w_dx = kernels.w_and_dwdr(self.kernel_id, cfg.domain.dx, self.h, self.norm)[0]
        self.axis = cfg.domain.geometry == "axisymmetric"
        self.passes = passes(self.axis)  # the pair passes compiled for this geometry
        self.neighbours = NeighbourList(layout.lo, layout.hi, self.support, self.kernel_id, self.h, self.norm,
                                        cfg.domain.dx, axis=self.axis)
        n = particles.n
        self.V = np.empty(n)
        # the pair sums' mass: the state's m (planar), or the areal m / r of a ring (axisymmetric)
        # the mass the pair sums take: m / r (per radian, per unit meridian area) in
        # axisymmetric runs, m itself in planar ones
        self.areal_mass = np.empty(n) if self.axis else particles.m
        self.ring_radius = np.empty(n if self.axis else 1)  # the pair terms' ring weight r (read in axisymmetric runs only)
        self.hoop = np.zeros((n, 2) if self.axis else (1, 2))
        self.colour = (particles.phase == LIQUID).astype(np.float64)
        self.cbar = np.zeros(n)
        self.normal = np.zeros((n, 2))
        self.colour_gradient = np.zeros((n, 2))
        self.unit_normal = np.zeros((n, 2))
        self.kappa = np.zeros(n)
        self.kappa_raw = np.zeros(n)
        self.acc_st = np.zeros((n, 2))
        self.kgc = bool(num.gradient_correction)
        self.L = np.zeros((n, 3))  # gradient correction L_i (xx, xy, yy), filled if self.kgc
        self.acc = np.zeros((n, 2))
        self.drho = np.zeros(n)
        self.xsph = np.zeros((n, 2))
        self._rho_tmp = np.empty(n)
        self.mu_pair = pair_table(self.props.mu)
        self.csf_on = bool(num.surface_tension and cfg.liquid.sigma > 0)
        self.limits = fixed_limits(cfg, self.h)
        self.dt_fixed = min(self.limits.values())
        self.gravity = tuple(float(g) for g in cfg.domain.gravity)
        self.eta2 = (num.eta * self.h) ** 2
        self.t = 0.0
        self.flow_t = 0.0
        self.step_count = 0
        self.dt = 0.0
        self.wall_impulse = np.zeros(2)
        self.csf_impulse = np.zeros(2)
        self.momentum0 = self.fluid_momentum()
        self.refinements = 0  # rings split plus rings merged by refine_rings
        self.max_particles = particle_bound(n, num.max_particle_growth)
        self._init_transfer()
        # axisymmetric runs refine their rings; planar ones refine where the open far field
        # changes the gas particles' masses (physics/open_far_field.py)
        self.refine = (self.axis or self.open_far) and bool(num.ring_refinement) and not self.frozen
        # frozen, nothing moves: no Shepard filter (the density follows the transferred mass,
        # each particle keeping its volume; the filter would move volume from the surface's
        # drained particles inward), no merging or ring refinement (a drained particle keeps its place)
        self.shepard_every = 0 if self.frozen else num.shepard_every
        self.merging = self.evaporation and self.cfg.evaporation.merge_split and not self.frozen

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
        self.hv_used = np.zeros(n)    # the latent heat each liquid particle's transfer took
        self.surface_area = np.zeros(n)  # the interface area each liquid particle carries (radiation)
        self.qrad = np.zeros(n)       # the radiation each liquid particle absorbs [W/m]
        self.band = np.zeros(n)       # V |grad c| of the colour band, and the gas side's hand-over weights
        self.band_share = np.zeros(n)
        self.dT = np.zeros(n)
        self.interface = np.zeros(n, np.int8)
        self.lap_corr = np.ones(n)
        self._lap_args = ()           # (eta^2, c_i) when the Laplacian correction is on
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
        self.surface_ramp = ramp.time if ramp else 0.0  # start-up of Y_s (analysis/start_up.py)
        self.surface_ramp_note = ramp.note if ramp else ""
        if not self.evaporation:
            return
        self.saturation = Saturation.from_config(cfg)
        self.hv_table = self.saturation.latent_table
        self.saturation.update(s)
        self.k_pair = conductivity_table(self.props.k)
        if ev.laplacian_correction:
            self._lap_args = (self.eta2, self.lap_corr)
        self.reservoir = 2.0 if ev.reservoir_exchange == "interface" else 1.0
        if self.reservoir != 1.0:
            self.k_pair[GAS, BOUNDARY] = self.k_pair[BOUNDARY, GAS] = 4.0 * self.props.k[GAS]
            self.k_pair[LIQUID, BOUNDARY] = self.k_pair[BOUNDARY, LIQUID] = 4.0 * self.props.k[LIQUID]
        self.limits = fixed_limits(cfg, self.h, heat=ev.heat_transfer, mass=ev.mass_transfer)
        if self.frozen:
            self.limits = {k: v for k, v in self.limits.items() if k in TRANSPORT_LIMITS}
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

    # --- the models, in order -------------------------------------------------------
    def compute_rates(self):
        """Neighbour list, smoothed colour, normals, then forces and CSF (steps 1-3)."""
        s, nl, num = self.state, self.neighbours, self.cfg.numerics
        self.refresh_neighbours()
        if self.fluid_walls:
            # the walls take the fluid's pressure (and the density and volume that go with it)
            fluid_wall_pressure(nl.start, nl.end, nl.nbr, nl.w, s.x, s.rho, s.phase, self.props.rho_ref[BOUNDARY],
                                self.props.c[BOUNDARY], num.p_ref, *self.gravity, s.p)
            np.divide(self.areal_mass, s.rho, out=self.V)
        csf = self.csf_on
        if csf:
            self.passes.normals_pass(nl.start, nl.end, nl.nbr, nl.g, s.x, self.V, self.cbar, self.colour,
                                     num.normal_threshold / self.h, s.phase, self.kgc, self.L,
                                     self.normal, self.unit_normal, self.colour_gradient)
            self.passes.curvature_pass(nl.start, nl.end, nl.nbr, nl.g, s.x, self.V, s.phase, self.unit_normal,
                                       num.curvature == "corrected", self.kappa_raw)
            if self.axis:
                self.passes.hoop_curvature_pass(nl.start, nl.end, nl.nbr, nl.w, s.x, self.V, self.normal, self.unit_normal,
                                                self.w0, self.kappa_raw)
            if num.curvature_smoothing:
                self.passes.smooth_curvature_pass(nl.start, nl.end, nl.nbr, nl.w, self.V, self.normal, self.unit_normal,
                                                  self.kappa_raw, self.w0, self.kappa)
            else:
                self.kappa[:] = self.kappa_raw
        self.compute_forces()

    def compute_forces(self):
        """Pressure, viscosity, artificial stress and CSF accelerations (step 3), from the
        neighbour list, normals and curvature already in place."""
        s, nl, num, cfg = self.state, self.neighbours, self.cfg.numerics, self.cfg
        csf = self.csf_on
        p0 = num.p_ref if num.artificial_stress_pressure == "gauge" else 0.0
        self.passes.force_pass(nl.start, nl.end, nl.nbr, nl.w, nl.g, s.x, s.v, s.rho, s.m, self.V, s.p,
                               s.phase, self.mu_pair, self.eta2, num.pressure_average == "density",
                               num.viscosity == "full", self.kgc, self.L, csf and num.cross_phase_pressure != "plain", num.cross_phase_pressure == "balanced",
                               num.artificial_stress_eps, num.artificial_stress_eps2, num.artificial_stress_n, p0, 1.0 / self.w_dx,
                               csf, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho,
                               self.unit_normal, self.kappa,
                               self.colour_gradient if num.csf_gradient == "colour" else self.normal,
                               self.ring_radius, self.hoop, self.acc, self.acc_st)
        if self.axis:
            hoop_viscous(s.x, s.v, s.rho, s.phase, self.props.mu, self.acc)

    def refresh_neighbours(self):
        """Volumes, then the pair kernel values with the smoothed colour (and the
        Laplacian normalisation of the transport pass when it is on)."""
        s = self.state
        if self.axis:
            self.ring_radius[:] = s.x[:, 0]
            np.divide(s.m, self.ring_radius, out=self.areal_mass)
        else:
            self.areal_mass = s.m
        np.divide(self.areal_mass, s.rho, out=self.V)
        self.neighbours.update(s.x, self.V, self.colour, self.cfg.numerics.colour_normalised, self.cbar,
                               *self._lap_args, grad_corr=self.L if self.kgc else None)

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
        nl = self.neighbours
        self.passes.transport_pass(nl.start, nl.end, nl.nbr, nl.g, s.x, s.v, s.m, s.rho, phase, s.T, s.Y, self.k_pair,
                                   self.props.cp, self.props.D, self.eta2, self.lap_corr, self.reservoir, ev.heat_transfer,
                                   ev.mass_transfer, STEFAN_Y[ev.stefan_Y], self.cfg.liquid.latent_heat, ev.vapour_enthalpy,
                                   self.ring_radius, self.qdot, self.mdot, self.dT, self.interface, self.ptr,
                                   self.exchange / self.clock_factor() if self.exchange else 0.0,
                                   self.props.rho_ref[GAS], self.vdot, self.hv_table, self.hv_used)
        if self.emissivity > 0.0:
            self.passes.surface_band_pass(nl.start, nl.end, nl.nbr, nl.g, nl.w, s.x, s.m, s.rho, phase,
                                          self.band, self.band_share)
            self.passes.radiation_pass(nl.start, nl.end, nl.nbr, nl.w, s.m, s.rho, phase, s.T, self.band,
                                       self.band_share, float(self.props.cp[LIQUID]), self.emissivity,
                                       self.cfg.gas.T0, ev.heat_transfer, self.surface_area, self.qrad, self.dT)
            self.rad_power = float(self.qrad.sum()) if ev.heat_transfer else 0.0
        if ev.vapour_enthalpy and ev.heat_transfer:
            # the gas's dT beyond conduction: (mdot / m_g)(T_l - T_g), heat the tallies do not hold
            gas = s.phase == GAS
            self.vapour_heat_power = float((s.m[gas] * self.props.cp[GAS] * self.dT[gas] - self.qdot[gas]).sum())
        if self.matched is not None:
            self.matched.absorb(s, self.vdot, self.qdot)

    def choose_dt(self, dt_max: float = math.inf) -> float:
        """The flow step: the smallest limit, and at most ``dt_max`` of transport time
        (dt_max / K of flow time)."""
        K = self.clock_factor()
        if self.frozen:
            return min(self.dt_fixed, dt_max / K)
        a_max = max_acceleration(self.acc, self.acc_st, self.state.phase, *self.gravity)
        return min(self.dt_fixed, force_limit(a_max, self.h), dt_max / K)

    def clock_factor(self) -> float:
        """The clock's factor now: 1 at t = 0 rising linearly to K at t = acceleration_ramp
        (K throughout without a ramp)."""
        if self.t >= self.ramp:
            return self.K
        return 1.0 + (self.K - 1.0) * (self.t / self.ramp)

    @property
    def flow_time(self) -> float:
        """Time the flow has advanced: the sum of the flow steps (t / K without a ramp)."""
        return self.flow_t if (self.ramp and self.K != 1.0) else self.t / self.K

    def binding_limit(self) -> str:
        """Name of the limit that sets the flow step now."""
        lim = dict(getattr(self, "flow_limits", self.limits))
        if not self.frozen:
            a_max = max_acceleration(self.acc, self.acc_st, self.state.phase, *self.gravity)
            lim["body force"] = force_limit(a_max, self.h)
        return min(lim, key=lim.get)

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

    def step(self, dt_max: float = math.inf) -> float:
        """Advance one step (at most ``dt_max``); returns the step taken."""
        s, num = self.state, self.cfg.numerics
        if self.frozen:
            self.refresh_neighbours()
        else:
            self.compute_rates()
        if self.evaporation:
            self.compute_transfer()
        dt = self.choose_dt(dt_max)
        K = self.clock_factor()
        how, self.substeps = self.transport_plan(K * dt)
        nl = self.neighbours
        if how in ("rkl2", "rkl1"):
            self._step_superstep(dt, self.substeps, K)
        elif how == "euler":
            self._step_subcycled(dt, self.substeps, K)
        else:
            if not self.frozen:
                wall, csf = force_sums(s.m, self.acc, self.acc_st, s.phase)
                self.wall_impulse += dt * wall
                self.csf_impulse += dt * csf
                if self.evaporation:
                    self.wall_impulse += dt * wall_sum(self.ptr, s.phase, K)
                    kick_transfer(dt, K, s.v, s.m, self.mdot, self.ptr, s.phase, self.acc, self.acc_st,
                                  *self.gravity)
                else:
                    kick(dt, s.v, s.phase, self.acc, self.acc_st, *self.gravity)
                self._kinematics()
            if self.evaporation:
                self._tally(integrate_transfer(dt, K, s.m, s.rho, s.T, s.Y, s.M, s.phase, self.mdot, self.vdot, self.qdot,
                                               self.dT, self.props.cp, self.frozen, self.drho, self.hv_used)
                            + self._heat_in(dt * K))
            if not self.frozen:
                self._drift(dt)
        self.step_count += 1
        self.flow_t += dt
        self.t += dt_max if dt == dt_max / K else K * dt  # land on dt_max exactly
        self.dt = K * dt
        self.guard()
        if self.shepard_every and self.step_count % self.shepard_every == 0:
            nl = self.neighbours
            shepard_filter(nl.start, nl.end, nl.nbr, nl.w, self.areal_mass, s.rho, s.phase, self.w0, self._rho_tmp)
            s.rho[:] = self._rho_tmp
        if self.merging:
            self.merge_split()
        if self.refine:
            self.refine_rings()
        if self.open_far:
            self.let_out()  # last: like the refinement, it renumbers the particles
        update_pressure(s.rho, s.phase, self.props.rho_ref, self.props.c, num.p_ref, s.p)
        return dt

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
            self._tally(integrate_transfer(dt, f, s.m, s.rho, s.T, s.Y, s.M, s.phase, self.mdot, self.vdot, self.qdot,
                                           self.dT, self.props.cp, False, src, self.hv_used)
                        + self._heat_in(dt * f))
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
        Lm, LE, LM, m0, E0, M0 = st.Lm, st.LE, st.LM, st.m0, st.E0, st.M0
        msum, ptr_sum, src, tmp2 = sub.mdot_sum, sub.ptr_sum, sub.src, sub.tmp2
        cp = self.props.cp
        m0[:] = s.m
        M0[:] = s.M
        np.multiply(s.m, cp[s.phase], out=E0)  # (m c_p) T, as energy_total sums it
        E0 *= s.T
        ptr_sum[:] = 0.0
        src[:] = 0.0
        budget = np.zeros(8)
        for k in range(stages):
            if k:
                stage_state(dt, W[k], k, m0, E0, M0, Lm, LE, LM, s.m, s.T, s.Y, s.M, s.phase, cp, msum)
                self.compute_transfer()
            wk = W[stages, k]
            budget += stage_rates(k, K, wk, s.m, s.rho, s.T, s.phase, cp, self.mdot, self.vdot, self.qdot, self.dT,
                                  Lm, LE, LM, src, self.hv_used) + self._heat_in(wk * K)
            ptr_sum += np.multiply(self.ptr, wk * K, out=tmp2)
        stage_state(dt, W[stages], stages, m0, E0, M0, Lm, LE, LM, s.m, s.T, s.Y, s.M, s.phase, cp, msum)
        self._tally(tuple(dt * budget))
        self._kick_and_drift_transferred(dt, m0, msum, ptr_sum, src)

    def _kinematics(self) -> None:
        """Continuity and XSPH with the kicked velocities (eqs. 3, 21; the hoop term of
        continuity in axisymmetric runs)."""
        s, nl = self.state, self.neighbours
        self.passes.kinematic_pass(nl.start, nl.end, nl.nbr, nl.w, nl.g, s.x, s.v, s.rho, self.areal_mass, self.V,
                                   self.cfg.numerics.xsph_eps, self.drho, self.xsph)
        if self.axis:
            hoop_density_rate(s.x, s.v, s.rho, self.V, s.phase, self.hoop, self.drho)

    def _drift(self, dt: float) -> None:
        s = self.state
        drift(dt, s.x, s.v, s.rho, s.phase, self.drho, self.xsph)
        if self.axis:
            reflect_at_axis(s.x, s.v, s.phase)

    def advance(self, t_end: float, max_steps: int = 0) -> None:
        """Step until ``t_end`` (exactly) or ``max_steps`` steps."""
        n0 = self.step_count
        while self.t < t_end:
            if t_end - self.t <= 1e-12 * t_end:
                self.t = t_end  # a round-off short: land on t_end (a loop "while sim.t < t" then ends)
                break
            self.step(t_end - self.t)
            if max_steps and self.step_count - n0 >= max_steps:
                break
