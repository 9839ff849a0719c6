"""Validated case configuration (TOML <-> pydantic models).

A case is a TOML file with the sections below; every key has a default, a unit and a
description (``evapsph show-config CASE`` prints them all). SI units throughout.
Unknown keys, wrong types and unphysical values raise :class:`ConfigError` with a
one-line message that names the key and the fix.
"""
from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, Strict, model_validator


class ConfigError(ValueError):
    """A configuration problem, with a one-line message naming the key and the fix."""

    def __init__(self, message: str):
        super().__init__(" ".join(str(message).replace("\r", "\\r").replace("\n", "\\n").split(" ")))


def _f(default, unit: str, desc: str, **kw):
    return Field(default, description=desc, json_schema_extra={"unit": unit}, **kw)


# Numbers are strict (a TOML true or "3" where a number belongs is an error, not 1.0 or
# 3.0); a pair may come as a TOML array, its two entries strict numbers.
Pair = Annotated[tuple[float, float], Strict(False)]
#: a sound speed [m/s] or "auto"
SoundSpeed = Annotated[float, Field(ge=0.01, le=1e4)] | Literal["auto"]
StartUp = Annotated[float, Field(ge=0.0, le=1e3)] | Literal["auto"]
BackgroundPressure = Annotated[float, Field(ge=0.0, le=1e9)] | Literal["auto"]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False, strict=True)


class Domain(_Section):
    width: float = _f(2.4e-3, "m", "width of the fluid domain (walls lie outside it)", gt=0)
    height: float = _f(2.4e-3, "m", "height of the fluid domain", gt=0)
    dx: float = _f(4.0e-5, "m", "initial particle spacing", gt=0)
    h_factor: float = _f(1.3, "-", "smoothing length h = h_factor * dx", ge=0.8, le=3.0)
    geometry: Literal["planar", "axisymmetric"] = _f(
        "planar", "-", "planar: x, y of a 2D (per unit depth) flow; axisymmetric: x is the radius r >= 0 and y the axis "
        "z, each particle a ring about the axis x = 0 (a symmetry line, not a wall); docs/axisymmetric.md")
    far_field_radius: float = _f(
        0.0, "m", "a Dirichlet far field: fluid farther than this from the first drop's centre is a wall held at the "
        "gas's T0 and Y0 (a sphere about the axis in axisymmetric runs, a circle in planar ones), the exact outer "
        "boundary of the quasi-steady references; 0 = the box's walls", ge=0)
    far_field_open: bool = _f(
        True, "-", "with far_field_radius: an open far field, an ambient reservoir: the gas next to it exchanges mass "
        "with it by its density excess, gas that crosses into it leaves, and gas particles refine "
        "(physics/open_far_field.py, docs/model.md); false: a closed wall, which the gas that a strong drop's vapour "
        "displaces compresses until the run stops")
    matched_radius: float = _f(
        0.0, "m", "with far_field_radius: the particles end at this radius from the (single) drop's centre, and the "
        "gas out to far_field_radius is the quasi-steady outer solution with Stefan flow, held on the walls there and "
        "carrying on the vapour and heat they absorb (physics/far_field.py; docs/axisymmetric.md); 0 = particles out "
        "to far_field_radius", ge=0)
    liquid_depth: float = _f(
        0.0, "m", "a liquid pool: the box's lattice sites below this height are liquid, at rest at p_r (a flat surface "
        "has no Laplace jump), beside any [[droplets]]; 0 = none. Not with evaporation", ge=0)
    lattice: Literal["square", "hexagonal"] = _f(
        "square", "-", "initial particle lattice: square (spacing dx) or hexagonal (same area per particle; geometry.py)")
    boundary_layers: int = _f(0, "-", "layers of fixed wall particles; 0 = automatic (>= 3 and >= kernel support)", ge=0, le=20)
    gravity: Pair = _f((0.0, 0.0), "m/s^2", "gravitational acceleration (gx, gy); zero in every paper case")
    temperature_gradient: Pair = _f(
        (0.0, 0.0), "K/m", "initial temperature gradient (dT/dx, dT/dy): every particle, walls included, starts at its "
        "phase's T0 plus this times its offset from the box's centre (a thermocapillary start); (0, 0) = uniform")
    max_particles: int = _f(
        5_000_000, "-", "refuse a domain with more fluid particles than this (a guard against a mistyped dx: a particle "
        "takes about 2.4 kB with evaporation on); raise it on a machine with the memory", ge=1)


#: [liquid] and [gas] fluid: a name from the property library (docs/fluids.md)
_FLUID = ("a fluid by name (`evapsph fluids` lists them): every property of this section that the case does not "
          "type comes from the property library at T0 and the gas pressure (docs/fluids.md); none: as typed")


