"""The radially symmetric transient drop: a 1D reference of the SPH model's continuum.

A drop of radius R(t) (a cylinder, n = 1, for planar runs; a sphere, n = 2, for
axisymmetric ones) inside a Dirichlet circle or sphere of radius R_inf, with constant
densities and properties (the model written out in docs/theory.md, "The radially
symmetric transient drop"):

* liquid, r < R, at rest: rho_l c_l dT/dt = r^-n d/dr (r^n k_l dT/dr);
* gas, R < r < R_inf, with the Stefan flow u = mdot'' (1/rho_g - 1/rho_l) (R/r)^n:
  rho_g (dY/dt + u dY/dr) = r^-n d/dr (r^n rho_g D dY/dr), and the same for T with k_g;
* interface: dR/dt = -mdot''/rho_l, T continuous, Y = Y_s(T) (the case's saturation law;
  during the case's surface start-up, :mod:`evapsph.theory.start_up`, it rises there
  from Y_inf as the SPH surface does),
  mdot'' (1 - Y_s) = -rho_g D dY/dr|_g and
  k_g dT/dr|_g - k_l dT/dr|_l + eps sigma_SB (T_inf^4 - T_s^4) = mdot'' h_v(T_s), with the
  case's emissivity (radiation from surroundings at T_inf, :mod:`evapsph.physics.radiation`;
  0 by default) and its latent heat, h_v(T) where the saturation law is the library's
  (the SPH model's table, :mod:`evapsph.physics.saturation`);
* r = R_inf: Y = Y_inf, T = T_inf; symmetry at r = 0.

The method. Each phase is mapped onto a fixed unit interval (Landau's transformation:
xi = r/R in the liquid, eta = (r - R)/(R_inf - R) in the gas), cut into finite volumes
whose faces move with the interface. The unknowns are what the model conserves, the
liquid's mass and each cell's V T and V Y, so that the discrete budgets (mass, vapour,
energy with the latent heat and what leaves through R_inf) are sums of telescoping face
fluxes and hold to round-off, not to the time integrator's tolerance. Face values are
central (second order; the Stefan flow's cell Peclet number u dr / D stays below
ln(1 + B) dr / R << 2), interface and outer gradients second-order one-sided. The
interface temperature solves the interface's energy balance with Y_s(T_s) inside each
evaluation (a scalar root, monotone in T_s). The system is stiff (diffusion across the
smallest cell against the drop's life) and smooth, so it is integrated by scipy's BDF
with error control, given the Jacobian's sparsity (banded, plus the few columns of the
interface cells and of R that every face's motion and Stefan flow depend on), which
makes each Jacobian a dozen evaluations whatever the grid. Grid: uniform in the liquid,
exponentially stretched toward the interface in the gas, where the transient fields are
steepest; both smooth maps, so the scheme stays second order.

``transient_drop(cfg)`` returns the history (the columns of the SPH ``history.csv``
where they apply: t, liquid_mass, equivalent_radius, d2, liquid_T_mean/min/max,
interface_T_mean, interface_Y_mean, evaporation_rate, gas_vapour_mass,
absorbed_vapour_mass), with the budgets' errors.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import csc_matrix, lil_matrix

from evapsph.theory.start_up import surface_ramp
from evapsph.physics.radiation import net_flux
from evapsph.physics.saturation import Saturation, SaturationLaw, latent_heat, mass_fraction


class NotRepresentable(ValueError):
    """A case the 1D reference cannot represent (two drops, a square drop, no round outer
    boundary, no evaporation); the message is one line naming the key and the fix."""


@dataclass(frozen=True)
class DropProblem:
    """The 1D problem's parameters (SI), from a config or given directly."""
    n: int                  # 1: cylinder (per unit depth), 2: sphere
    R0: float
    R_inf: float
    rho_l: float
    cp_l: float
    k_l: float
    rho_g: float
    cp_g: float
    k_g: float
    D: float
    T_l0: float
    T_inf: float
    Y_inf: float
    h_v: float
    saturation: SaturationLaw  # the law of physics.saturation.mass_fraction
    heat_transfer: bool = True
    mass_transfer: bool = True
    frozen: bool = False    # the interface held at R0 (the SPH frozen mode's reference)
    surface_ramp: float = 0.0  # start-up: Y at the surface rises from Y_inf to Y_s(T) over this time [s]
    #: variable properties: (T grid, k_l, k_g, D) on it, linear between the points and held at
    #: the ends as the SPH model's tables (physics/properties.py); None: the constants above
    tables: tuple | None = None
    #: the gas's k mixed with the vapour's at Y (physics/properties.py): (k_vapour, mu_gas,
    #: mu_vapour) on the tables' grid and (M_v, M_a); None: the carrier's k
    mixture: tuple | None = None
    #: c_p(T): the phases' enthalpy tables (gas, liquid; physics/enthalpy.py), the energy state
    #: V h instead of V T; None: the constant c_p above
    enthalpy: tuple | None = None
    #: h_v(T): the library's latent heat on a grid of 1/T (physics.saturation.tabulated's table);
    #: None: the constant h_v above
    latent_table: np.ndarray | None = None
    #: grey-body emissivity of the surface under surroundings at T_inf (physics/radiation.py)
    emissivity: float = 0.0

    def latent_heat(self, T):
        """h_v at the surface temperature T: the library's table, as the SPH model reads it (held
        at its ends: it stops at the critical point), or h_v."""
        if self.latent_table is None:
            return self.h_v
        return latent_heat(T, self.latent_table)

    def radiation(self, T_s):
        """The absorbed grey-body flux eps sigma_SB (T_inf^4 - T_s^4) [W/m^2] (0 without emissivity)."""
        return net_flux(self.emissivity, self.T_inf, T_s)

    def h_l(self, T):
        return self._h(T, self.enthalpy[1])

    def h_g(self, T):
        return self._h(T, self.enthalpy[0])

    @staticmethod
    def _h(T, table):
        from evapsph.physics.enthalpy import enthalpy

        return np.array([enthalpy(t, table) for t in np.atleast_1d(T)]) if np.ndim(T) else enthalpy(T, table)

    @staticmethod
    def _T(h, table):
        from evapsph.physics.enthalpy import temperature

        return np.array([temperature(v, table) for v in np.atleast_1d(h)])

    def conductivity_l(self, T):
        return np.interp(T, self.tables[0], self.tables[1]) if self.tables else self.k_l

    def conductivity_g(self, T, Y=0.0):
        if not self.tables:
            return self.k_g
        k_a = np.interp(T, self.tables[0], self.tables[2])
        if self.mixture is None:
            return k_a
        from evapsph.physics.properties import mixture_values

        grid = self.tables[0]
        (k_v, mu_a, mu_v), (M_v, M_a) = (np.atleast_1d(np.interp(T, grid, c)) for c in self.mixture[:3]), self.mixture[3:]
        Y, k_a = np.broadcast_to(np.atleast_1d(np.asarray(Y, dtype=np.float64)), k_v.shape), np.atleast_1d(k_a)
        out = np.empty(k_v.shape)
        mixture_values(k_v, k_a, mu_v, mu_a, np.ascontiguousarray(Y), M_v, M_a, out)
        return out if np.ndim(T) else float(out[0])

    def diffusivity(self, T):
        return np.interp(T, self.tables[0], self.tables[3]) if self.tables else self.D

    @property
    def solid_angle(self) -> float:
        """The factor from 'per radian (or steradian)' to the whole drop: 2 pi per unit depth, 4 pi."""
        return 2.0 * math.pi if self.n == 1 else 4.0 * math.pi

    def Y_s(self, T: float) -> float:
        return mass_fraction(T, self.saturation)

    def surface_Y(self, T: float, t: float) -> float:
        """The surface's mass fraction at time t: Y_s(T), or during the start-up
        (:mod:`evapsph.theory.start_up`) Y_inf + (t / t_r) (Y_s(T) - Y_inf)."""
        if t >= self.surface_ramp:
            return self.Y_s(T)
        return self.Y_inf + (t / self.surface_ramp) * (self.Y_s(T) - self.Y_inf)


