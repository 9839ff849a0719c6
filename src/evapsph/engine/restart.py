"""Checkpoint and restore: everything the next steps depend on (the particles, the clocks
and tallies, the neighbour rows), so that a resumed run repeats the uninterrupted one bit
for bit. A part of :class:`evapsph.engine.solver.Simulation`."""
from __future__ import annotations

import numpy as np

from evapsph.engine.state import LIQUID


class Restart:
    """``snapshot`` and ``restore`` of a :class:`Simulation`."""

    _SCALARS = ("t", "flow_t", "step_count", "dt", "absorbed_mass", "absorbed_vapour", "evaporated_mass", "wall_heat",
                "transfer_enthalpy", "latent_released", "radiation_heat", "vapour_heat", "merges", "refinements", "outlet", "energy0", "mass0", "liquid_mass0", "vapour0")
    _ARRAYS = ("wall_impulse", "csf_impulse", "momentum0")

    def snapshot(self) -> dict:
        """Everything the next steps depend on, for a checkpoint: the particles, the
        clocks and tallies, and the neighbour rows (their order fixes the round-off, so
        a resumed run repeats the uninterrupted one bit for bit)."""
        nl = self.neighbours
        out = {f"state/{k}": v.copy() for k, v in self.state.as_dict().items()}
        out.update({f"sim/{k}": np.asarray(getattr(self, k)).copy() for k in self._ARRAYS})
        out["scalars"] = {k: getattr(self, k) for k in self._SCALARS if hasattr(self, k)}
        if nl.n > 0:
            out.update({"nl/nbr": nl.nbr.copy(), "nl/end": nl.end.copy(), "nl/x_ref": nl.x_ref.copy()})
            out["scalars"].update({"nl_stride": nl.stride, "nl_rebuilds": nl.rebuilds})
        if self.matched is not None:
            out["scalars"].update({"matched_Q": self.matched.Q, "matched_H": self.matched.H})
        return out

    def restore(self, snap: dict) -> None:
        """Inverse of :meth:`snapshot`."""
        n_old, n_new = self.state.n, snap["state/m"].size
        if n_new != n_old:  # a refined axisymmetric run: the work arrays are refilled by the next step
            self._reindex({k: snap[f"state/{k}"].copy() for k in self.state.as_dict()},
                          np.minimum(np.arange(n_new), n_old - 1))
        for k in self.state.as_dict():
            getattr(self.state, k)[...] = snap[f"state/{k}"]
        for k in self._ARRAYS:
            getattr(self, k)[...] = snap[f"sim/{k}"]
        for k, v in snap["scalars"].items():
            if k in self._SCALARS:
                setattr(self, k, int(v) if k in ("step_count", "merges", "refinements", "outlet") else float(v))
        if self.matched is not None and "matched_Q" in snap["scalars"]:
            self.matched.Q = float(snap["scalars"]["matched_Q"])
            self.matched.H = float(snap["scalars"]["matched_H"])
        if "absorbed_vapour" not in snap["scalars"]:  # a checkpoint from before the open far field
            self.absorbed_vapour = self.absorbed_mass
        if "latent_released" not in snap["scalars"]:  # a checkpoint from before h_v(T)
            self.latent_released = self.cfg.liquid.latent_heat * self.evaporated_mass
        if "flow_t" not in snap["scalars"]:  # a checkpoint from before the ramp
            self.flow_t = self.t / self.K
        self.paint_colour()
        nl = self.neighbours
        if "nl/nbr" in snap:
            nl.stride = int(snap["scalars"]["nl_stride"])
            nl._allocate(self.state.n)
            nl.nbr[:] = snap["nl/nbr"]
            nl.end[:] = snap["nl/end"]
            nl.x_ref = snap["nl/x_ref"].copy()
            nl.rebuilds = int(snap["scalars"]["nl_rebuilds"])
        else:
            nl.invalidate()