class Liquid(_Section):
    fluid: str | None = _f(None, "-", _FLUID)
    rho: float = _f(1000.0, "kg/m^3", "reference density", gt=0)
    mu: float = _f(1.0e-3, "Pa s", "dynamic viscosity", ge=0)
    k: float = _f(0.6, "W/(m K)", "thermal conductivity", ge=0)
    cp: float = _f(4180.0, "J/(kg K)", "specific heat", gt=0)
    sigma: float = _f(0.0728, "N/m", "surface tension (water at 20 C; missing from the paper's Table 1)", ge=0)
    sigma_T: float = _f(
        0.0, "N/(m K)", "d sigma / dT: sigma(T) = sigma + sigma_T (T - T0) at each particle, with the Marangoni stress "
        "of its gradient along the surface (physics/marangoni.py); 0 = a constant sigma, or with [evaporation] "
        "variable_properties the named liquid's sigma(T)")
    T0: float = _f(353.0, "K", "initial temperature", gt=0)
    expansion_coefficient: float = _f(
        0.0, "1/K", "thermal expansion beta: the liquid's reference density rho / (1 + beta (T - T0)) at each particle's "
        "T (physics/equation_of_state.py); 0 = none (the paper's)", ge=-1e-3, le=1e-2)
    latent_heat: float = _f(2.3e6, "J/kg", "latent heat of vaporisation h_v", gt=0)
    molar_mass: float = _f(0.018, "kg/mol", "molar mass of the vapour M_v", gt=0)
    boiling_point: float = _f(373.0, "K", "boiling point T_b at the ambient pressure (Clausius-Clapeyron reference)", gt=0)
    saturation: Literal["clausius-clapeyron", "antoine", "library"] = _f(
        "clausius-clapeyron", "-", "the saturation law: Clausius-Clapeyron through boiling_point with latent_heat "
        "(default), Antoine's log(p_sat/unit) = A - B/(T + C), or the library's vapour-pressure curve of the named "
        "fluid, tabulated (physics/saturation.py)")
    antoine_A: float = _f(0.0, "-", "Antoine's A (saturation = \"antoine\")")
    antoine_B: float = _f(0.0, "K", "Antoine's B, in the temperature scale of antoine_temperature", ge=0)
    antoine_C: float = _f(0.0, "K", "Antoine's C, in the temperature scale of antoine_temperature")
    antoine_pressure: Literal["Pa", "kPa", "bar", "MPa", "atm", "mmHg"] = _f(
        "bar", "-", "the pressure unit Antoine's coefficients were fitted in")
    antoine_log: Literal["log10", "ln"] = _f("log10", "-", "the logarithm of Antoine's law")
    antoine_temperature: Literal["K", "C"] = _f("K", "-", "the temperature T + C of Antoine's law is in: K or C")
    emissivity: float = _f(
        0.0, "-", "grey-body emissivity of the surface: it absorbs eps sigma_SB (T_w^4 - T_s^4) from surroundings at "
        "the gas's T0 (physics/radiation.py); 0 = no radiation", ge=0, le=1)


class Gas(_Section):
    fluid: str | None = _f(None, "-", _FLUID)
    rho: float = _f(1.2, "kg/m^3", "reference density", gt=0)
    mu: float = _f(2.0e-5, "Pa s", "dynamic viscosity", ge=0)
    k: float = _f(0.046, "W/(m K)", "thermal conductivity", ge=0)
    cp: float = _f(1000.0, "J/(kg K)", "specific heat", gt=0)
    D: float = _f(2.0e-5, "m^2/s", "vapour mass diffusivity", ge=0)
    T0: float = _f(373.0, "K", "initial (and wall) temperature", gt=0)
    Y0: float = _f(0.0, "-", "initial (and wall) vapour mass fraction", ge=0, lt=1)
    molar_mass: float = _f(0.029, "kg/mol", "molar mass of the carrier gas M_a", gt=0)
    pressure: float = _f(101325.0, "Pa", "ambient pressure p (Clausius-Clapeyron: X_s ~ p_atm / p)", gt=0)


class Droplet(_Section):
    x: float = _f(1.2e-3, "m", "centre x")
    y: float = _f(1.2e-3, "m", "centre y")
    radius: float | None = _f(None, "m", "radius of a circular drop (give radius or side)", gt=0)
    side: float | None = _f(None, "m", "side of a square drop (give radius or side)", gt=0)
    velocity: Pair = _f((0.0, 0.0), "m/s", "initial velocity of the drop")
    mode: int = _f(0, "-", "surface-oscillation mode n of an initial velocity perturbation (0 = none)", ge=0, le=20)
    amplitude: float = _f(0.0, "m/s", "velocity amplitude of the mode-n perturbation at the surface", ge=0)
    mode_angle: float = _f(0.0, "degree", "direction of the mode's first crest from the x axis", ge=-180, le=180)

    @model_validator(mode="after")
    def _one_shape(self):
        if (self.radius is None) == (self.side is None):
            raise ValueError("give exactly one of 'radius' (circle) or 'side' (square)")
        return self

    @property
    def shape(self) -> str:
        return "circle" if self.radius is not None else "square"

    @property
    def half_extent(self) -> float:
        return self.radius if self.radius is not None else 0.5 * self.side

    @property
    def equivalent_radius(self) -> float:
        return self.radius if self.radius is not None else self.side / math.sqrt(math.pi)


class DropRow(_Section):
    """A row of equal drops along x in a box sized from them (the paper's Fig. 6(b)); in an
    axisymmetric run, along the axis z (spheres on the axis, the box's width then the
    radius from the axis to the wall). When given, it sets [domain] width and height and
    the [[droplets]]."""
    count: int = _f(2, "-", "number of drops in the row (1: the single-drop reference)", ge=1, le=50)
    radius: float = _f(2.0e-4, "m", "drop radius", gt=0)
    spacing_ratio: float = _f(2.0, "-", "C = L/d: centre distance over diameter", ge=1.0)
    box_spacing_ratio: float | None = _f(
        None, "-", "C used to size the box (default: spacing_ratio); the paper's single drop 'with C = 10' uses 10")
    margin: float = _f(2.0e-3, "m", "gap between the outermost drop surfaces and the boundary", gt=0)


