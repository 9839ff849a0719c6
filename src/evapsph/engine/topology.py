"""Particle topology: merging and splitting (paper section 3.2), the open far field's
outlet and ring refinement, each of which changes which particles exist; and the carrying
over of every per-particle array when the count changes. A part of
:class:`evapsph.engine.solver.Simulation`."""
from __future__ import annotations

import numpy as np

from evapsph.engine.guard import SimulationUnstable
from evapsph.engine.state import GAS, LIQUID
from evapsph.physics.enthalpy import enthalpies
from evapsph.physics import ring_refinement
from evapsph.physics.merge_split import merge_and_split, split_candidates
from evapsph.physics.open_far_field import leaving


#: every per-particle work array of a :class:`evapsph.engine.solver.Simulation` beyond the state's fields, by
#: attribute: what a change of the particle count carries over from the particle each new
#: one came from (:meth:`Topology._reindex`; one-row placeholders,
#: as planar runs keep for the ring radius and the hoop sums, stay as they are)
PER_PARTICLE = ("V", "areal_mass", "ring_radius", "hoop", "colour", "cbar", "normal", "colour_gradient",
                "unit_normal", "kappa", "kappa_raw", "acc", "acc_st", "L", "drho", "xsph", "grad_c", "_rho_tmp",
                "qdot", "mdot", "mrho", "vdot", "hv_used", "dT", "interface", "ptr", "lap_corr",
                "surface_area", "qrad", "band", "band_share", "k_local", "D_local",
                "mu_local", "sigma_local", "acc_marangoni")
#: the records of per-particle work arrays, carried over field by field
PER_PARTICLE_RECORDS = ("_sub",)


class Topology:
    """Merge/split, the outlet and ring refinement of a :class:`Simulation`."""

    def merge_split(self) -> int:
        """Section 3.2: merge light liquid particles, split as many heavy gas particles."""
        s, ev = self.state, self.cfg.evaporation
        below = ev.merge_ratio * self.m_ref[0]
        gamma_m = s.m / s.x[:, 0] if self.axis else s.m  # axisymmetric: the areal mass m / r against rho dx^2
        light = (s.phase == LIQUID) & (gamma_m < below)
        if not light.any():
            return 0
        order = split_candidates(gamma_m, s.phase, self.m_ref[1], int(light.sum()))
        nl = self.neighbours
        dx = self.cfg.domain.dx
        n = merge_and_split(self.fields(), nl.rows, below, order, 0.5 * ev.split_distance * dx,
                            (ev.split_min_distance * dx) ** 2, self.axis, self.variable_cp, self.h_tables)
        if n:
            self.merges += n
            self.paint_colour()
            nl.invalidate()
        return n

    def let_out(self) -> int:
        """The open far field's outlet (:func:`evapsph.physics.open_far_field.leaving`): remove
        the gas particles that crossed into it, their mass, vapour, energy and momentum
        tallied as the walls'; returns how many left."""
        s = self.state
        out = leaving(s.x, s.phase, self.far_centre, self.far_radius, self.cfg.domain.dx)
        n_out = int(out.sum())
        if not n_out:
            return 0
        m = s.m[out]
        self.absorbed_mass += float(m.sum())
        self.absorbed_vapour += float(s.M[out].sum())
        if self.variable_cp:
            h = np.empty(n_out)
            enthalpies(m, s.T[out], s.phase[out], self.h_tables, h)
            self.transfer_enthalpy -= float(h.sum())
        else:
            self.transfer_enthalpy -= float((m * self.props.cp[GAS] * s.T[out]).sum())
        self.wall_impulse += (m[:, None] * s.v[out]).sum(axis=0)
        keep = ~out
        self._reindex({k: a[keep] for k, a in s.as_dict().items()}, np.flatnonzero(keep))
        self.outlet += n_out
        return n_out

    def refine_rings(self) -> int:
        """Axisymmetric runs: split the rings the flow spread thin and merge those it
        crowded (:mod:`evapsph.physics.ring_refinement`); returns how many changed."""
        s, num = self.state, self.cfg.numerics
        nl = self.neighbours
        if nl.n != s.n:
            return 0
        dx = self.cfg.domain.dx
        splits, sites, merges = ring_refinement.plan(
            self.fields(), nl.rows, self.props.rho_ref, self.layout.cell_area, num.ring_split_above,
            num.ring_merge_below, 0.5 * dx, (0.4 * dx) ** 2, self.axis)
        if not (splits.size or merges.size):
            return 0
        if s.n + splits.size - merges.shape[0] > self.max_particles:
            raise SimulationUnstable(
                f"step {self.step_count} (t = {self.t:.6g} s): ring refinement would raise the particle count to "
                f"{s.n + splits.size - merges.shape[0]}, past {self.max_particles} "
                f"(numerics.max_particle_growth = {num.max_particle_growth:g} times the initial count): "
                "a runaway refinement; reduce numerics.cfl")
        fields, src = ring_refinement.apply(s, splits, sites, merges, self.axis,
                                            self.h_tables if self.variable_cp else None)
        self._reindex(fields, src)
        self.refinements += splits.size + merges.shape[0]
        return splits.size + merges.shape[0]

    def _reindex(self, fields: dict, src: np.ndarray) -> None:
        """Take new particle arrays (a changed count): the state's fields from ``fields``,
        and every per-particle work array carried over from the particle each came from
        (``src``: the old index of each new particle)."""
        if self.mirror is not None:
            raise RuntimeError("symmetry walls map particle indices: a run with them keeps its particle count")
        n_old = self.state.n
        for k, v in fields.items():
            setattr(self.state, k, v)

        def carry(a):
            return a[src] if a.shape[0] == n_old else a

        for k in PER_PARTICLE:
            setattr(self, k, carry(getattr(self, k)))
        for k in PER_PARTICLE_RECORDS:
            if hasattr(self, k):
                rec = getattr(self, k)
                setattr(self, k, type(rec)(*(carry(a) for a in rec)))
        self._stages = None
        self.colour = np.empty(self.state.n)
        self.paint_colour()
        self.neighbours.invalidate()
