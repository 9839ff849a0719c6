"""The named records the particle loops take: arrays grouped by role, so that a loop's
signature says what it reads (the neighbour rows, the particle fields, a model's
constants) and what it writes, in a handful of arguments.

Each record is a :class:`typing.NamedTuple`: numba compiles a loop for the record's field
types (and caches it), reads its fields by name, and costs nothing to pass. The arrays
inside are the solver's own (no copy), so a loop writes its outputs in place.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Rows(NamedTuple):
    """The neighbour rows (:class:`evapsph.engine.neighbours.NeighbourList`): particle i's
    entries are ``start[i] <= k < end[i]`` of ``nbr`` (the neighbour j, or a mirror
    image's code in axisymmetric runs), ``w`` (W_ij) and ``g`` ((1/r) dW/dr, so that
    grad_i W_ij = g r_ij)."""
    start: np.ndarray
    end: np.ndarray
    nbr: np.ndarray
    w: np.ndarray
    g: np.ndarray


class Fields(NamedTuple):
    """The particle fields a loop reads (and, for the integrators, writes): position,
    velocity, density, the mass of the pair sums (the state's m; in the kinematic pass
    the areal m / r of a ring), volume, pressure, phase, temperature, vapour fraction,
    vapour mass and the ring radius r (axisymmetric runs; one entry in planar ones)."""
    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    m: np.ndarray
    V: np.ndarray
    p: np.ndarray
    phase: np.ndarray
    T: np.ndarray
    Y: np.ndarray
    M: np.ndarray
    ring_r: np.ndarray


class Surface(NamedTuple):
    """The interface's geometry for the CSF force: the unit normal (zero off the band),
    the curvature and the colour gradient the force is distributed by; with a variable
    sigma (``ForceModel.marangoni``) each particle's sigma and the band's Marangoni
    acceleration (physics/marangoni.py; one entry each otherwise)."""
    unit_normal: np.ndarray
    kappa: np.ndarray
    csf_grad: np.ndarray
    sigma: np.ndarray
    acc_marangoni: np.ndarray


class ForceModel(NamedTuple):
    """The momentum equation's constants (eq. 4, the CSF force of eq. 16 and the
    artificial stress of eqs. 17-19), fixed for a run."""
    mu_pair: np.ndarray        # pair viscosity table by the two phases
    eta2: float                # (eta h)^2 of the viscous term
    density_weighted: bool     # pressure_average = "density"
    full_stress: bool          # viscosity = "full"
    kgc: bool                  # the corrected gradient (physics.gradient_correction)
    cross_shift: bool          # the gas-liquid pair takes the liquid's pressure less its Laplace jump
    limited: bool              # ... limited (cross_phase_pressure = "balanced")
    as_eps: float              # artificial stress: eps of a positive pressure
    as_eps2: float             # ... and of a negative one
    as_n: float                # ... its exponent
    as_p0: float               # ... the pressure it is measured from
    inv_w_dx: float            # 1 / W(dx)
    csf: bool                  # surface tension on
    sigma: float
    rho_liquid: float
    rho_gas: float
    variable: bool             # mu per particle (variable_properties) instead of by phase
    marangoni: bool            # sigma per particle (Surface.sigma) and the Marangoni stress
    av_alpha: float            # artificial viscosity's alpha (physics.artificial_viscosity; 0: off)
    av_c: np.ndarray           # ... the sound speed of each phase
    h: float                   # smoothing length


class Forces(NamedTuple):
    """The force pass's outputs: pair acceleration, CSF acceleration and the hoop's
    pressure-free weight sum (axisymmetric runs)."""
    acc: np.ndarray
    acc_st: np.ndarray
    hoop: np.ndarray


class TransportModel(NamedTuple):
    """The heat and mass transfer's constants (eqs. 5, 6, 10, 12), fixed for a run."""
    k_pair: np.ndarray         # pair conductivity table by the two phases
    cp: np.ndarray             # heat capacity by phase
    D: np.ndarray              # diffusivity by phase
    eta2: float
    reservoir: float           # the walls' exchange factor (reservoir_exchange)
    heat: bool                 # heat_transfer
    mass: bool                 # mass_transfer
    stefan_mode: int           # the Stefan factor's Y* (mass_transfer.STEFAN_Y)
    h_v: float                 # latent heat, where there is no table
    vapour_enthalpy: bool
    volume_mode: int           # phase_change_volume: 0 fixed, 1 exchanged, 2 removed (physics.continuity)
    rho_ref_gas: float         # the open far field's reference density
    hv_table: np.ndarray       # h_v(T) on a grid of 1/T (empty: h_v)
    variable: bool             # k and D per particle (variable_properties) instead of by phase
    variable_cp: bool          # c_p(T): the slopes of the phases' enthalpy tables (physics/enthalpy.py)
    h_tables: np.ndarray       # those tables, a row per phase (a placeholder when off)


class LocalProperties(NamedTuple):
    """Each particle's conductivity, diffusivity and viscosity at its temperature
    (:mod:`evapsph.physics.properties`; one entry each when the properties are the phases')."""
    k: np.ndarray
    D: np.ndarray
    mu: np.ndarray


class TransportRates(NamedTuple):
    """The transport pass's outputs, per particle: heat rate of conduction, mass rate,
    its vapour part, dT/dt, the interface flag, the momentum the transferred mass
    carries, the latent heat a liquid particle's transfer took, and the part of the mass
    rate that changes the density (all of it unless ``phase_change_volume = "exchanged"``,
    :mod:`evapsph.physics.continuity`)."""
    qdot: np.ndarray
    mdot: np.ndarray
    vdot: np.ndarray
    dT: np.ndarray
    interface: np.ndarray
    ptr: np.ndarray
    hv_used: np.ndarray
    mrho: np.ndarray