class Numerics(_Section):
    kernel: Literal["hyperbolic", "cubic", "quintic"] = _f("hyperbolic", "-", "smoothing kernel (paper eq. 2 = hyperbolic)")
    cfl: float = _f(0.2, "-", "acoustic CFL number", gt=0, le=1)
    # at most 1e4 m/s, above any real fluid's: a larger one only shrinks the time step
    # (and past 1e154 m/s its square overflows); at least 1 cm/s, below which no drop's flow
    # stays weakly compressible (and a tiny one's square underflows to 0)
    # "auto": Mach 0.1 at the case's capillary, initial and (gas) Stefan speeds, and in the
    # gas rho_g c_g^2 > 2 p_r (theory/sound_speeds.py)
    sound_speed_liquid: SoundSpeed = _f("auto", "m/s", "numerical sound speed of the liquid, or \"auto\"")
    sound_speed_gas: SoundSpeed = _f(
        "auto", "m/s", "numerical sound speed of the gas, or \"auto\"; stable only if rho_g c_g^2 > 2 p_r")
    # "auto": the largest p_r the gas's stiffness bound allows at its sound speed,
    # rho_g c_g^2 / (2 x margin) (theory/sound_speeds.py): 150 Pa for the paper's air at 20 m/s
    p_ref: BackgroundPressure = _f(
        150.0, "Pa", "background pressure p_r of eq. 8, or \"auto\": rho_g c_g^2 / (2 x 1.6) planar, / (2 x 3.6) "
        "axisymmetric, the largest the gas's stability allows (it keeps the gas closer to a receding interface, "
        "but compresses vapour-laden gas, and at a low c_g its step can be unstable; docs/model.md)")
    shepard_every: int = _f(20, "steps", "same-phase Shepard filter interval (0 = off)", ge=0)
    xsph_eps: float = _f(0.05, "-", "XSPH coefficient of eq. 21", ge=0, le=1)
    shifting: float = _f(
        0.0, "-", "particle shifting beta: each step dr = -beta h^2 (dt / dt_acoustic) grad C, C = sum_j V_j W_ij, "
        "at most 0.1 dx (physics/shifting.py; 0 = off, the paper)", ge=0, le=1)
    shifting_phases: Literal["liquid", "fluid"] = _f(
        "fluid", "-", "whom shifting moves: both fluids' particles or the liquid's only (C over every neighbour)")
    pressure_average: Literal["volume", "density"] = _f(
        "volume", "-", "pair pressure of eq. 4: V_i^2 p_i + V_j^2 p_j (Hu & Adams 2006) or the density-weighted p~_ij (docs/model.md)")
    viscosity: Literal["laplacian", "full"] = _f(
        "laplacian", "-", "viscous pair term: mu~ F_ij u_ij of eq. 4 (laplacian, docs/model.md section 4) or (d+2) mu~ (u_ij.r_ij) grad W/(r^2+eta^2) (full, Monaghan-Cleary: the viscous stress of an incompressible flow, its dissipation and its free-surface traction)")
    gradient_correction: bool = _f(
        False, "-", "kernel gradient correction (Bonet & Lok) of the pair pressure and the CSF colour gradient: removes the lattice's shear modulus (false = eq. 4 as printed)")
    cross_phase_pressure: Literal["balanced", "capillary", "plain"] = _f(
        "balanced", "-", "liquid pressure in gas-liquid pairs: p_l - sigma kappa, never below the gas pressure (balanced, default); p_l - sigma kappa; or p_l (plain, the paper)")
    surface_tension: bool = _f(True, "-", "CSF surface tension (eqs. 13-16)")
    colour_normalised: bool = _f(True, "-", "divide eq. 13 by sum V_j W_ij (removes the lattice bias; false = the paper)")
    csf_gradient: Literal["colour", "smoothed"] = _f(
        "colour", "-", "gradient n in the CSF force of eq. 16: eq. 14 on the raw colour (default, matches the pair pressure) or on c_bar (the paper)")
    curvature: Literal["corrected", "paper"] = _f(
        "corrected", "-", "eq. 15 with the reproducing (Adami) normalisation, or as printed")
    curvature_smoothing: bool = _f(
        True, "-", "use the |n|-weighted kernel average of kappa over the band in eq. 16 (false = pointwise, the paper)")
    normal_threshold: float = _f(1.0e-4, "-", "xi * h: normals with |n| <= xi are dropped (paper 1e-4; Morris 0.01)", ge=0)
    artificial_stress_eps: float = _f(0.3, "-", "eps1 of eq. 19: coefficient for tension, p < 0 (0 = off)", ge=0)
    artificial_stress_eps2: float = _f(
        0.0, "-", "eps2 of eq. 19: coefficient for compression, p > 0 (0 = Monaghan's fluid form, default; 0.3 = the reading of eqs. 17-19 with both coefficients)", ge=0)
    artificial_stress_pressure: Literal["gauge", "absolute"] = _f(
        "gauge", "-", "pressure in S_k of eq. 19: p - p_r (default) or p as in the paper")
    artificial_stress_n: int = _f(4, "-", "exponent n of f_ij in eq. 17", ge=1, le=12)
    eta: float = _f(0.1, "-", "eta / h in the viscous term's regularisation", gt=0)
    artificial_viscosity: float = _f(
        0.0, "-", "alpha of Monaghan's artificial viscosity between approaching particles of one phase, "
        "Pi = -alpha c h (u_ij.r_ij) / (rho_bar (r^2 + eta^2)): it damps the weakly compressible fluid's acoustic "
        "modes (physics/artificial_viscosity.py; 0 = off, the paper)", ge=0, le=2)
    wall_pressure: Literal["reference", "fluid"] = _f(
        "reference", "-", "the walls' pressure in eq. 4: p_r (reference, docs/model.md section 8) or the fluid's next to them, "
        "extrapolated (fluid, Adami, Hu & Adams 2012)")
    ring_refinement: bool = _f(
        True, "-", "axisymmetric runs: split rings the flow spread thin, merge rings it crowded (physics/ring_refinement.py; "
        "planar runs never refine)")
    ring_split_above: float = _f(1.8, "-", "areal mass m / (r rho_ref dx^2) above which a ring splits in two", gt=1, le=10)
    ring_merge_below: float = _f(0.4, "-", "areal mass below which a ring merges into its nearest ring of its phase",
                                 ge=0, lt=1)
    max_particle_growth: float = _f(
        4.0, "-", "the most particles a run may hold, as a multiple of its initial count (ring refinement adds "
        "particles); past it the run stops", ge=1, le=1000)
    initial_pressure: Literal["laplace", "reference"] = _f(
        "laplace", "-", "initial liquid pressure: p_r + sigma/R_eq (at rest) or p_r")


