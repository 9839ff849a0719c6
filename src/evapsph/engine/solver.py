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

With ``[evaporation] enabled`` the step also evaluates the heat and mass transfer
before the kick and integrates it, under the evaporation clock
(:mod:`evapsph.engine.transport`), and after the Shepard filter merges light liquid
particles and splits as many heavy gas particles (section 3.2,
:mod:`evapsph.engine.topology`).

The pair forces are antisymmetric and the walls' share is tallied in
``wall_impulse``, so fluid momentum + wall impulse is conserved to round-off (the CSF
force, which is not pairwise, is tallied separately in ``csf_impulse``).
"""
from __future__ import annotations

import math

import numpy as np

from evapsph.physics import kernels
from evapsph.config import Config
from evapsph.physics.equation_of_state import update_pressure, update_pressure_expanding
from evapsph.engine.geometry import Layout, build_particles
from evapsph.engine.guard import SimulationUnstable, particle_bound  # noqa: F401 (SimulationUnstable: the engine's error)
from evapsph.engine.neighbours import NeighbourList
from evapsph.physics.momentum import pair_table
from evapsph.engine.rates import passes
from evapsph.physics.axisymmetric import hoop_density_rate, hoop_viscous, reflect_at_axis
from evapsph.physics.shepard import shepard_filter
from evapsph.physics.shifting import SHIFT_MAX, SHIFT_PHASES, shift_positions
from evapsph.physics.wall_pressure import fluid_wall_pressure
from evapsph.engine.state import BOUNDARY, LIQUID, Particles, PhaseTable
from evapsph.engine.timestep import fixed_limits, force_limit, max_acceleration
from evapsph.engine.audit import Audits
from evapsph.engine.restart import Restart
from evapsph.engine.topology import Topology
from evapsph.engine.transport import Transport
from evapsph.engine.integrate import force_sums, kick, kick_transfer, wall_sum, drift
from evapsph.engine.records import Fields, ForceModel, Forces, LocalProperties, Surface
from evapsph.physics.enthalpy import enthalpy_tables
from evapsph.physics.marangoni import linear_surface_tension, tabulated_surface_tension
from evapsph.physics.properties import local_property, mixture_property
from evapsph.physics.saturation import make_table


class Simulation(Transport, Topology, Restart, Audits):
    """A configured particle system that can be stepped: the order of one step and the
    flow's integration here; the heat and mass transfer and its stepping
    (:mod:`evapsph.engine.transport`), particle topology (:mod:`evapsph.engine.topology`),
    checkpoints (:mod:`evapsph.engine.restart`) and audits (:mod:`evapsph.engine.audit`) in
    their parts.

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
        # the mass the pair sums take: m / r (per radian, per unit meridian area) in
        # axisymmetric runs, m itself in planar ones
        self.areal_mass = np.empty(n) if self.axis else particles.m
        self.ring_radius = np.empty(n if self.axis else 1)  # the pair terms' ring weight r (read in axisymmetric runs only)
        self.hoop = np.zeros((n, 2) if self.axis else (1, 2))
        self.colour = np.empty(n)
        self.paint_colour()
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
        # particle shifting (physics/shifting.py): whom it moves (0: off) and its grad C
        self.shifting = SHIFT_PHASES[num.shifting_phases] if num.shifting > 0.0 else 0
        self.grad_c = np.zeros((n, 2) if self.shifting else (1, 2))
        self._rho_tmp = np.empty(n)
        self.csf_on = bool(num.surface_tension and cfg.liquid.sigma > 0)
        self.eta2 = (num.eta * self.h) ** 2
        # [evaporation] variable_properties: k, D and mu per particle from the fluids' tables (physics/properties.py)
        tables = cfg.property_tables
        self.variable_properties = tables is not None
        # (liquid, gas) table of each property; a liquid particle's D is 0
        self.property_tables = {key: (make_table(tables["T"], tables[liquid] if liquid else 0.0 * tables["D"]),
                                      make_table(tables["T"], tables[gas]))
                                for key, liquid, gas in (("k", "k_liquid", "k_gas"), ("D", None, "D"),
                                                         ("mu", "mu_liquid", "mu_gas"))} if tables else {}
        # sigma(T) and its Marangoni stress (physics/marangoni.py): the linear law of a
        # nonzero sigma_T, else with variable_properties the liquid's table where it varies
        liq = cfg.liquid
        self.sigma_table = (make_table(tables["T"], tables["sigma"]) if tables is not None and liq.sigma_T == 0.0
                            and np.ptp(tables["sigma"]) > 0.0 else None)
        self.marangoni = self.csf_on and (liq.sigma_T != 0.0 or self.sigma_table is not None)
        self.sigma_local = np.zeros(n if self.marangoni else 1)
        self.acc_marangoni = np.zeros((n, 2) if self.marangoni else (1, 2))
        # the gas's k and mu mixed with the vapour's at each particle's Y (physics/properties.py),
        # where the tables carry the vapour's
        self.vapour_tables = ({key: make_table(tables["T"], tables[key + "_vapour"]) for key in ("k", "mu")}
                              if tables is not None and "k_vapour" in tables else None)
        # c_p(T): the energy carried as enthalpy (physics/enthalpy.py), where a table varies
        self.variable_cp = tables is not None and (np.ptp(tables["cp_liquid"]) > 0 or np.ptp(tables["cp_gas"]) > 0)
        self.h_tables = (enthalpy_tables(tables["T"], tables["cp_gas"], tables["cp_liquid"]) if self.variable_cp
                         else np.zeros((3, 3)))
        self.k_local = np.zeros(n if tables else 1)
        self.D_local = np.zeros(n if tables else 1)
        self.mu_local = np.zeros(n if tables else 1)
        self.force_model = ForceModel(
            pair_table(self.props.mu), self.eta2, num.pressure_average == "density",
            num.viscosity == "full", self.kgc, self.csf_on and num.cross_phase_pressure != "plain",
            num.cross_phase_pressure == "balanced", num.artificial_stress_eps, num.artificial_stress_eps2,
            num.artificial_stress_n, self.props.p_ref if num.artificial_stress_pressure == "gauge" else 0.0,
            1.0 / self.w_dx, self.csf_on, cfg.liquid.sigma, cfg.liquid.rho, cfg.gas.rho, self.variable_properties,
            self.marangoni, num.artificial_viscosity, np.array(self.props.c, dtype=np.float64), self.h)
        self.limits = fixed_limits(cfg, self.h)
        self.dt_fixed = min(self.limits.values())
        self.gravity = tuple(float(g) for g in cfg.domain.gravity)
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

    # --- the models, in order -------------------------------------------------------
    def compute_rates(self):
        """Neighbour list, smoothed colour, normals, then forces and CSF (steps 1-3)."""
        s, nl, num = self.state, self.neighbours, self.cfg.numerics
        self.refresh_neighbours()
        if self.variable_properties:
            self.local_property("mu", s.phase, self.mu_local)
        if self.fluid_walls:
            # the walls take the fluid's pressure (and the density and volume that go with it)
            fluid_wall_pressure(nl.rows, self.fields(), self.props.rho_ref[BOUNDARY], self.props.c[BOUNDARY],
                                self.props.p_ref, *self.gravity)
            np.divide(self.areal_mass, s.rho, out=self.V)
        csf = self.csf_on
        if csf:
            rows, fl = nl.rows, self.fields()
            self.passes.normals_pass(rows, fl, self.cbar, self.colour, num.normal_threshold / self.h, self.kgc,
                                     self.L, self.normal, self.unit_normal, self.colour_gradient)
            self.passes.curvature_pass(rows, fl, self.unit_normal, num.curvature == "corrected", self.kappa_raw)
            if self.axis:
                self.passes.hoop_curvature_pass(rows, fl, self.normal, self.unit_normal, self.w0, self.kappa_raw)
            if num.curvature_smoothing:
                self.passes.smooth_curvature_pass(rows, fl, self.normal, self.unit_normal, self.kappa_raw, self.w0,
                                                  self.kappa)
            else:
                self.kappa[:] = self.kappa_raw
            if self.marangoni:
                self.surface_tension_field()
        self.compute_forces()

    def surface_tension_field(self):
        """Each particle's sigma at its temperature, and the Marangoni acceleration of the
        band from its gradient (physics/marangoni.py)."""
        s, num, liq = self.state, self.cfg.numerics, self.cfg.liquid
        if self.sigma_table is not None:
            tabulated_surface_tension(s.T, self.sigma_table, self.sigma_local)
        else:
            linear_surface_tension(s.T, liq.sigma, liq.sigma_T, liq.T0, self.sigma_local)
        colour = num.csf_gradient == "colour"
        self.passes.marangoni_pass(self.neighbours.rows, self.fields(), self.sigma_local, self.unit_normal,
                                  self.colour_gradient if colour else self.normal, 2.0 if self.axis and colour else 1.0,
                                  liq.rho + self.cfg.gas.rho, self.kgc, self.L, self.acc_marangoni)

    def compute_forces(self):
        """Pressure, viscosity, artificial stress and CSF accelerations (step 3), from the
        neighbour list, normals and curvature already in place."""
        s, num = self.state, self.cfg.numerics
        csf_grad = self.colour_gradient if num.csf_gradient == "colour" else self.normal
        self.passes.force_pass(self.neighbours.rows, self.fields(), self.L,
                               Surface(self.unit_normal, self.kappa, csf_grad, self.sigma_local, self.acc_marangoni),
                               self.force_model, self.local(),
                               Forces(self.acc, self.acc_st, self.hoop))
        if self.axis:
            hoop_viscous(s.x, s.v, s.rho, s.phase, self.mu_local if self.variable_properties else self.props.mu,
                         self.variable_properties, self.acc)

    def paint_colour(self):
        """The colour c of eq. (13): 1 on liquid, 0 on gas; a wall takes 1 below a pool's
        surface (``domain.liquid_depth``), so that the pool's walls are no interface (a
        contact angle of 90 degrees), and 0 elsewhere."""
        s = self.state
        np.copyto(self.colour, s.phase == LIQUID)
        depth = self.cfg.domain.liquid_depth
        if depth:
            self.colour[(s.phase == BOUNDARY) & (s.x[:, 1] < depth)] = 1.0

    def local_property(self, key: str, phase, out) -> None:
        """Each particle's k, mu or D at its temperature (``variable_properties``): the liquid's
        table on liquid particles; on gas and wall particles the carrier's, mixed for k and mu
        with the vapour's at the particle's Y where the tables carry the vapour's."""
        s = self.state
        liquid, gas = self.property_tables[key]
        if self.vapour_tables is not None and key != "D":
            cfg = self.cfg
            mixture_property(s.T, s.Y, phase, liquid, gas, self.vapour_tables[key], self.property_tables["mu"][1],
                             self.vapour_tables["mu"], cfg.liquid.molar_mass, cfg.gas.molar_mass, out)
        else:
            local_property(s.T, phase, liquid, gas, out)

    def local(self) -> LocalProperties:
        """Each particle's k, D and mu (:class:`evapsph.engine.records.LocalProperties`)."""
        return LocalProperties(self.k_local, self.D_local, self.mu_local)

    def fields(self, m=None, phase=None) -> Fields:
        """The particle fields as the loops take them (:class:`evapsph.engine.records.Fields`):
        the state's, with the pair sums' mass ``m`` and ``phase`` where given."""
        s = self.state
        return Fields(s.x, s.v, s.rho, s.m if m is None else m, self.V, s.p, s.phase if phase is None else phase,
                      s.T, s.Y, s.M, self.ring_radius)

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
        lap = (self.eta2, self.lap_corr) if self.laplacian_correction else ()
        self.neighbours.update(s.x, self.V, self.colour, self.cfg.numerics.colour_normalised, self.cbar,
                               *lap, grad_corr=self.L if self.kgc else None)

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

    def shepard_density(self, out: np.ndarray) -> np.ndarray:
        """The same-phase Shepard filter's density (eq. 20) on the current neighbour rows,
        written into ``out`` (the state keeps its own)."""
        nl, s = self.neighbours, self.state
        shepard_filter(nl.start, nl.end, nl.nbr, nl.w, self.areal_mass, s.rho, s.phase, self.w0, out)
        return out

    def step(self, dt_max: float = math.inf) -> float:
        """Advance one step (at most ``dt_max``); returns the step taken."""
        s = self.state
        # 1-3: neighbours and kernel values, surface tension, forces (frozen: no flow)
        if self.frozen:
            self.refresh_neighbours()
        else:
            self.compute_rates()
        # Y_s(T_l) and the transport rates: heat, mass, the momentum the mass carries
        if self.evaporation:
            self.compute_transfer()
            self.update_transport_limit()
        # 4: the flow step, and how its K dt of transport is taken
        dt = self.choose_dt(dt_max)
        K = self.clock_factor()
        how, self.substeps = self.transport_plan(K * dt)
        # 5: kick, continuity and XSPH, drift; T, m, M integrated
        if how == "single":
            self._step_single(dt, K)
        else:
            self._step_multipass(how, dt, self.substeps, K)
        self.step_count += 1
        self.flow_t += dt
        self.t += dt_max if dt == dt_max / K else K * dt  # land on dt_max exactly
        self.dt = K * dt
        self.guard()
        # 6: the Shepard filter, then the changes of topology
        if self.shepard_every and self.step_count % self.shepard_every == 0:
            s.rho[:] = self.shepard_density(self._rho_tmp)
        if self.merging:
            self.merge_split()
        if self.refine:
            self.refine_rings()
        if self.open_far:
            self.let_out()  # last: like the refinement, it renumbers the particles
        # the equation of state (eq. 8) on the new densities
        liq = self.cfg.liquid
        if liq.expansion_coefficient:
            update_pressure_expanding(s.rho, s.phase, s.T, self.props.rho_ref, self.props.c, self.props.p_ref,
                                      liq.expansion_coefficient, liq.T0, s.p)
        else:
            update_pressure(s.rho, s.phase, self.props.rho_ref, self.props.c, self.props.p_ref, s.p)
        return dt

    def _step_single(self, dt: float, K: float) -> None:
        """Step 5 with the transport in one pass (K = 1 is the paper's step): the kick (with
        the transferred mass and the momentum it carries), continuity and XSPH with the
        kicked velocities, the transfer's integration, the drift."""
        s = self.state
        if not self.frozen:
            wall, csf = force_sums(s.m, self.acc, self.acc_st, s.phase)
            self.wall_impulse += dt * wall
            self.csf_impulse += dt * csf
            if self.evaporation:
                self.wall_impulse += dt * wall_sum(self.ptr, s.phase, K)
                kick_transfer(dt, K, s.v, s.m, self.mdot, self.ptr, s.phase, self.acc, self.acc_st, *self.gravity)
            else:
                kick(dt, s.v, s.phase, self.acc, self.acc_st, *self.gravity)
            self._kinematics()
        if self.evaporation:
            self._integrate_pass(dt, K, self.frozen, self.drho)
        if not self.frozen:
            self._drift(dt)

    def _kinematics(self) -> None:
        """Continuity and XSPH with the kicked velocities (eqs. 3, 21; the hoop term of
        continuity in axisymmetric runs)."""
        s, nl = self.state, self.neighbours
        self.passes.kinematic_pass(nl.rows, self.fields(m=self.areal_mass), self.cfg.numerics.xsph_eps, self.shifting,
                                   self.drho, self.xsph, self.grad_c)
        if self.axis:
            hoop_density_rate(s.x, s.v, s.rho, self.V, s.phase, self.hoop, self.drho)

    def shift_coefficient(self, dt: float) -> float:
        """beta h^2 dt / dt_a of particle shifting (physics/shifting.py) for a flow step dt."""
        return self.cfg.numerics.shifting * self.h ** 2 * dt / self.limits["acoustic"]

    def _drift(self, dt: float) -> None:
        s = self.state
        drift(dt, s.x, s.v, s.rho, s.phase, self.drho, self.xsph)
        if self.shifting:  # down grad C from the kinematic pass (this step's rows and positions)
            shift_positions(s.x, self.grad_c, self.shift_coefficient(dt), SHIFT_MAX * self.cfg.domain.dx)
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
