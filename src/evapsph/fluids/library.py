"""Properties of a named fluid at a state, from CoolProp (and Perry's DIPPR tables).

Why CoolProp: it carries reference-quality Helmholtz equations of state for every fluid a
drop user names here (water, the alcohols, acetone, the n-alkanes, nitrogen, air), with
their published transport correlations and surface tensions, valid up to and above the
critical pressure that the high-pressure regime reaches; it is a compiled, well-kept
library with a stable interface (``PropsSI``). Where it has no transport model (acetone's
viscosity and thermal conductivity), the liquid's value comes from the DIPPR equations of
Perry's Chemical Engineers' Handbook, 8th ed., Tables 2-313 and 2-315, as the ``chemicals``
package carries them.

Each function returns ``{key: (value, source)}`` in SI units, the keys being the case's
``[liquid]`` or ``[gas]`` keys. A :class:`FluidError` is one line naming the key to type.
"""
from __future__ import annotations

import difflib
import functools
import re

import numpy as np

from evapsph.fluids.diffusivity import diffusion_volume, fuller

#: the names tested (tests/test_fluids.py), as a user types them (CoolProp takes them all)
NAMED = ("water", "ethanol", "methanol", "acetone", "n-heptane", "n-decane", "n-dodecane", "nitrogen", "air")
P_ATM = 101325.0


class FluidError(ValueError):
    """A named fluid the library cannot give, or a state it cannot have; one line."""


@functools.cache
def _cp():
    import CoolProp.CoolProp as CP  # imported on first use: a case without fluid names never pays for it
    return CP


@functools.cache
def _names() -> dict[str, str]:
    """Lower-case name or alias -> CoolProp's name, for every pure fluid CoolProp has."""
    CP = _cp()
    out = {}
    for name in CP.get_global_param_string("fluids_list").split(","):
        out[name.lower()] = name
        for alias in CP.get_fluid_param_string(name, "aliases").split(","):
            if alias.strip():
                out.setdefault(alias.strip().lower(), name)
    return out


def known_fluids() -> list[str]:
    """The names a case may give, one per fluid (CoolProp's names, lower case)."""
    return sorted({n.lower() for n in _names().values()})


def canonical_name(name: str, key: str = "fluid") -> str:
    """CoolProp's name for ``name`` (case-insensitive, aliases accepted), or a one-line
    error that lists the close names."""
    table = _names()
    hit = table.get(str(name).strip().lower())
    if hit is not None:
        return hit
    close = difflib.get_close_matches(str(name).lower(), list(table), n=5, cutoff=0.6)
    close = list(dict.fromkeys(table[c].lower() for c in close))
    hint = f"close names: {', '.join(close)}" if close else "no close name"
    raise FluidError(f"{key} = {name!r} is not a fluid the property library knows ({hint}); "
                     "`evapsph fluids` lists them all")


def library_version() -> str:
    return f"CoolProp {_cp().get_global_param_string('version')}"


def props(out: str, name: str, *state) -> float:
    """CoolProp's PropsSI(out, *state, name) in SI units; a FluidError of one line where it has none."""
    try:
        return float(_cp().PropsSI(out, *state, name))
    except ValueError as err:
        raise FluidError(" ".join(str(err).split())) from None


def molar_mass(name: str) -> float:
    return props("M", name)


def critical_point(name: str) -> tuple[float, float]:
    return props("Tcrit", name), props("pcrit", name)


def saturation_temperature(name: str, p: float) -> float | None:
    """T_sat at p; None at or above the critical pressure."""
    T_c, p_c = critical_point(name)
    if p >= p_c:
        return None
    return props("T", name, "P", p, "Q", 0)


def vapour_pressure(name: str, T: float) -> float:
    """p_sat(T) [Pa] on the saturation curve."""
    return props("P", name, "T", T, "Q", 0)


def pair_diffusivity(vapour: str, carrier: str, T: float, p: float, M_v: float, M_g: float) -> float:
    """Fuller's D of the named vapour in the named carrier at T and p (molar masses given, as
    the case has them); a ValueError where a molecule has no diffusion volume."""
    return fuller(T, p, M_v, M_g, diffusion_volume(vapour, formula(vapour)), diffusion_volume(carrier, formula(carrier)))


def latent_heat(name: str, T: float) -> float:
    """h_v(T) = h(saturated vapour) - h(saturated liquid) at T."""
    return props("H", name, "T", T, "Q", 1) - props("H", name, "T", T, "Q", 0)


def formula(name: str) -> dict[str, int]:
    """Atoms of the molecule, from CoolProp's formula string ("C_{7}H_{16}"); {} if it has none."""
    text = _cp().get_fluid_param_string(name, "formula")
    atoms: dict[str, int] = {}
    for element, count in re.findall(r"([A-Z][a-z]?)(?:_\{(\d+)\})?", text if text != "N/A" else ""):
        atoms[element] = atoms.get(element, 0) + int(count or 1)
    return atoms


def _where(name: str, T: float, p: float) -> str:
    return f"{library_version()}, {name} at {T:g} K, {p:g} Pa"


# Perry's 8th ed. DIPPR coefficients (through chemicals), where CoolProp has no transport model
_PERRY = {"mu": ("chemicals.viscosity", "mu_data_Perrys_8E_2_313", "EQ101", "Table 2-313"),
          "k": ("chemicals.thermal_conductivity", "k_data_Perrys_8E_2_315", "EQ100", "Table 2-315")}