#: the largest evaporation clock factor accepted (docs/user-guide.md, "The evaporation clock")
ACCELERATION_MAX = 1000.0


class Evaporation(_Section):
    """Heat and mass transfer, docs/model.md sections 5-8 (off: the capillary engine only)."""
    enabled: bool = _f(False, "-", "heat and mass transfer (eqs. 5-7, 9-12) and merging/splitting")
    acceleration: float = _f(
        1.0, "-", "evaporation clock K: every transport rate (conduction, latent heat, vapour transfer, the walls' "
        "uptake, the mass source) runs K times faster than the flow; times shown are transport time (1 = the "
        "paper's physics; docs/user-guide.md)", gt=0, le=ACCELERATION_MAX)
    acceleration_ramp: float = _f(
        0.02, "s", "the clock's start: K rises linearly from 1 to acceleration over this much transport time "
        "(at full K from t = 0 the start's vapour burst can throw a gas particle out of the box; 0 = no ramp; "
        "not in frozen mode)", ge=0, le=1e3)
    transport_stepping: Literal["rkl2", "rkl1", "euler"] = _f(
        "rkl2", "-", "how a flow step's K dt of transport is taken when it exceeds the explicit transport limit: "
        "one RKL2 super-step (second order, s ~ 2 sqrt(K dt/dt_e) passes; Meyer, Balsara & Aslam 2014), one RKL1 "
        "super-step (first order, s ~ sqrt(2 K dt/dt_e) passes; Meyer et al. 2012) or forward-Euler sub-steps "
        "(K dt/dt_e passes); docs/user-guide.md")
    surface_ramp: StartUp = _f(
        "auto", "s", "start-up of the surface mass fraction: Y_s rises linearly from the gas's Y0 over this much "
        "transport time (\"auto\": the time in which the first gas layer's growth stays at the Stefan outflow, "
        "0 where diffusion fills it slower anyway; theory/outflow.py), or a number (0 = none)")
    heat_transfer: bool = _f(True, "-", "conduction with the latent-heat sink (eq. 5); false: T stays fixed")
    mass_transfer: bool = _f(True, "-", "gas-liquid (eq. 10) and gas-gas (eq. 12) transfer")
    frozen: bool = _f(False, "-", "verification mode: particles do not move, only T, Y and mass evolve")
    stefan_Y: Literal["mean", "interface", "gas"] = _f(
        "mean", "-", "Y* in the Stefan factor 1/(1-Y*) of eq. 10: pair mean (default), interface Y_s, or gas Y (paper)")
    saturation_cap: float = _f(0.95, "-", "upper bound of Y_s (Clausius-Clapeyron gives Y_s -> 1 at T_b)", gt=0, lt=1)
    laplacian_correction: bool = _f(
        True, "-", "rescale the Cleary Laplacian of eqs. 5, 6 by its lattice moment, pair-averaged (false: as printed, 3.6 % low on a lattice)")
    reservoir_exchange: Literal["interface", "centre"] = _f(
        "interface", "-", "Y_s (liquid) and the wall T, Y held at the interface: pair coefficient doubled, gas-side "
        "resistance only, as harmonic k gives for k_l >> k_g (default); 'centre': at the particle centres (eq. 10 as printed)")
    phase_change_volume: Literal["fixed", "exchanged", "removed"] = _f(
        "fixed", "-", "fixed: a particle keeps its volume through a transfer, its density follows its mass (eq. 3); "
        "exchanged: the liquid's volume goes with its evaporated mass to the gas particle that takes it, so the gas "
        "follows the receding surface; removed: the liquid's volume goes with its mass and the gas particle keeps "
        "its own (docs/model.md section 2; frozen runs keep fixed)")
    vapour_enthalpy: bool = _f(False, "-", "gas particles also receive the vapour's sensible heat (T_l - T_g) mdot/m_g")
    variable_properties: bool = _f(
        False, "-", "the conductivity, viscosity and heat capacity of each phase, the gas's diffusivity and the surface "
        "tension follow each particle's temperature, from the named fluids (needs [liquid] fluid and [gas] fluid; a "
        "typed k, mu, cp, D or sigma stays constant; physics/properties.py, physics/enthalpy.py, docs/fluids.md)")
    gas_mixture: bool = _f(
        True, "-", "with variable_properties: the gas's k and mu mixed with the vapour's at each particle's vapour "
        "fraction (Wilke; Wassiljewa, Mason & Saxena); false: the carrier's alone")
    merge_split: bool = _f(True, "-", "merge liquid particles below merge_ratio m_ref, split as many heavy gas particles")
    merge_ratio: float = _f(0.5, "-", "gamma = m/m_ref below which a liquid particle merges", gt=0, lt=1)
    split_distance: float = _f(0.6, "dx", "separation of the two daughters of a split (the paper: 0.5)", ge=0.2, le=1.0)
    split_min_distance: float = _f(0.3, "dx", "daughters are never placed closer than this to another particle", ge=0, le=1.0)