def problem_from_config(cfg) -> DropProblem:
    """The 1D problem of a single-drop case (a :class:`evapsph.config.Config`); a case it
    cannot represent raises :class:`NotRepresentable`."""
    d, ev = cfg.domain, cfg.evaporation
    name = cfg.run.name
    if not ev.enabled:
        raise NotRepresentable(f"case '{name}' has no evaporation ([evaporation] enabled = false): the 1D reference is "
                          "of an evaporating drop; enable it")
    if len(cfg.droplets) != 1:
        raise NotRepresentable(f"case '{name}' has {len(cfg.droplets)} drops: the 1D reference is of one radially "
                          "symmetric drop; use a single-drop case")
    drop = cfg.droplets[0]
    if drop.shape != "circle":
        raise NotRepresentable(f"case '{name}' has a square drop: the 1D reference needs a round one ([[droplets]] radius)")
    if drop.mode or any(drop.velocity):
        raise NotRepresentable(f"case '{name}' starts its drop moving ([[droplets]] velocity/mode): the 1D reference is "
                          "of a drop at rest; set them to 0")
    axis = d.geometry == "axisymmetric"
    if d.far_field_radius:
        R_inf = d.far_field_radius
    elif not axis and abs(d.width - d.height) < 1e-9 * d.width and \
            abs(drop.x - 0.5 * d.width) < 1e-9 * d.width and abs(drop.y - 0.5 * d.height) < 1e-9 * d.width:
        from evapsph.theory.solutions import conformal_radius_square
        R_inf = conformal_radius_square(d.width)  # the square box's equivalent Dirichlet circle
    else:
        raise NotRepresentable(f"case '{name}': the 1D reference needs a round outer boundary: set [domain] "
                          "far_field_radius (or, planar, centre the drop in a square box)")
    liq, gas = cfg.liquid, cfg.gas
    t = cfg.property_tables
    tables = (t["T"], t["k_liquid"], t["k_gas"], t["D"]) if t else None
    mixture = ((t["k_vapour"], t["mu_gas"], t["mu_vapour"], liq.molar_mass, gas.molar_mass)
               if t and "k_vapour" in t else None)
    enthalpy = None
    sat = Saturation.from_config(cfg)
    if t and (np.ptp(t["cp_liquid"]) > 0 or np.ptp(t["cp_gas"]) > 0):
        from evapsph.physics.enthalpy import enthalpy_table

        enthalpy = (enthalpy_table(t["T"], t["cp_gas"]), enthalpy_table(t["T"], t["cp_liquid"]))
    return DropProblem(n=2 if axis else 1, R0=drop.radius, R_inf=R_inf, rho_l=liq.rho, cp_l=liq.cp, k_l=liq.k,
                       rho_g=gas.rho, cp_g=gas.cp, k_g=gas.k, D=gas.D, T_l0=liq.T0, T_inf=gas.T0, Y_inf=gas.Y0,
                       h_v=liq.latent_heat, saturation=sat.law,
                       heat_transfer=ev.heat_transfer, mass_transfer=ev.mass_transfer, frozen=ev.frozen,
                       surface_ramp=surface_ramp(cfg).time, tables=tables, mixture=mixture, enthalpy=enthalpy,
                       latent_table=sat.latent_table if sat.latent_table.size else None,
                       emissivity=liq.emissivity)


