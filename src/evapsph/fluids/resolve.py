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

import numpy as np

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
    tables: dict | None = None


def _number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _same(typed, value) -> bool:
    """A typed number that is exactly the library's value at the case's state counts as the
    library's: a resolved config.toml read back (a run's, for --resume and `evapsph reference
    DIR`) or show-config's output keeps the library's temperature dependence, where a typed
    property would stay constant."""
    return _number(typed) and _number(value) and float(typed) == float(value)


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
            if key not in raw or _same(raw[key], value):
                raw[key] = value
                sources[(section, key)] = where
    if "liquid" in names and "gas" in names:
        T = state("gas", gas, "T0")
        try:
            D = library.pair_diffusivity(names["liquid"], names["gas"], T, p, liq["molar_mass"], gas["molar_mass"])
        except ValueError as err:
            if "D" not in gas:
                raise library.FluidError(f"[gas] D: {err}; type [gas] D") from None
            D = None
        if "D" not in gas or _same(gas["D"], D):
            gas["D"] = D
            sources[("gas", "D")] = (f"Fuller, Schettler & Giddings (1966), {names['liquid']} in {names['gas']} "
                                     f"at {T:g} K, {p:g} Pa")
    curve = None
    if liq.get("saturation") == "library" and "liquid" in names:
        T, p_sat, h_v = library.saturation_curve(names["liquid"])
        typed = sources.get(("liquid", "latent_heat")) == TYPED  # a typed latent heat stays the energy equation's
        curve = (T, p_sat, None if typed else h_v)
        sources[("liquid", "saturation")] = (f"{library.library_version()}, {names['liquid']} saturation curve"
                                             + ("" if typed else " and h_v(T)"))
    tables = None
    evap = data.get("evaporation", {})
    if isinstance(evap, dict) and evap.get("enabled") is True and evap.get("variable_properties") is True:
        if set(names) != {"liquid", "gas"}:
            raise library.FluidError("[evaporation] variable_properties needs both fluids by name: set [liquid] fluid "
                                     "and [gas] fluid (or variable_properties = false)")
        tables = property_tables(names, liq, gas, state("liquid", liq, "T0"), state("gas", gas, "T0"), p, sources,
                                 mixture=evap.get("gas_mixture", True) is not False)
    if names:
        out["liquid"], out["gas"] = liq, gas
    return Resolved(out, sources, curve, tables)


#: points of the temperature grid of the variable properties, and its margin beyond the
#: case's two temperatures [K]
GRID_POINTS = 64
GRID_MARGIN = 20.0


def property_tables(names, liq, gas, T_l, T_g, p, sources, mixture: bool = True) -> dict:
    """k, mu and c_p of the liquid and of the gas, the gas's D and the liquid's sigma on a uniform temperature grid
    from GRID_MARGIN below the colder of the two T0 to GRID_MARGIN above the hotter: the
    liquid's from the library up to 0.5 K below its boiling point at p (held beyond), the
    carrier's from the library, D from Fuller's correlation at (T, p). A typed k, mu, c_p, D or
    sigma is constant on the grid (a typed nonzero sigma_T: sigma is its linear law, the solver's).
    The vapour's k and mu as a gas (``k_vapour``, ``mu_vapour``), for the gas's mixture
    rules, where ``mixture``, the library has them and the gas's k and mu are not typed. Their
    sources say so."""
    lo = max(min(T_l, T_g) - GRID_MARGIN, library.props("Tmin", names["liquid"]))
    hi = max(T_l, T_g) + GRID_MARGIN
    T = np.linspace(lo, hi, GRID_POINTS)
    T_sat = library.saturation_temperature(names["liquid"], p)
    T_liq = np.minimum(T, T_sat - 0.5) if T_sat is not None else T

    def column(section, raw, key, values):
        if sources.get((section, key)) == TYPED:
            return np.full(T.size, float(raw[key]))
        sources[(section, key)] += f"; as {key}(T) from {lo:g} to {hi:g} K"
        return np.asarray(values, dtype=np.float64)

    k_l = column("liquid", liq, "k", [library.transport("k", names["liquid"], t, p, "liquid", True) for t in T_liq])
    k_g = column("gas", gas, "k", [library.transport("k", names["gas"], t, p, "gas", False) for t in T])
    D = column("gas", gas, "D", [library.pair_diffusivity(names["liquid"], names["gas"], t, p, liq["molar_mass"],
                                                          gas["molar_mass"]) for t in T])
    mu_l = column("liquid", liq, "mu", [library.transport("mu", names["liquid"], t, p, "liquid", True) for t in T_liq])
    mu_g = column("gas", gas, "mu", [library.transport("mu", names["gas"], t, p, "gas", False) for t in T])
    cp_l = column("liquid", liq, "cp", [library.props("C", names["liquid"], "T", t, "P", p) for t in T_liq])
    cp_g = column("gas", gas, "cp", [library.props("C", names["gas"], "T", t, "P", p) for t in T])
    tables = {"T": T, "k_liquid": k_l, "k_gas": k_g, "D": D, "mu_liquid": mu_l, "mu_gas": mu_g, "cp_liquid": cp_l,
              "cp_gas": cp_g}
    # the vapour's k and mu as a gas, for the mixture rules (physics/properties.py), where the
    # library has both over the grid and the gas's are not typed
    typed = [key for key in ("k", "mu") if sources.get(("gas", key)) == TYPED]
    vap = {key: [library.vapour_transport(key, names["liquid"], t, p) for t in T] for key in ("k", "mu")} \
        if mixture and not typed else {}
    if vap and all(v is not None for col in vap.values() for v in col):
        tables["k_vapour"], tables["mu_vapour"] = (np.asarray(vap[k], dtype=np.float64) for k in ("k", "mu"))
        sources[("gas", "k")] += f"; mixed with {names['liquid']} vapour at its mole fraction (Wassiljewa, Mason & Saxena)"
        sources[("gas", "mu")] += f"; mixed with {names['liquid']} vapour at its mole fraction (Wilke)"
    # sigma(T) of the saturated liquid; a typed nonzero sigma_T's linear law is the solver's
    # instead (0, the default, written out by a resolved config: the library's sigma(T))
    sigma_T = liq.get("sigma_T", 0.0)
    linear = sources.get(("liquid", "sigma_T")) == TYPED and _number(sigma_T) and float(sigma_T) != 0.0
    sigma = (np.full(T.size, float(liq["sigma"])) if linear else
             column("liquid", liq, "sigma", [library.props("I", names["liquid"], "T", t, "Q", 0) for t in T_liq]))
    tables["sigma"] = sigma
    return tables