class Run(_Section):
    end_time: float = _f(5.0e-3, "s", "simulated end time", gt=0)
    output_interval: float = _f(2.5e-4, "s", "interval between particle frames", gt=0)
    max_steps: int = _f(0, "-", "stop after this many steps (0 = no limit)", ge=0)
    end_d2: float = _f(0.0, "-", "end the run, complete, when the liquid's d^2/d0^2 falls to this (0 = run to end_time)",
                       ge=0, lt=1)
    checkpoint_interval: float = _f(300.0, "s (wall)", "wall-clock time between restart points (0 = only at the end and on signals)", ge=0)
    name: str = _f("custom", "-", "case name shown in outputs")


class Output(_Section):
    history_interval: float = _f(0.0, "s", "interval between history.csv rows (0 = output_interval/10)", ge=0)
    vtk: bool = _f(True, "-", "write the ParaView time series (paraview/*.vtu + particles.pvd)")
    figures: bool = _f(True, "-", "write figures/ at the end of the run")


class Config(_Section):
    domain: Domain = Field(default_factory=Domain)
    liquid: Liquid = Field(default_factory=Liquid)
    gas: Gas = Field(default_factory=Gas)
    droplets: list[Droplet] = Field(default_factory=list)
    drop_row: DropRow | None = None
    numerics: Numerics = Field(default_factory=Numerics)
    evaporation: Evaporation = Field(default_factory=Evaporation)
    run: Run = Field(default_factory=Run)
    output: Output = Field(default_factory=Output)
    # set by from_dict from the named fluids (evapsph.fluids): each [liquid]/[gas] key's
    # source, and the liquid's tabulated saturation curve (T, p_sat, h_v) for saturation = "library"
    _sources: dict = PrivateAttr(default_factory=dict)
    _curve: tuple | None = PrivateAttr(default=None)
    _tables: dict | None = PrivateAttr(default=None)

    def __eq__(self, other) -> bool:
        """Equal cases have equal keys; where their numbers came from does not count."""
        return isinstance(other, Config) and self.model_dump() == other.model_dump()

    __hash__ = None

    @property
    def sources(self) -> dict[tuple[str, str], str]:
        """(section, key) -> where the number came from: typed, default, the library or a correlation."""
        return self._sources

    def quasi_steady_estimate(self):
        """The quasi-steady evaporation constant of the case's named fluids in stagnant gas at
        its far state (:func:`evapsph.fluids.quasi_steady.evaporation_constant`, an
        ``Estimate``); None unless both fluids are named."""
        if not (self.liquid.fluid and self.gas.fluid):
            return None
        from evapsph.fluids.quasi_steady import evaporation_constant

        return evaporation_constant(self.liquid.fluid, self.gas.fluid, self.gas.T0, self.gas.pressure, self.gas.Y0)

    @property
    def saturation_curve(self) -> tuple | None:
        """The named liquid's (T, p_sat, h_v) on a grid uniform in 1/T, where [liquid] saturation = "library"."""
        return self._curve

    @property
    def property_tables(self) -> dict | None:
        """Where an evaporating case sets [evaporation] variable_properties: the temperature grid
        ``T`` and, on it, ``k_liquid``, ``mu_liquid``, ``k_gas``, ``mu_gas`` and ``D``
        (evapsph.fluids.resolve); else None."""
        return self._tables

    @model_validator(mode="after")
    def _geometry(self):
        if self.drop_row is not None:
            self._place_row()
        d = self.domain
        for name, length in (("width", d.width), ("height", d.height)):
            cells = length / d.dx
            if not math.isfinite(cells) or cells > 1e9:
                raise ValueError(f"[domain] {name}/dx = {cells:g} particles across; check [domain] dx "
                                 f"(lengths are in metres: 0.04 mm is 4e-5)")
            if abs(cells - round(cells)) > 1e-6 * max(cells, 1.0):
                raise ValueError(f"[domain] {name} = {length:g} m is not a whole number of dx = {d.dx:g} m; "
                                 f"choose dx so that {name}/dx is an integer")
            if round(cells) < 8:
                raise ValueError(f"[domain] {name}/dx = {cells:g} is below 8 particles; reduce [domain] dx "
                                 f"(lengths are in metres: 0.04 mm is 4e-5)")
        n_fluid = (d.width / d.dx) * (d.height / d.dx)  # a float: a dx of 1e-300 must not overflow an int
        if n_fluid > d.max_particles:
            raise ValueError(f"[domain] dx = {d.dx:g} m gives {n_fluid:.3g} fluid particles, above [domain] max_particles "
                             f"= {d.max_particles:.3g} (about 2.4 kB each); check dx (lengths are in metres: 0.04 mm "
                             f"is 4e-5) or raise [domain] max_particles")
        axis = d.geometry == "axisymmetric"
        if axis:
            self._check_axisymmetric()
        liq = self.liquid
        if liq.saturation == "library" and liq.fluid is None:
            raise ValueError('[liquid] saturation = "library" takes the vapour-pressure curve of [liquid] fluid; '
                             'name the fluid, or choose saturation = "clausius-clapeyron" or "antoine"')
        if liq.saturation == "antoine" and not (liq.antoine_B > 0 and math.isfinite(liq.antoine_A + liq.antoine_C)):
            raise ValueError('[liquid] saturation = "antoine" needs antoine_A, antoine_B (> 0) and antoine_C, with '
                             "antoine_pressure, antoine_log and antoine_temperature naming their units; set them")
        for n, drop in enumerate(self.droplets):
            a = drop.half_extent
            a_x = 0.0 if axis else a  # on the axis, a drop's far half is the mirror image
            if drop.x - a_x < 0 or drop.x + a > d.width or drop.y - a < 0 or drop.y + a > d.height:
                raise ValueError(f"[[droplets]] #{n + 1} at ({drop.x:g}, {drop.y:g}) m with half-size {a:g} m lies "
                                 f"outside the {d.width:g} x {d.height:g} m domain; move it or shrink it (SI units)")
            if 2 * a < 2 * d.dx:
                raise ValueError(f"[[droplets]] #{n + 1} is smaller than 2 dx; refine [domain] dx or enlarge the drop")
        self._check_temperature_laws()
        if d.liquid_depth:
            if not 2 * d.dx <= d.liquid_depth <= d.height - 2 * d.dx:
                raise ValueError(f"[domain] liquid_depth = {d.liquid_depth:g} m leaves less than 2 dx of liquid or of gas "
                                 f"in the {d.height:g} m box; choose a depth between {2 * d.dx:g} and "
                                 f"{d.height - 2 * d.dx:g} m")
            if self.evaporation.enabled:
                raise ValueError("[domain] liquid_depth: a pool does not evaporate yet (the evaporation's diagnostics "
                                 "read drops); set liquid_depth = 0 or [evaporation] enabled = false")
        if d.far_field_radius:
            self._check_far_field(axis)
        elif d.matched_radius:
            raise ValueError("[domain] matched_radius needs [domain] far_field_radius (the outer solution's R_inf); "
                             "set it, or set matched_radius = 0")
        ev = self.evaporation
        if ev.enabled and ev.frozen and not (ev.heat_transfer or ev.mass_transfer):
            raise ValueError("[evaporation] frozen = true with heat_transfer and mass_transfer both false has nothing "
                             "to evolve; switch one of them on")
        num = self.numerics
        if num.ring_merge_below * 2.0 >= num.ring_split_above:
            raise ValueError(f"[numerics] ring_merge_below = {num.ring_merge_below:g} must be below half of "
                             f"ring_split_above = {num.ring_split_above:g}, or a merged ring would split again")
        if ev.split_min_distance >= ev.split_distance:
            raise ValueError(f"[evaporation] split_min_distance = {ev.split_min_distance:g} must be below "
                             f"split_distance = {ev.split_distance:g} (both in dx)")
        if self.run.output_interval > self.run.end_time:
            self.run.output_interval = self.run.end_time
        return self

    def _check_temperature_laws(self):
        """sigma_T's sigma and the expansion's reference density stay positive over the
        temperatures the case starts with (the two T0 and the initial gradient's extremes)."""
        d, liq = self.domain, self.liquid
        if not (liq.sigma_T or liq.expansion_coefficient):
            return
        spread = 0.5 * (abs(d.temperature_gradient[0]) * d.width + abs(d.temperature_gradient[1]) * d.height)
        lo, hi = min(liq.T0, self.gas.T0) - spread, max(liq.T0, self.gas.T0) + spread
        for T in (lo, hi):
            if liq.sigma + liq.sigma_T * (T - liq.T0) <= 0:
                raise ValueError(f"[liquid] sigma_T = {liq.sigma_T:g} N/(m K) makes sigma negative at {T:g} K, a "
                                 f"temperature of this case; choose |sigma_T| below {liq.sigma / abs(T - liq.T0):.3g}")
            if 1 + liq.expansion_coefficient * (T - liq.T0) <= 0.5:
                raise ValueError(f"[liquid] expansion_coefficient = {liq.expansion_coefficient:g} 1/K halves the "
                                 f"liquid's volume or worse at {T:g} K, a temperature of this case; check its sign "
                                 "and units (1/K)")

    def _check_far_field(self, axis: bool):
        """The far field must hold the drops and fit in the box."""
        d, R_inf = self.domain, self.domain.far_field_radius
        if not self.droplets:
            raise ValueError("[domain] far_field_radius is centred on the first drop: give a [[droplets]] entry "
                             "or set far_field_radius = 0")
        c = self.droplets[0]
        for n, drop in enumerate(self.droplets):
            reach = math.hypot(drop.x - c.x, drop.y - c.y) + drop.half_extent
            if reach + 2 * d.dx > R_inf:
                raise ValueError(f"[domain] far_field_radius = {R_inf:g} m does not hold [[droplets]] #{n + 1} "
                                 f"(it reaches {reach:g} m from the first drop's centre); raise it")
        R_box, key = R_inf, "far_field_radius"
        if d.matched_radius:
            R_c, R = d.matched_radius, c.half_extent
            if len(self.droplets) > 1:
                raise ValueError("[domain] matched_radius assumes one drop's radially symmetric far field, and the "
                                 f"case has {len(self.droplets)} [[droplets]]; set matched_radius = 0")
            if R_c >= R_inf:
                raise ValueError(f"[domain] matched_radius = {R_c:g} m must lie inside far_field_radius = {R_inf:g} m; "
                                 "lower it, or set it to 0 for particles out to the far field")
            if R_c < 2.0 * R or R_c - 4.0 * d.dx < R + 4.0 * d.dx:
                raise ValueError(f"[domain] matched_radius = {R_c:g} m is too close to the drop (radius {R:g} m): "
                                 "the outer solution needs R_c >= 2 R and 8 dx of gas outside the drop; raise it")
            R_box, key = R_c, "matched_radius"
        lo_x = 0.0 if axis else c.x - R_box
        if lo_x < 0 or c.x + R_box > d.width or c.y - R_box < 0 or c.y + R_box > d.height:
            raise ValueError(f"[domain] {key} = {R_box:g} m about ({c.x:g}, {c.y:g}) m leaves the "
                             f"{d.width:g} x {d.height:g} m domain; enlarge [domain] width/height or lower it")

    def _check_axisymmetric(self):
        """What the axisymmetric mode needs: drops on the axis, the models it has."""
        for n, drop in enumerate(self.droplets):
            if drop.x != 0.0:
                raise ValueError(f"[[droplets]] #{n + 1} x = {drop.x:g} m: in an axisymmetric run a drop is a body of "
                                 "revolution and must sit on the axis; set x = 0 ([domain] geometry)")
            if drop.mode not in (0, 2) or (drop.mode == 2 and drop.mode_angle != 0.0):
                raise ValueError(f"[[droplets]] #{n + 1} mode = {drop.mode}: an axisymmetric drop takes the "
                                 "axisymmetric mode 2 only (mode = 2, mode_angle = 0) or none (mode = 0)")
        if self.numerics.gradient_correction:
            raise ValueError("[numerics] gradient_correction is not available in the axisymmetric mode yet; "
                             "set it to false ([domain] geometry)")
        if self.numerics.viscosity != "laplacian":
            raise ValueError(f"[numerics] viscosity = \"{self.numerics.viscosity}\" is not available in the "
                             "axisymmetric mode yet; use \"laplacian\" ([domain] geometry)")
        if self.domain.gravity[0] != 0.0:
            raise ValueError("[domain] gravity: in an axisymmetric run gravity can only point along the axis; "
                             "set its x component to 0")

    def _place_row(self):
        row = self.drop_row
        if self.droplets:
            raise ValueError("give either [drop_row] or [[droplets]], not both")
        R, n = row.radius, row.count
        L = row.spacing_ratio * 2 * R
        C_box = row.box_spacing_ratio if row.box_spacing_ratio is not None else row.spacing_ratio
        # the box holds the row at C_box; a single drop sits at its centre
        length = 2 * (row.margin + R) + max(n - 1, 1) * C_box * 2 * R
        dx = self.domain.dx
        length = round(length / dx) * dx
        if self.domain.geometry == "axisymmetric":
            # spheres on the axis z; the box's width is the radius from the axis to its wall
            width, height = round((row.margin + R) / dx) * dx, length
            z0 = 0.5 * height - 0.5 * (n - 1) * L
            drops = [Droplet(x=0.0, y=z0 + k * L, radius=R) for k in range(n)]
        else:
            width, height = length, round(2 * (row.margin + R) / dx) * dx
            x0 = 0.5 * width - 0.5 * (n - 1) * L
            drops = [Droplet(x=x0 + k * L, y=0.5 * height, radius=R) for k in range(n)]
        object.__setattr__(self.domain, "width", width)
        object.__setattr__(self.domain, "height", height)
        object.__setattr__(self, "droplets", drops)

    # --- derived quantities -------------------------------------------------------
    @property
    def h(self) -> float:
        return self.domain.h_factor * self.domain.dx

    @property
    def history_interval(self) -> float:
        return self.output.history_interval or self.run.output_interval / 10.0