def _d1_coeffs(d1, d2):
    """f'(0) ~ a0 f(0) + a1 f(d1) + a2 f(d2): the one-sided three-point derivative (any signs)."""
    return -(d1 + d2) / (d1 * d2), d2 / (d1 * (d2 - d1)), -d1 / (d2 * (d2 - d1))


class TransientDrop:
    """The discretised 1D problem: ``TransientDrop(problem, cells_liquid, cells_gas).solve(times)``."""

    def __init__(self, prob: DropProblem, cells_liquid: int = 40, cells_gas: int = 120, stretch: float = 4.0):
        if cells_liquid < 4 or cells_gas < 4:
            raise ValueError("the 1D reference needs at least 4 cells in each phase")
        if not prob.R_inf > prob.R0 > 0:
            raise ValueError(f"the outer radius {prob.R_inf:g} m must exceed the drop's {prob.R0:g} m")
        self.p = prob
        self.Nl, self.Ng = cells_liquid, cells_gas
        self.xi = np.linspace(0.0, 1.0, cells_liquid + 1)
        s = np.linspace(0.0, 1.0, cells_gas + 1)
        self.eta = np.expm1(stretch * s) / math.expm1(stretch) if stretch > 0 else s
        heat = prob.heat_transfer
        # the state: liquid mass (per radian or steradian), liquid V T, gas V Y, gas V T, four running integrals
        self.i_el = slice(1, 1 + cells_liquid) if heat else slice(1, 1)
        o = self.i_el.stop
        self.i_qg = slice(o, o + cells_gas)
        o = self.i_qg.stop
        self.i_eg = slice(o, o + cells_gas) if heat else slice(o, o)
        o = self.i_eg.stop
        self.i_acc = slice(o, o + 4)  # evaporated mass, vapour out at R_inf, energy out at R_inf, latent sink
        self.size = o + 4
        self._Ts_guess = prob.T_l0

    # --- geometry ---------------------------------------------------------------------
    def _faces(self, R):
        p = self.p
        return self.xi * R, R + self.eta * (p.R_inf - R)

    def _volumes(self, rf):
        n1 = self.p.n + 1
        return np.diff(rf ** n1) / n1

    def radius(self, M):
        p = self.p
        return ((p.n + 1) * M / p.rho_l) ** (1.0 / (p.n + 1))

    def initial_state(self) -> np.ndarray:
        p = self.p
        y = np.zeros(self.size)
        y[0] = p.rho_l * p.R0 ** (p.n + 1) / (p.n + 1)
        rl, rg = self._faces(p.R0)
        Vl, Vg = self._volumes(rl), self._volumes(rg)
        if p.heat_transfer:
            y[self.i_el] = Vl * (p.h_l(p.T_l0) if p.enthalpy else p.T_l0)
            y[self.i_eg] = Vg * (p.h_g(p.T_inf) if p.enthalpy else p.T_inf)
        y[self.i_qg] = Vg * p.Y_inf
        return y

    # --- the interface ------------------------------------------------------------------
    def _interface(self, R, Tl, Yg, Tg, rlc, rgc):
        """(T_s, Y_s, mdot'', dT/dr liquid side, dT/dr gas side, dY/dr gas side) at r = R."""
        p = self.p
        ag = _d1_coeffs(rgc[0] - R, rgc[1] - R)
        if not p.heat_transfer:
            T_s = p.T_l0
            Y_s = p.surface_Y(T_s, self._t) if p.mass_transfer else 0.0
            dY = ag[0] * Y_s + ag[1] * Yg[0] + ag[2] * Yg[1]
            m = -p.rho_g * p.diffusivity(T_s) * dY / (1.0 - Y_s) if p.mass_transfer else 0.0
            return T_s, Y_s, m, 0.0, 0.0, dY
        al = _d1_coeffs(rlc[-1] - R, rlc[-2] - R)
        gl = al[1] * Tl[-1] + al[2] * Tl[-2]   # dT/dr (liquid) = al0 T_s + gl
        gg = ag[1] * Tg[0] + ag[2] * Tg[1]
        cY = ag[1] * Yg[0] + ag[2] * Yg[1]

        def residual(T_s):
            Y_s = p.surface_Y(T_s, self._t) if p.mass_transfer else 0.0
            m = -p.rho_g * p.diffusivity(T_s) * (ag[0] * Y_s + cY) / (1.0 - Y_s) if p.mass_transfer else 0.0
            return (p.conductivity_g(T_s, Y_s) * (ag[0] * T_s + gg) - p.conductivity_l(T_s) * (al[0] * T_s + gl)
                    + p.radiation(T_s) - m * p.latent_heat(T_s)), Y_s, m

        # F(T_s) falls monotonically (conduction away from T_s, evaporation grows with it): Newton from the
        # last root, safeguarded by bisection on a bracket grown until it changes sign
        lo, hi = min(Tl[-1], Tg[0], self._Ts_guess) - 1.0, max(Tl[-1], Tg[0], self._Ts_guess) + 1.0
        while residual(lo)[0] < 0:
            lo -= 2.0 * (hi - lo)
        while residual(hi)[0] > 0:
            hi += 2.0 * (hi - lo)
        T = min(max(self._Ts_guess, lo), hi)
        for _ in range(100):
            F, _, _ = residual(T)
            if F > 0:
                lo = T
            else:
                hi = T
            dT = 1e-6 * max(1.0, abs(T))
            dF = (residual(T + dT)[0] - F) / dT
            step = -F / dF if dF < 0 else 0.0
            T_new = T + step
            if not lo < T_new < hi:
                T_new = 0.5 * (lo + hi)
            if abs(T_new - T) <= 1e-13 * abs(T) or hi - lo <= 1e-13 * abs(T):
                T = T_new
                break
            T = T_new
        self._Ts_guess = T
        _, Y_s, m = residual(T)
        return T, Y_s, m, al[0] * T + gl, ag[0] * T + gg, ag[0] * Y_s + cY

    # --- the right-hand side ------------------------------------------------------------
    def fields(self, y, t: float):
        """Everything the state at time t implies: radius, faces, cell values and the interface."""
        p = self.p
        self._t = t
        R = p.R0 if p.frozen else self.radius(y[0])
        rl, rg = self._faces(R)
        Vl, Vg = self._volumes(rl), self._volumes(rg)
        rlc, rgc = 0.5 * (rl[1:] + rl[:-1]), 0.5 * (rg[1:] + rg[:-1])
        Yg = y[self.i_qg] / Vg
        if p.heat_transfer and p.enthalpy:  # the state holds V h: T = h^-1
            Tl, Tg = p._T(y[self.i_el] / Vl, p.enthalpy[1]), p._T(y[self.i_eg] / Vg, p.enthalpy[0])
        elif p.heat_transfer:
            Tl, Tg = y[self.i_el] / Vl, y[self.i_eg] / Vg
        else:
            Tl, Tg = np.full(self.Nl, p.T_l0), np.full(self.Ng, p.T_inf)
        T_s, Y_s, m, dTl, dTg, dYg = self._interface(R, Tl, Yg, Tg, rlc, rgc)
        return dict(R=R, rl=rl, rg=rg, Vl=Vl, Vg=Vg, rlc=rlc, rgc=rgc, Tl=Tl, Tg=Tg, Yg=Yg, T_s=T_s, Y_s=Y_s,
                    mdot=m, dTl=dTl, dTg=dTg, dYg=dYg)

    def _gas_fluxes(self, f, phi, phi_s, dphi_s, phi_inf, diff, u_A, w_A, carried=None):
        """Face fluxes (per radian or steradian, per unit density) of phi through the gas faces:
        convection relative to the moving faces, central, minus diffusion; ``carried``: the
        (cells, interface, far) values the flow carries instead of phi's (the enthalpy, with
        c_p(T))."""
        rg, rgc, n = f["rg"], f["rgc"], self.p.n
        A = rg ** n
        face = self._at_gas_faces(f, *(carried if carried is not None else (phi, phi_s, phi_inf)))
        if callable(diff):  # a coefficient of the face temperature and vapour fraction (variable properties)
            diff = diff(self._face_T, self._face_Y)
        grad = np.empty(self.Ng + 1)
        grad[1:-1] = (phi[1:] - phi[:-1]) / (rgc[1:] - rgc[:-1])
        grad[0] = dphi_s
        a = _d1_coeffs(rgc[-1] - rg[-1], rgc[-2] - rg[-1])
        grad[-1] = a[0] * phi_inf + a[1] * phi[-1] + a[2] * phi[-2]
        return (u_A - w_A) * face - diff * A * grad

    def _gas_face_T(self, f):
        """The temperature at the gas faces (the interface's T_s, the far field's T_inf), where
        the variable properties are read."""
        if not (self.p.tables and self.p.heat_transfer):
            return np.full(self.Ng + 1, self.p.T_inf if self.p.heat_transfer else self.p.T_l0)
        return self._at_gas_faces(f, f["Tg"], f["T_s"], self.p.T_inf)

    def _gas_face_Y(self, f):
        """The vapour fraction at the gas faces (the interface's Y_s, the far field's Y_inf),
        where the gas's mixed k is read."""
        return self._at_gas_faces(f, f["Yg"], f["Y_s"], self.p.Y_inf)

    def _at_gas_faces(self, f, phi, phi_s, phi_inf):
        """A gas field at the gas faces: linear between the cell centres, phi_s at the
        interface and phi_inf at the far field."""
        rg, rgc = f["rg"], f["rgc"]
        face = np.empty(self.Ng + 1)
        face[1:-1] = phi[:-1] + (phi[1:] - phi[:-1]) * (rg[1:-1] - rgc[:-1]) / (rgc[1:] - rgc[:-1])
        face[0], face[-1] = phi_s, phi_inf
        return face

    def rhs(self, t, y):
        p = self.p
        f = self.fields(y, t)
        R, m, n = f["R"], f["mdot"], p.n
        An = R ** n
        dR = 0.0 if p.frozen else -m / p.rho_l
        dy = np.zeros_like(y)
        dy[0] = -m * An
        # gas faces: u A = the Stefan flow's volume flux (constant in r), w A the faces' motion
        G = m * An * ((1.0 / p.rho_g) - (0.0 if p.frozen else 1.0 / p.rho_l))
        w_A = (1.0 - self.eta) * dR * f["rg"] ** n
        self._face_T = self._gas_face_T(f) if p.tables else None
        self._face_Y = self._gas_face_Y(f) if p.mixture is not None else 0.0
        FY = self._gas_fluxes(f, f["Yg"], f["Y_s"], f["dYg"], p.Y_inf, (lambda T, Y: p.diffusivity(T)) if p.tables
                              else p.D, G, w_A)
        FY[0] = m * An / p.rho_g  # the interface's species balance, exactly
        dy[self.i_qg] = FY[:-1] - FY[1:]
        acc = np.zeros(4)
        acc[0] = m * An
        acc[1] = p.rho_g * FY[-1]
        if p.heat_transfer and p.enthalpy:
            self._energy_fluxes_h(f, y, dy, acc, G, w_A, dR)
        elif p.heat_transfer:
            ag = (lambda T, Y: p.conductivity_g(T, Y) / (p.rho_g * p.cp_g)) if p.tables else p.k_g / (p.rho_g * p.cp_g)
            FT = self._gas_fluxes(f, f["Tg"], f["T_s"], f["dTg"], p.T_inf, ag, G, w_A)
            dy[self.i_eg] = FT[:-1] - FT[1:]
            # liquid faces: at rest, the faces move with xi dR/dt
            rl, rlc, Tl = f["rl"], f["rlc"], f["Tl"]
            Al = rl ** n
            face = np.empty(self.Nl + 1)
            face[1:-1] = Tl[:-1] + (Tl[1:] - Tl[:-1]) * (rl[1:-1] - rlc[:-1]) / (rlc[1:] - rlc[:-1])
            face[0], face[-1] = Tl[0], f["T_s"]
            grad = np.zeros(self.Nl + 1)
            grad[1:-1] = (Tl[1:] - Tl[:-1]) / (rlc[1:] - rlc[:-1])
            grad[-1] = f["dTl"]
            al = p.conductivity_l(face) / (p.rho_l * p.cp_l)
            FL = -(self.xi * dR) * Al * face - al * Al * grad
            dy[self.i_el] = FL[:-1] - FL[1:]
            # energy: what leaves through R_inf, and the interface's sink m [h_v - (c_g - c_l) T_s] that
            # closes rho_l c_l V T + rho_g c_g V T (the latent heat, and the enthalpy reference of each phase),
            # less the radiation it absorbs from outside
            acc[2] = p.rho_g * p.cp_g * FT[-1]
            acc[3] = An * (m * (p.latent_heat(f["T_s"]) - (p.cp_g - p.cp_l) * f["T_s"]) - p.radiation(f["T_s"]))
        dy[self.i_acc] = acc
        return dy

    def _energy_fluxes_h(self, f, y, dy, acc, G, w_A, dR):
        """The energy equations with c_p(T), the state V h (per unit density): the flow carries
        h, conduction k grad T / rho; the interface's sink m [h_v - (h_g(T_s) - h_l(T_s))]
        closes rho_l V h_l + rho_g V h_g as the constant model's does."""
        p, n = self.p, self.p.n
        T_s = f["T_s"]
        hg = y[self.i_eg] / f["Vg"]
        kg = lambda T, Y: p.conductivity_g(T, Y) / p.rho_g  # noqa: E731
        FT = self._gas_fluxes(f, f["Tg"], T_s, f["dTg"], p.T_inf, kg, G, w_A,
                              carried=(hg, p.h_g(T_s), p.h_g(p.T_inf)))
        dy[self.i_eg] = FT[:-1] - FT[1:]
        rl, rlc, Tl = f["rl"], f["rlc"], f["Tl"]
        hl = y[self.i_el] / f["Vl"]
        Al = rl ** n
        w = (rl[1:-1] - rlc[:-1]) / (rlc[1:] - rlc[:-1])
        face_T = np.empty(self.Nl + 1)
        face_T[1:-1] = Tl[:-1] + (Tl[1:] - Tl[:-1]) * w
        face_T[0], face_T[-1] = Tl[0], T_s
        face_h = np.empty(self.Nl + 1)
        face_h[1:-1] = hl[:-1] + (hl[1:] - hl[:-1]) * w
        face_h[0], face_h[-1] = hl[0], p.h_l(T_s)
        grad = np.zeros(self.Nl + 1)
        grad[1:-1] = (Tl[1:] - Tl[:-1]) / (rlc[1:] - rlc[:-1])
        grad[-1] = f["dTl"]
        FL = -(self.xi * dR) * Al * face_h - p.conductivity_l(face_T) / p.rho_l * Al * grad
        dy[self.i_el] = FL[:-1] - FL[1:]
        acc[2] = p.rho_g * FT[-1]
        acc[3] = f["R"] ** n * (f["mdot"] * (p.latent_heat(T_s) - (p.h_g(T_s) - p.h_l(T_s))) - p.radiation(T_s))

    def budgets(self, y):
        """(liquid mass, vapour error, energy) sums whose conservation the tests check, per radian/steradian."""
        p = self.p
        acc = y[self.i_acc]
        vapour = p.rho_g * y[self.i_qg].sum() + acc[1] - acc[0]
        energy = acc[2] + acc[3]
        if p.heat_transfer and p.enthalpy:  # the state holds V h
            energy += p.rho_l * y[self.i_el].sum() + p.rho_g * y[self.i_eg].sum()
        elif p.heat_transfer:
            energy += p.rho_l * p.cp_l * y[self.i_el].sum() + p.rho_g * p.cp_g * y[self.i_eg].sum()
        R = p.R0 if p.frozen else self.radius(y[0])
        return {"liquid_plus_evaporated": y[0] + acc[0], "vapour": vapour, "energy": energy, "R": R}

    def jac_sparsity(self):
        """Each cell reads its neighbours (two near a boundary, the one-sided gradients); every
        state reads R and the interface cells (the faces' motion and the Stefan flow follow
        mdot''); the running integrals read the interface and the outer cells."""
        S = lil_matrix((self.size, self.size), dtype=np.int8)
        for sl in (self.i_el, self.i_qg, self.i_eg):
            idx = np.arange(sl.start, sl.stop)
            for k in (-2, -1, 0, 1, 2):
                ok = (idx + k >= sl.start) & (idx + k < sl.stop)
                S[idx[ok], idx[ok] + k] = 1
        if self.p.tables and self.p.heat_transfer:  # the vapour's faces read D at the gas's face temperatures
            q, e = np.arange(self.i_qg.start, self.i_qg.stop), np.arange(self.i_eg.start, self.i_eg.stop)
            for k in (-1, 0, 1):
                ok = (np.arange(q.size) + k >= 0) & (np.arange(q.size) + k < q.size)
                S[q[ok], e[np.flatnonzero(ok) + k]] = 1
        dense = [0]
        for sl, take in ((self.i_el, slice(-3, None)), (self.i_qg, slice(0, 3)), (self.i_eg, slice(0, 3))):
            dense += list(np.arange(sl.start, sl.stop)[take])
        for c in dense:
            S[:, c] = 1
        outer = [c for sl in (self.i_qg, self.i_eg) for c in np.arange(sl.start, sl.stop)[-3:]]
        for r in range(self.i_acc.start, self.i_acc.stop):
            S[r, outer] = 1
        return S.tocsc()

    def _jacobian(self, scale):
        """A sparse finite-difference Jacobian, columns that share no row perturbed together
        (greedy colouring of the sparsity); the running integrals' columns are zero."""
        S = self.jac_sparsity()
        rows = [set(S.indices[S.indptr[c]:S.indptr[c + 1]]) for c in range(self.size)]
        groups, used = [], []
        for c in range(self.size):
            if not rows[c]:
                continue
            for g, u in zip(groups, used):
                if not (u & rows[c]):
                    g.append(c)
                    u |= rows[c]
                    break
            else:
                groups.append([c])
                used.append(set(rows[c]))
        S = S.tocoo()
        r_of, c_of = S.row, S.col
        col_group = np.full(self.size, -1)
        for k, g in enumerate(groups):
            col_group[g] = k
        eps = math.sqrt(np.finfo(float).eps)

        def jac(t, y):
            f0 = self.rhs(t, y)
            vals = np.empty(r_of.size)
            for k, g in enumerate(groups):
                h = np.zeros(self.size)
                h[g] = eps * np.maximum(np.abs(y[g]), scale[g])
                df = (self.rhs(t, y + h) - f0)
                sel = col_group[c_of] == k
                vals[sel] = df[r_of[sel]] / h[c_of[sel]]
            return csc_matrix((vals, (r_of, c_of)), shape=(self.size, self.size))
        return jac

    def solve(self, t_end: float, times=None, rtol: float = 1e-6, d2_stop: float = 1e-3):
        """Integrate to t_end (or until d^2/d0^2 falls to d2_stop); the solution at ``times``."""
        if not t_end > 0.0:
            raise ValueError(f"the 1D reference needs an end time after the start, not {t_end!r} s")
        p = self.p
        y0 = self.initial_state()
        scale = np.abs(y0).copy()
        scale[self.i_qg] = np.maximum(scale[self.i_qg], self._volumes(self._faces(p.R0)[1]))
        scale[self.i_acc] = max(y0[0], 1e-300)
        scale[self.i_acc.start + 2:] = p.rho_l * p.cp_l * max(p.T_l0, p.T_inf) * y0[0] / p.rho_l
        atol = 1e-12 * np.maximum(scale, 1e-300)
        events = None
        if not p.frozen and p.mass_transfer:
            M_stop = y0[0] * d2_stop ** ((p.n + 1) / 2.0)

            def gone(t, y):
                return y[0] - M_stop
            gone.terminal = True
            events = gone
        if times is not None:
            times = np.asarray(times, dtype=float)
            times = times[(times >= 0) & (times <= t_end)]
        # a little past t_end: scipy's BDF can otherwise end on a last step shorter than its
        # minimum ("required step size is less than spacing between numbers")
        sol = solve_ivp(self.rhs, (0.0, t_end * (1.0 + 1e-9)), y0, method="BDF", t_eval=times, rtol=rtol, atol=atol,
                        jac=self._jacobian(scale), events=events, first_step=1e-9 * t_end)
        if sol.status < 0:
            raise RuntimeError(f"the 1D reference's integration failed: {sol.message}")
        return sol

    # --- the history ------------------------------------------------------------------
    def history(self, sol) -> dict[str, np.ndarray]:
        p = self.p
        ring = p.solid_angle
        rows = []
        M0 = self.initial_state()[0]
        for k, t in enumerate(sol.t):
            y = sol.y[:, k]
            f = self.fields(y, t)
            acc = y[self.i_acc]
            M = y[0]
            Rm = self.radius(M)  # the mass-equivalent radius, as the SPH model measures it
            b = self.budgets(y)
            Vl = f["Vl"]
            start = t == 0.0  # the contact's instant: the interface flux is singular (t^-1/2), its values undefined
            nan = float("nan")
            rows.append({
                "t": t,
                "liquid_mass": ring * M,
                "equivalent_radius": Rm,
                "d2": 4.0 * Rm * Rm,
                "liquid_T_mean": float((Vl * f["Tl"]).sum() / Vl.sum()),
                "liquid_T_min": float(f["Tl"].min()),
                "liquid_T_max": float(f["Tl"].max()),
                "interface_T_mean": nan if start and p.heat_transfer else f["T_s"],
                "interface_Y_mean": nan if start and p.heat_transfer else f["Y_s"],
                "evaporation_rate": nan if start else ring * f["mdot"] * f["R"] ** p.n,
                "mass_flux": nan if start else f["mdot"],
                "gas_vapour_mass": ring * p.rho_g * float(y[self.i_qg].sum()),
                "absorbed_vapour_mass": ring * acc[1],
                "evaporated_mass": ring * acc[0],
                "mass_error": abs(b["liquid_plus_evaporated"] - M0) / M0,
                "vapour_error": abs(b["vapour"] - self._vapour0) / M0,
                "energy_error": (abs(b["energy"] - self._energy0) / abs(self._energy0)
                                 if p.heat_transfer else 0.0),
            })
        return {c: np.array([r[c] for r in rows]) for c in rows[0]} if rows else {}

    def run(self, t_end: float, times=None, rtol: float = 1e-6, d2_stop: float = 1e-3) -> dict[str, np.ndarray]:
        b0 = self.budgets(self.initial_state())
        self._vapour0, self._energy0 = b0["vapour"], b0["energy"]
        self._Ts_guess = self.p.T_l0
        return self.history(self.solve(t_end, times, rtol, d2_stop))


def transient_drop(cfg, cells_liquid: int = 40, cells_gas: int = 120, t_end: float | None = None,
                   times=None, rtol: float = 1e-6) -> dict[str, np.ndarray]:
    """The 1D reference history of a single-drop case, at its history times up to its end
    (or up to d^2/d0^2 = 1e-3)."""
    prob = problem_from_config(cfg)
    t_end = cfg.run.end_time if t_end is None else t_end
    if times is None:
        dt = cfg.history_interval
        times = np.arange(0.0, t_end * (1 + 1e-12) + 0.5 * dt, dt)
        times = np.minimum(times, t_end)
        times = np.unique(times)
    return TransientDrop(prob, cells_liquid, cells_gas).run(t_end, times, rtol)


#: the history columns of the reference, in the order reference.csv writes them
COLUMNS = ("t", "liquid_mass", "equivalent_radius", "d2", "liquid_T_mean", "liquid_T_min", "liquid_T_max",
           "interface_T_mean", "interface_Y_mean", "evaporation_rate", "mass_flux", "gas_vapour_mass",
           "absorbed_vapour_mass", "evaporated_mass", "mass_error", "vapour_error", "energy_error")

