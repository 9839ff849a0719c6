"""The numerical sound speeds: given, or chosen from the case's flow speeds (``"auto"``).

A weakly-compressible model must keep its Mach numbers small: the density error goes as
Ma^2. ``numerics.sound_speed_liquid = "auto"`` and ``sound_speed_gas = "auto"`` (the
defaults) take the speeds a case's physical properties set, at the start:

* the capillary speed u_c = sqrt(sigma / (rho_l R)) of the smallest drop (R its
  equivalent radius), in both phases;
* the drops' initial speed, |velocity| + the mode's amplitude, in both phases;
* the Stefan outflow at the surface, K u_s, in the gas (:func:`evapsph.theory.outflow.stefan_outflow`; K the
  evaporation clock), which a drop near boiling or in a fast-diffusing gas makes the
  largest speed of the run; for a drop colder than its wet bulb, at the wet bulb, where
  it heats to;

and give each phase c = 10 u_max (Mach 0.1), rounded up to two significant digits.

The gas also needs rho_g c_g^2 > 2 p_r: in the volume-weighted momentum form the background
pressure acts with a stiffness -2 p_r / rho (:mod:`evapsph.physics.momentum`), so below it
the gas is unstable. The bound is needed, not sufficient, and "auto" keeps the margins that
were measured to hold (docs/model.md, docs/axisymmetric.md): rho_g c_g^2 >= 1.6 x 2 p_r in
planar runs (c_g = 20 m/s in air at p_r = 150 Pa: a mode-2 drop was stable there, marginal
at 15 m/s) and 3.6 x 2 p_r in axisymmetric ones (30 m/s: at 20 m/s the gas rings next to a
sphere's poles went unstable). A case with no speed at all keeps a floor of 1 m/s. What was
chosen and why goes to ``run.log``.

The background pressure is 150 Pa by default, the paper's. ``numerics.p_ref = "auto"``
(an option) takes the largest that bound allows at the gas's sound speed,
p_r = rho_g c_g^2 / (2 x margin): 150 Pa for air at the paper's 20 and 30 m/s. Either way
the liquid's auto speed keeps the same margin over its own bound, rho_l c_l^2 >= margin x
2 p_r. p_r is what keeps the gas on a receding interface. A liquid particle that evaporates keeps its
place and gives up its volume, and only the pressure imbalance of the volume-weighted pair
force, proportional to p_r, pushes the gas into that room (the gas-liquid pair never
attracts: :mod:`evapsph.physics.momentum`). Measured on the strong drop at R/dx = 5 and
60 us (verification.evaporation.STRONG_DROP, reference d^2/d0^2 = 0.458): 0.708 at
p_r = 0 (a gap opened and the evaporation nearly stopped), 0.542 at 150 Pa, 0.512 at
500 Pa, 0.491 at 1000 Pa and 0.467 at 1900 Pa. Part of that is a compensation: the same
p_r compresses the vapour-laden gas next to the drop (8-12 % at R/dx = 10), and its rho D
rises with it (docs/model.md, "Strong evaporation"). And where the Mach rule gives a low c_g,
"auto" gives a low p_r and a long step that is not stable: the 0.3 mm water drop of the user
guide at K = 1 (c_g = 5 m/s, p_r = 9.4 Pa) had a liquid particle 83 % over its density at
0.7 ms, where the default's 150 Pa asks c_g = 20 m/s and runs. So it is not the default. A
number for p_r keeps the gas's auto speed at rho_g c_g^2 >= margin x 2 p_r.

The liquid is also kept five times stiffer than the gas, rho_l c_l^2 >= 5 rho_g c_g^2: a
liquid that the gas's pressure compresses as much as the gas itself does not hold its
surface. Where a drop is dense against its gas the capillary speed gives far more (the
paper's water drop 52 x; the strong-evaporation cells of ratio 10-833 5.8-83 x, planar up to
Y_s = 0.667 and spheres up to 0.35), but where the Stefan outflow sets a fast gas it does
not: the floor raises the planar cells at Y_s = 0.9 and the sphere cells at 0.667 and 0.9
(from 0.39-1.7 x; below c_g, at no cost in the step; at R/dx = 5 the sphere at 0.667, ratio
10, with the filter every step is 0.143 behind its reference against 0.156, and the planar
drop at 0.9 with the strong-evaporation options 0.095 behind at either speed). The 1 MPa
heptane sphere (`examples/heptane-sphere.toml`, rho_l/rho_g = 150, c_g = 27 m/s) got
c_l = 2.9 m/s, 1.7 x, and stopped at 1.0 s, twice, on a liquid particle 55-68 % over its
density. Typed by hand (with the options of docs/model.md, "Strong evaporation"), 5 m/s
(5.2 x) reached d^2/d0^2 = 0.1 twice, 10 m/s (21 x) once of two, and 27 m/s (150 x) stopped at
0.90 and 0.97 s: a stiffer liquid turns the density noise of merging into larger pressure
kicks, so the bound is a floor, not a target. Below c_g it costs no step.

The paper's water drop, for scale: u_c = 0.49 m/s gives c_l = 5.0 m/s (the paper's 5), and
K u_s = 2.0 m/s at K = 100 gives c_g = 20 m/s (the paper's 20). The built-in cases give
their numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from evapsph.theory.outflow import stefan_outflow

#: the largest Mach number "auto" allows
MACH = 0.1
#: a case without any flow speed gets this sound speed [m/s]
FLOOR = 1.0
#: rho_g c_g^2 over 2 p_r that "auto" keeps in the gas, by geometry (measured, see above)
STIFFNESS_MARGIN = {"planar": 1.6, "axisymmetric": 3.6}
#: rho_l c_l^2 over rho_g c_g^2 that "auto" keeps at least (measured, see above)
STIFFER_LIQUID = 5.0


@dataclass(frozen=True)
class SoundSpeeds:
    liquid: float
    gas: float
    why_liquid: str  # "given", or the speed that set it
    why_gas: str
    p_ref: float = 150.0  # the background pressure p_r [Pa]
    why_p_ref: str = "given"

    @property
    def note(self) -> str:
        """The line ``run.log`` gets."""
        def one(name, c, why):
            return f"{name} {c:.3g} m/s ({why})"

        return ("sound speeds: " + one("liquid", self.liquid, self.why_liquid) + ", " + one("gas", self.gas, self.why_gas)
                + f"; background pressure {self.p_ref:.4g} Pa ({self.why_p_ref})")


def _round_up(c: float) -> float:
    """c rounded up to two significant digits."""
    e = math.floor(math.log10(c)) - 1
    return math.ceil(c / 10.0**e - 1e-9) * 10.0**e


def sound_speeds(cfg) -> SoundSpeeds:
    """The liquid's and the gas's sound speed for ``cfg`` (numbers as given; "auto" chosen)."""
    num, liq, gas = cfg.numerics, cfg.liquid, cfg.gas
    speeds = {}
    if cfg.droplets:
        R = min(d.equivalent_radius for d in cfg.droplets)
        if liq.sigma > 0 and num.surface_tension:
            speeds["capillary speed"] = math.sqrt(liq.sigma / (liq.rho * R))
        moving = max(math.hypot(*d.velocity) + (d.amplitude if d.mode else 0.0) for d in cfg.droplets)
        if moving > 0:
            speeds["initial speed"] = moving
    gas_speeds = dict(speeds)
    out = stefan_outflow(cfg)
    if out is not None and out.u_top > 0:
        K = float(cfg.evaporation.acceleration)
        at = " at the wet bulb" if out.u_top > out.u_s else ""
        gas_speeds["Stefan outflow" + at + (f" x K = {K:g}" if K != 1 else "")] = K * out.u_top

    def choose(given, table, least=0.0, least_why=""):
        if given != "auto":
            return float(given), "given"
        name, u = max(table.items(), key=lambda kv: kv[1]) if table else ("", 0.0)
        c, why = (_round_up(u / MACH), f"Mach {MACH:g} at the {name} {u:.3g} m/s") if u > 0 else (
            FLOOR, "no flow speed: the floor")
        if least > c:
            c, why = _round_up(least), least_why
        return c, why

    margin = STIFFNESS_MARGIN[cfg.domain.geometry]
    if num.p_ref == "auto":
        # p_r follows the gas's sound speed: the largest its stiffness bound allows
        c_g, why_g = choose(num.sound_speed_gas, gas_speeds)
        p_ref, why_p = gas.rho * c_g * c_g / (2.0 * margin), f"rho_g c_g^2 / (2 x {margin:g})"
    else:
        p_ref, why_p = float(num.p_ref), "given"
        c_g, why_g = choose(num.sound_speed_gas, gas_speeds, math.sqrt(margin * 2.0 * p_ref / gas.rho),
                            f"rho_g c_g^2 >= {margin:g} x 2 p_r = {margin * 2 * p_ref:g} Pa")
    # the liquid keeps the same margin over its own bound rho_l c_l^2 > 2 p_r, and is
    # STIFFER_LIQUID times stiffer than the gas
    least = [(math.sqrt(margin * 2.0 * p_ref / liq.rho), f"rho_l c_l^2 >= {margin:g} x 2 p_r = {margin * 2 * p_ref:.4g} Pa"),
             (math.sqrt(STIFFER_LIQUID * gas.rho / liq.rho) * c_g,
              f"rho_l c_l^2 >= {STIFFER_LIQUID:g} rho_g c_g^2 = {STIFFER_LIQUID * gas.rho * c_g * c_g:.4g} Pa")]
    c_l, why_l = choose(num.sound_speed_liquid, speeds, *max(least))
    return SoundSpeeds(c_l, c_g, why_l, why_g, p_ref, why_p)


def background_pressure(cfg) -> float:
    """The background pressure p_r of eq. 8 [Pa]: as given, or "auto" resolved (:func:`sound_speeds`)."""
    p = cfg.numerics.p_ref
    return float(p) if p != "auto" else sound_speeds(cfg).p_ref