def _perry_liquid(key: str, name: str, T: float) -> tuple[float, str] | None:
    import importlib
    import warnings
    module, table, equation, label = _PERRY[key]
    cas = _cp().get_fluid_param_string(name, "CAS")
    with warnings.catch_warnings():  # the package's table reader uses a pandas argument pandas 3 deprecates
        warnings.simplefilter("ignore")
        data = getattr(importlib.import_module(module), table)
    if cas not in data.index:
        return None
    row = data.loc[cas]
    coeffs = [float(row[f"C{n}"]) for n in range(1, 6)]
    value = float(getattr(importlib.import_module("chemicals.dippr"), equation)(T, *coeffs))
    inside = float(row["Tmin"]) <= T <= float(row["Tmax"])
    note = "" if inside else f", extrapolated beyond {float(row['Tmin']):g}-{float(row['Tmax']):g} K"
    return value, f"Perry's 8th ed. {label} (DIPPR, via chemicals), {name} at {T:g} K{note}"


def _transport(key: str, name: str, T: float, p: float, section: str, liquid: bool):
    code = {"mu": "V", "k": "L"}[key]
    try:
        return float(_cp().PropsSI(code, "T", T, "P", p, name)), _where(name, T, p)
    except ValueError:
        pass
    hit = _perry_liquid(key, name, T) if liquid else None
    if hit is None:
        raise FluidError(f"[{section}] {key}: the property library has no {'viscosity' if key == 'mu' else 'thermal conductivity'} "
                         f"for {name.lower()}; type [{section}] {key}")
    return hit


def transport(key: str, name: str, T: float, p: float, section: str, liquid: bool) -> float:
    """The viscosity ("mu") or thermal conductivity ("k") of ``name`` at (T, p): CoolProp's,
    else Perry's for a liquid."""
    return _transport(key, name, T, p, section, liquid)[0]


def vapour_transport(key: str, name: str, T: float, p: float) -> float | None:
    """The viscosity ("mu") or conductivity ("k") of ``name`` as a gas at T: at p where it is
    vapour there, else at half its vapour pressure at T (a dilute vapour: a gas's mu and k
    hardly depend on pressure); None where the library has none."""
    T_sat = saturation_temperature(name, p)
    if T_sat is not None and T < T_sat + 0.5:
        p = 0.5 * props("P", name, "T", T, "Q", 1)
    try:
        return float(_cp().PropsSI({"mu": "V", "k": "L"}[key], "T", T, "P", p, name))
    except ValueError:
        return None


def liquid(name: str, T: float, p: float) -> dict[str, tuple[float, str]]:
    """The [liquid] keys of ``name`` as a liquid at T (its T0) and the gas pressure p."""
    T_c, p_c = critical_point(name)
    T_min = props("Tmin", name)
    if T < T_min:
        raise FluidError(f"[liquid] T0 = {T:g} K is below {name.lower()}'s lowest tabulated temperature "
                         f"({T_min:g} K, its triple point or the equation of state's limit); raise [liquid] T0")
    T_sat = saturation_temperature(name, p)
    if T_sat is not None and T >= T_sat:
        raise FluidError(f"[liquid] T0 = {T:g} K is at or above {name.lower()}'s boiling point at [gas] pressure = "
                         f"{p:g} Pa ({T_sat:.2f} K): the drop would be vapour; lower [liquid] T0 or raise the pressure")
    if T >= T_c:
        raise FluidError(f"[liquid] T0 = {T:g} K is above {name.lower()}'s critical temperature ({T_c:.2f} K); "
                         "lower [liquid] T0")
    where = _where(name, T, p)
    T_b = saturation_temperature(name, P_ATM)
    return {
        "rho": (props("D", name, "T", T, "P", p), where),
        "mu": _transport("mu", name, T, p, "liquid", True),
        "k": _transport("k", name, T, p, "liquid", True),
        "cp": (props("C", name, "T", T, "P", p), where),
        "sigma": (props("I", name, "T", T, "Q", 0), f"{library_version()}, {name} saturated at {T:g} K"),
        "latent_heat": (latent_heat(name, T), f"{library_version()}, {name} saturated at {T:g} K"),
        "molar_mass": (molar_mass(name), library_version()),
        "boiling_point": (T_b, f"{library_version()}, {name} saturated at {P_ATM:g} Pa"),
    }


def gas(name: str, T: float, p: float) -> dict[str, tuple[float, str]]:
    """The [gas] keys of the carrier gas ``name`` at T (its T0) and p (the vapour's share of
    the mixture is not in them: the case's Y0 is the vapour's)."""
    T_sat = saturation_temperature(name, p)
    if T_sat is not None and T <= T_sat:
        raise FluidError(f"[gas] T0 = {T:g} K is at or below {name.lower()}'s boiling point at pressure = {p:g} Pa "
                         f"({T_sat:.2f} K): the carrier would condense; raise [gas] T0 or choose another gas")
    where = _where(name, T, p)
    return {
        "rho": (props("D", name, "T", T, "P", p), where),
        "mu": _transport("mu", name, T, p, "gas", False),
        "k": _transport("k", name, T, p, "gas", False),
        "cp": (props("C", name, "T", T, "P", p), where),
        "molar_mass": (molar_mass(name), library_version()),
    }


def saturation_curve(name: str, n: int = 1024) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """T, p_sat(T) and h_v(T) on n points of a uniform grid of 1/T from the fluid's lowest
    temperature to 1 K below its critical point."""
    T_c, _ = critical_point(name)
    T = 1.0 / np.linspace(1.0 / props("Tmin", name), 1.0 / (T_c - 1.0), n)
    p = np.array([vapour_pressure(name, t) for t in T])
    h = np.array([latent_heat(name, t) for t in T])
    return T, p, h
