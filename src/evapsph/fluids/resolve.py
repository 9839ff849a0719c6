"""Fill a case's [liquid] and [gas] properties from their fluids' names, and say where
each number came from.

A typed key always wins. The liquid's properties are those of the pure liquid at its T0
and the gas pressure, its surface tension and latent heat those of the saturated liquid at
T0, its ``boiling_point`` the normal one (at 101325 Pa, the Clausius-Clapeyron reference).
The gas's are the pure carrier's at its T0 and pressure. The diffusivity D, when both
fluids are named and D is not typed, is Fuller's at the gas's T0 and pressure.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from evapsph.fluids import library

TYPED, DEFAULT = "typed", "default"


@dataclass
class Resolved:
    """What resolution added: the filled case, each property's source, and the liquid's
    saturation curve (T, p_sat, h_v) where its law is the library's (h_v None where the
    case types its latent heat)."""
    data: dict
    sources: dict[tuple[str, str], str] = field(default_factory=dict)
    curve: tuple | None = None


def _number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def resolve(data: dict, defaults: dict[str, dict]) -> Resolved:
    """``data`` (a case as read from TOML) with the named fluids' properties filled in.

    ``defaults`` gives the schema's defaults of the state keys the library needs
    (``{"liquid": {"T0": ...}, "gas": {"T0": ..., "pressure": ...}}``); a malformed entry is
    left for the schema to report."""
    out = dict(data)
    liq = dict(data.get("liquid", {})) if isinstance(data.get("liquid", {}), dict) else None
    gas = dict(data.get("gas", {})) if isinstance(data.get("gas", {}), dict) else None
    if liq is None or gas is None:
        return Resolved(out)
    sources: dict[tuple[str, str], str] = {}
    for section, raw in (("liquid", liq), ("gas", gas)):
        for key in raw:
            sources[(section, key)] = TYPED

    def state(section, raw, key):
        value = raw.get(key, defaults[section][key])
        return float(value) if _number(value) and value > 0 else None

    p = state("gas", gas, "pressure")
    names = {}
    for section, raw in (("liquid", liq), ("gas", gas)):
        name = raw.get("fluid")
        if name is None:
            continue
        if not isinstance(name, str):
            return Resolved(out)  # the schema reports the type
        names[section] = library.canonical_name(name, f"[{section}] fluid")
        T = state(section, raw, "T0")
        if T is None or p is None:
            return Resolved(out)  # the schema reports the bad state
        props = library.liquid(names[section], T, p) if section == "liquid" else library.gas(names[section], T, p)
        for key, (value, where) in props.items():
            if key not in raw:
                raw[key] = value
                sources[(section, key)] = where
    if "liquid" in names and "gas" in names and "D" not in gas:
        T = state("gas", gas, "T0")
        try:
            gas["D"] = library.pair_diffusivity(names["liquid"], names["gas"], T, p, liq["molar_mass"],
                                                gas["molar_mass"])
        except ValueError as err:
            raise library.FluidError(f"[gas] D: {err}; type [gas] D") from None
        sources[("gas", "D")] = (f"Fuller, Schettler & Giddings (1966), {names['liquid']} in {names['gas']} "
                                 f"at {T:g} K, {p:g} Pa")
    curve = None
    if liq.get("saturation") == "library" and "liquid" in names:
        T, p_sat, h_v = library.saturation_curve(names["liquid"])
        typed = sources.get(("liquid", "latent_heat")) == TYPED  # a typed latent heat stays the energy equation's
        curve = (T, p_sat, None if typed else h_v)
        sources[("liquid", "saturation")] = (f"{library.library_version()}, {names['liquid']} saturation curve"
                                             + ("" if typed else " and h_v(T)"))
    if names:
        out["liquid"], out["gas"] = liq, gas
    return Resolved(out, sources, curve)