# ----------------------------------------------------------------------------------
# loading


def builtin_cases() -> dict[str, Path]:
    """Built-in case names and their TOML files."""
    root = resources.files("evapsph") / "cases"
    return {Path(p.name).stem: Path(str(p)) for p in root.iterdir() if p.name.endswith(".toml")}


def _loc_text(loc) -> str:
    parts = [p for p in loc if not (isinstance(p, str) and p in ("function-after", "tuple", "constrained-float",
                                                                  "literal['auto']"))]
    if not parts:
        return "config"
    head = parts[0]
    if head == "droplets":
        text = "[[droplets]]"
        if len(parts) > 1 and isinstance(parts[1], int):
            text += f" #{parts[1] + 1}"
            rest = parts[2:]
        else:
            rest = parts[1:]
    else:
        text = f"[{head}]"
        rest = parts[1:]
    if rest:
        text += " " + ".".join(str(p) for p in rest)
    return text


def _first_error(err: ValidationError, data: dict) -> str:
    e = err.errors()[0]
    loc = e.get("loc", ())
    where = _loc_text(loc)
    kind = e.get("type", "")
    msg = e.get("msg", "invalid value")
    if kind == "extra_forbidden":
        section = loc[0] if loc else ""
        model = {"droplets": Droplet}.get(section) or Config.model_fields.get(section, None)
        fields = model.model_fields if isinstance(model, type) else (
            model.annotation.model_fields if model is not None and hasattr(model.annotation, "model_fields")
            else Config.model_fields)
        valid = ", ".join(fields)
        return f"unknown key {where}: valid keys here are {valid}; fix the spelling or remove it"
    if msg.startswith("Value error, "):
        text = msg[len("Value error, "):]
        return text if text.startswith("[") or where == "config" else f"{where}: {text}"
    inp = e.get("input")
    got = f" (got {inp!r})" if not isinstance(inp, dict | list) else ""
    if "constrained-float" in loc and kind in ("float_type", "float_parsing", "literal_error"):
        msg = 'input should be a number or "auto"'  # a sound speed or the surface ramp
    fix = "; see `evapsph show-config` for the expected value and unit"
    return f"{where}: {msg.lower()}{got}{fix}"


