"""Particle topology: merging and splitting (paper section 3.2), the open far field's
outlet and ring refinement, each of which changes which particles exist; and the carrying
over of every per-particle array when the count changes. A part of
:class:`evapsph.engine.solver.Simulation`."""
from __future__ import annotations

import numpy as np

from evapsph.engine.guard import SimulationUnstable
from evapsph.engine.state import GAS, LIQUID
from evapsph.physics import ring_refinement
from evapsph.physics.merge_split import merge_and_split, split_candidates
from evapsph.physics.open_far_field import leaving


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
        n = merge_and_split(s.x, s.v, s.rho, s.m, s.T, s.Y, s.M, s.phase, nl.start, nl.end, nl.nbr, below, order,
                            0.5 * ev.split_distance * dx, (ev.split_min_distance * dx) ** 2, self.axis)
        if n:
            self.merges += n
            self.colour[:] = s.phase == LIQUID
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
            s.x, s.m, s.phase, self.props.rho_ref, nl.start, nl.end, nl.nbr, nl.w, self.layout.cell_area,
            num.ring_split_above, num.ring_merge_below, 0.5 * dx, (0.4 * dx) ** 2, self.axis)
        if not (splits.size or merges.size):
            return 0
        if s.n + splits.size - merges.shape[0] > self.max_particles:
            raise SimulationUnstable(
                f"step {self.step_count} (t = {self.t:.6g} s): ring refinement would raise the particle count to "
                f"{s.n + splits.size - merges.shape[0]}, past {self.max_particles} "
                f"(numerics.max_particle_growth = {num.max_particle_growth:g} times the initial count): "
                "a runaway refinement; reduce numerics.cfl")
        fields, src = ring_refinement.apply(s, splits, sites, merges, self.axis)
        self._reindex(fields, src)
        self.refinements += splits.size + merges.shape[0]
        return splits.size + merges.shape[0]

    def _reindex(self, fields: dict, src: np.ndarray) -> None:
        """Take new particle arrays (a changed count): the state's fields from ``fields``,
        and every per-particle work array carried over from the particle each came from
        (``src``: the old index of each new particle)."""
        n_old = self.state.n
        for k, v in fields.items():
            setattr(self.state, k, v)

        moved = {}  # by id, so that an array held twice (e.g. in _lap_args) stays one array

        def carry(a):
            if not (isinstance(a, np.ndarray) and a.ndim and a.shape[0] == n_old):
                return a
            if id(a) not in moved:
                moved[id(a)] = a[src]
            return moved[id(a)]

        for k, v in list(vars(self).items()):
            if k == "state":
                continue
            if isinstance(v, np.ndarray):
                setattr(self, k, carry(v))
            elif isinstance(v, tuple):
                carried = (carry(a) for a in v)
                setattr(self, k, type(v)(*carried) if hasattr(v, "_fields") else tuple(carried))
        self._stages = None
        self.colour = (self.state.phase == LIQUID).astype(np.float64)
        self.neighbours.invalidate()
