"""Audits and stability checks: the mass, vapour, energy and momentum budgets, and the
checks that stop a run in the step where it goes wrong. A part of
:class:`evapsph.engine.solver.Simulation`."""
from __future__ import annotations

import numpy as np

from evapsph.engine.guard import PROBLEMS, SimulationUnstable, first_bad_particle
from evapsph.engine.state import BOUNDARY, GAS, LIQUID
from evapsph.physics.enthalpy import enthalpies


class Audits:
    """The budgets and checks of a :class:`Simulation`."""

    def fluid_momentum(self) -> np.ndarray:
        s = self.state
        f = s.phase != BOUNDARY
        return (s.m[f, None] * s.v[f]).sum(axis=0)

    def energy_total(self) -> float:
        """sum m c_p T (c_p(T): sum m h(T)) + heat into the walls + the latent heat of the evaporated mass (sum h_v dm)
        - sensible heat moved with mass - radiation absorbed - the vapour's sensible heat given to
        the gas: constant to round-off (docs/model.md section 10's energy budget)."""
        s = self.state
        f = s.phase != BOUNDARY
        if self.variable_cp:  # sum m h(T) (physics/enthalpy.py)
            h = np.empty(int(f.sum()))
            enthalpies(s.m[f], s.T[f], s.phase[f], self.h_tables, h)
            sens = float(h.sum())
        else:
            sens = float((s.m[f] * self.props.cp[s.phase[f]] * s.T[f]).sum())
        return (sens + self.wall_heat + self.latent_released - self.transfer_enthalpy - self.radiation_heat
                - self.vapour_heat)

    def mass_error(self) -> float:
        """(fluid + absorbed mass) / initial - 1 (frozen: liquid + gas vapour + absorbed,
        since a frozen gas cell gives up air to the vapour it receives)."""
        if self.frozen:
            return self.vapour_error()
        s = self.state
        return (float(s.m[s.phase != BOUNDARY].sum()) + self.absorbed_mass) / self.mass0 - 1.0

    def vapour_error(self) -> float:
        """(liquid + gas vapour + absorbed) / initial - 1: the vapour budget."""
        s = self.state
        now = float(s.m[s.phase == LIQUID].sum() + s.M[s.phase == GAS].sum())
        return (now + self.absorbed_vapour) / (self.liquid_mass0 + self.vapour0) - 1.0 if self.evaporation else 0.0

    def momentum_error(self) -> np.ndarray:
        """P_fluid + wall impulse - CSF impulse - P_0: zero to round-off."""
        return self.fluid_momentum() + self.wall_impulse - self.csf_impulse - self.momentum0

    def guard(self) -> None:
        """The check of every step (:mod:`evapsph.engine.guard`): a non-finite field, a mass
        that is not positive or a particle outside the domain stops the run in the step
        where it appeared, before the Shepard filter, merging or refinement spread it."""
        s = self.state
        lo, hi = self.layout.lo, self.layout.hi
        i, code = first_bad_particle(s.x, s.v, s.rho, s.m, s.T, s.Y, s.M, s.phase, lo[0], lo[1], hi[0], hi[1])
        if i < 0:
            return
        if code == 3:
            self.check()  # names the particle that left the domain
        name = {LIQUID: "liquid", GAS: "gas"}[int(s.phase[i])]
        fields = ", ".join(f"{k} {np.asarray(a[i]).round(12).tolist()}" for k, a in
                           (("x", s.x), ("v", s.v), ("rho", s.rho), ("m", s.m), ("T", s.T), ("Y", s.Y)))
        if code == 1:
            how = "reduce numerics.cfl or raise the sound speeds"
        elif self.frozen:
            how = "the frozen drop's surface particle evaporated away (frozen, nothing merges); end the run earlier"
        else:
            how = "the particle lost its mass faster than merging could take it; reduce numerics.cfl"
        raise SimulationUnstable(f"step {self.step_count} (t = {self.t:.6g} s): {name} particle {i} has "
                                 f"{PROBLEMS[code]} ({fields}); {how}")

    def check(self) -> None:
        """Raise :class:`SimulationUnstable` naming the step, quantity and particle."""
        s = self.state
        fluid = np.flatnonzero(s.phase != BOUNDARY)
        for name, arr in (("position", s.x), ("velocity", s.v), ("density", s.rho)):
            a = arr[fluid]
            bad = ~np.isfinite(a.reshape(fluid.size, -1)).all(axis=1)
            if bad.any():
                i = int(fluid[np.argmax(bad)])
                raise SimulationUnstable(f"step {self.step_count} (t = {self.t:.6g} s): {name} of particle {i} "
                                         f"is not finite; reduce numerics.cfl or raise the sound speeds")
        lo, hi = self.layout.lo, self.layout.hi
        out = ((s.x[fluid] < lo) | (s.x[fluid] > hi)).any(axis=1)
        if out.any():
            i = int(fluid[np.argmax(out)])
            raise SimulationUnstable(f"step {self.step_count} (t = {self.t:.6g} s): particle {i} left the domain "
                                     f"at ({s.x[i, 0]:.4g}, {s.x[i, 1]:.4g}) m; reduce numerics.cfl")
        # frozen particles keep their volume: density follows the transferred mass
        for ph, name in () if self.frozen else ((LIQUID, "liquid"), (GAS, "gas")):
            sel = fluid[s.phase[fluid] == ph]
            if sel.size == 0:
                continue
            dev = np.abs(s.rho[sel] / self.props.rho_ref[ph] - 1.0)
            if dev.max() > 0.5:
                i = int(sel[np.argmax(dev)])
                raise SimulationUnstable(f"step {self.step_count} (t = {self.t:.6g} s): {name} density of particle {i} "
                                         f"is {s.rho[i]:.4g} kg/m^3, over 50 % off its reference; raise "
                                         f"numerics.sound_speed_{name}")
