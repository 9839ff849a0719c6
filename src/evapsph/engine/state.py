"""Particle state: one flat array per field, indexed by particle.

Phases: ``GAS = 0``, ``LIQUID = 1``, ``BOUNDARY = 2`` (fixed wall particles, docs/model.md
section 8). Material properties live in per-phase tables (:class:`PhaseTable`), indexed by
the phase id, so the particle loops look them up without branching on the phase.
The thermal and species fields (T, Y, vapour mass M = m Y) are part of the state from
the start, so that the energy and vapour models slot in without changing its layout.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from evapsph.physics.phases import BOUNDARY, GAS, LIQUID, PHASE_NAMES  # noqa: F401 (re-exported)
from evapsph.theory.sound_speeds import sound_speeds


@dataclass
class Particles:
    x: np.ndarray      # (N, 2) position [m]
    v: np.ndarray      # (N, 2) velocity [m/s]
    rho: np.ndarray    # density [kg/m^3]
    m: np.ndarray      # mass per unit depth [kg/m]
    p: np.ndarray      # pressure [Pa]
    phase: np.ndarray  # int64 phase id
    T: np.ndarray      # temperature [K]
    Y: np.ndarray      # vapour mass fraction [-]
    M: np.ndarray      # vapour mass carried by the particle [kg/m]

    @property
    def n(self) -> int:
        return self.rho.size

    @property
    def volume(self) -> np.ndarray:
        return self.m / self.rho

    def copy(self) -> "Particles":
        return Particles(**{f.name: getattr(self, f.name).copy() for f in fields(self)})

    def as_dict(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def count(self, phase: int) -> int:
        return int(np.count_nonzero(self.phase == phase))


@dataclass
class PhaseTable:
    """Per-phase material constants, each an array indexed by phase id (gas, liquid, boundary)."""
    rho_ref: np.ndarray
    c: np.ndarray       # numerical sound speed
    mu: np.ndarray
    k: np.ndarray
    cp: np.ndarray
    D: np.ndarray
    p_ref: float = 150.0  # the background pressure p_r of eq. 8 [Pa], resolved (theory/sound_speeds.py)

    @classmethod
    def from_config(cls, cfg) -> "PhaseTable":
        liq, gas = cfg.liquid, cfg.gas
        speeds = sound_speeds(cfg)

        def table(g, l):
            return np.array([g, l, g], dtype=np.float64)

        return cls(
            rho_ref=table(gas.rho, liq.rho),
            c=table(speeds.gas, speeds.liquid),
            mu=table(gas.mu, liq.mu),
            k=table(gas.k, liq.k),
            cp=table(gas.cp, liq.cp),
            D=table(gas.D, 0.0),
            p_ref=speeds.p_ref,
        )