def from_dict(data: dict) -> Config:
    """Validate a nested dict (as read from TOML) into a :class:`Config`."""
    if not isinstance(data, dict):
        raise ConfigError(f"config must be a table of sections, got {type(data).__name__}")
    resolved = _resolve_fluids(data)
    try:
        cfg = Config.model_validate(resolved.data)
    except ValidationError as err:
        raise ConfigError(_first_error(err, resolved.data)) from None
    cfg._sources, cfg._curve, cfg._tables = resolved.sources, resolved.curve, resolved.tables
    return cfg


def _resolve_fluids(data: dict):
    """The case with its named fluids' properties filled in (evapsph.fluids)."""
    from evapsph.fluids import FluidError, resolve
    defaults = {"liquid": {"T0": Liquid.model_fields["T0"].default},
                "gas": {"T0": Gas.model_fields["T0"].default, "pressure": Gas.model_fields["pressure"].default}}
    try:
        return resolve(data, defaults)
    except FluidError as err:
        raise ConfigError(str(err)) from None


def read_toml(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        names = ", ".join(sorted(builtin_cases()))
        raise ConfigError(f"case file '{path}' not found; give a TOML path or a built-in case ({names})")
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{path}: not valid TOML ({err}); fix the syntax") from None
    except OSError as err:
        raise ConfigError(f"cannot read case file '{path}': {err.strerror}") from None


def case_dict(case: str | Path) -> dict:
    """Raw dict of a built-in case name or a TOML path."""
    cases = builtin_cases()
    if isinstance(case, str) and case in cases:
        return read_toml(cases[case])
    return read_toml(case)


def parse_override(text: str) -> tuple[list[str | int], Any]:
    """Parse ``section.key=value`` (value in TOML syntax; bare words are strings)."""
    if "=" not in text:
        raise ConfigError(f"--set '{text}': expected section.key=value, e.g. --set domain.dx=2e-5")
    key, raw = text.split("=", 1)
    path: list[str | int] = []
    for part in key.strip().split("."):
        if not part:
            raise ConfigError(f"--set '{text}': empty key part; expected section.key=value")
        path.append(int(part) if part.isdigit() else part)
    if len(path) < 2:
        raise ConfigError(f"--set '{text}': name the section too, e.g. --set liquid.{path[0]}={raw}")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return path, value


def apply_overrides(data: dict, overrides: list[str] | None) -> dict:
    for text in overrides or []:
        path, value = parse_override(text)
        node: Any = data
        for n, part in enumerate(path[:-1]):
            if isinstance(part, int):
                if not isinstance(node, list) or part >= len(node):
                    raise ConfigError(f"--set '{text}': there is no entry #{part} in {path[n - 1]}")
                node = node[part]
            else:
                if not isinstance(node, dict):
                    raise ConfigError(f"--set '{text}': '{part}' is not a section")
                node = node.setdefault(part, {})
        last = path[-1]
        if isinstance(last, int) or not isinstance(node, dict):
            raise ConfigError(f"--set '{text}': expected section.key=value")
        node[last] = value
    return data


def load_config(source: "str | Path | dict | Config", overrides: list[str] | None = None) -> Config:
    """A :class:`Config` from a case name, a TOML path, a dict or a Config, with overrides."""
    if isinstance(source, Config):
        # the numbers the library filled in are resolved again, so that an override of the state moves them
        data = source.model_dump()
        for (section, key), where in source.sources.items():
            if where != "typed" and isinstance(data.get(section, {}).get(key), float):
                del data[section][key]
    elif isinstance(source, dict):
        data = _deepcopy(source)
    else:
        data = case_dict(source)
        if isinstance(source, str) and source in builtin_cases():
            data.setdefault("run", {}).setdefault("name", source)
    return from_dict(apply_overrides(data, overrides))


def _deepcopy(d):
    if isinstance(d, dict):
        return {k: _deepcopy(v) for k, v in d.items()}
    if isinstance(d, list):
        return [_deepcopy(v) for v in d]
    return d


# ----------------------------------------------------------------------------------
# writing


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, tuple | list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(v)


def _section_lines(model: BaseModel, sources: dict[str, str] | None = None) -> list[str]:
    """The section's keys, each with its unit and meaning, and where ``sources`` is given
    the source of its number (typed, default, the library or a correlation)."""
    lines = []
    for name, field in type(model).model_fields.items():
        value = getattr(model, name)
        unit = (field.json_schema_extra or {}).get("unit", "")
        comment = f"  # [{unit}] {field.description}" if unit else f"  # {field.description}"
        if sources is not None and (isinstance(value, float) or name in sources):
            comment += f" <- {sources.get(name, 'default')}"
        if value is None:
            lines.append(f"# {name} ={comment}")
        else:
            lines.append(f"{name} = {_toml_value(value)}{comment}")
    return lines


def to_toml(cfg: Config) -> str:
    """The complete resolved configuration as TOML, every default written, units in comments."""
    out = ["# evapsph resolved configuration (SI units)", ""]
    for name in ("domain", "liquid", "gas", "numerics", "evaporation", "run", "output"):
        out.append(f"[{name}]")
        sources = None
        if name in ("liquid", "gas"):
            sources = {key: src for (section, key), src in cfg.sources.items() if section == name}
        out += _section_lines(getattr(cfg, name), sources)
        out.append("")
    if cfg.drop_row is not None:
        out.append("[drop_row]  # sets [domain] width/height and the drops below")
        out += _section_lines(cfg.drop_row)
        out.append("")
        return "\n".join(out)
    for drop in cfg.droplets:
        out.append("[[droplets]]")
        out += _section_lines(drop)
        out.append("")
    return "\n".join(out)
