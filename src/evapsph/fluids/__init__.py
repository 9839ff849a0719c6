"""Fluids by name: the properties of a named liquid and gas, from a property library.

``[liquid] fluid = "n-heptane"`` and ``[gas] fluid = "nitrogen"`` fill every property the
case does not type, at the case's state (the phase's ``T0`` and the gas ``pressure``):

- :mod:`evapsph.fluids.library`: CoolProp's reference equations of state and transport
  correlations; the DIPPR correlations of Perry's handbook (through ``chemicals``) where
  CoolProp has no transport model (acetone's viscosity and conductivity);
- :mod:`evapsph.fluids.diffusivity`: the vapour-gas diffusivity of Fuller, Schettler &
  Giddings (1966), with the diffusion volumes of Fuller, Ensley & Giddings (1969);
- :mod:`evapsph.fluids.resolve`: which key comes from where, for the case and for
  ``evapsph show-config``.

docs/fluids.md tells a user what comes from where and how to override it.
"""
from evapsph.fluids.library import FluidError, canonical_name, known_fluids
from evapsph.fluids.resolve import resolve

__all__ = ["FluidError", "canonical_name", "known_fluids", "resolve"]
