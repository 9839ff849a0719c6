"""Continuity, paper eq. (3), in the volume form of docs/model.md section 2.

    d rho_i/dt = rho_i sum_j V_j u_ij . grad_i W_ij  +  rho_i mdot_i / m_i

The first term is valid across the density jump (each particle's volume follows the
flow); the second is the mass source of interfacial transfer (zero without evaporation).

Which part of a transfer changes the density (``evaporation.phase_change_volume``, not in
the paper). ``"fixed"`` (default, eq. 3 as written): all of it; each particle keeps its
volume through a transfer. An evaporating liquid particle then thins in place and its
room is a void until the pressure closes it: the strong drop's gas stood 1.35-1.5 dx off
the liquid (docs/model.md, "Strong evaporation"). ``"exchanged"``: across a gas-liquid pair
the liquid's volume goes with its mass, dm / rho_l, to the gas particle that takes it
(:func:`density_mass`); the liquid keeps its density and the gas particle's density rises by
dm (1 - rho_g / rho_l) / V_g only, so a gas particle that passes its vapour on outward (eq.
12) thins by the room it took over and is drawn after the receding surface. The pair's
volumes change by -dm / rho_l and +dm / rho_l: the transfer moves volume and creates none.
``"removed"``: the liquid's volume goes with its mass as in "exchanged", and the gas particle
keeps its own, its density rising by dm / V_g as in "fixed": the liquid is never thinned
in place (no drained particle pulls on the liquid), and the gas makes the vapour's room by
its flow. Measured in docs/model.md, "Strong evaporation".
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def density_rate_pair(rho_i, V_j, g, rx, ry, uijx, uijy):
    """Contribution of neighbour j to d rho_i/dt (grad_i W_ij = g r_ij)."""
    return rho_i * V_j * g * (uijx * rx + uijy * ry)


@njit(cache=True, inline="always")
def density_source(rho_i, m_i, mdot_i):
    """Mass-source term rho_i mdot_i / m_i of eq. (3)."""
    return rho_i * mdot_i / m_i


#: ``phase_change_volume`` as the transport pass takes it
VOLUME_MODES = {"fixed": 0, "exchanged": 1, "removed": 2}


@njit(cache=True, inline="always")
def density_mass(dm, gas_side, rho_i, rho_liquid, mode=1):
    """The part of a gas-liquid pair's mass dm (gained by i; negative: lost) that changes
    i's density when the liquid's volume goes with its mass: none on the liquid side; on the
    gas side dm (1 - rho_i / rho_l) with ``mode`` 1 (``"exchanged"``: the gas takes the
    liquid's room), all of dm with ``mode`` 2 (``"removed"``: the gas keeps its volume)."""
    if not gas_side:
        return 0.0
    return dm * (1.0 - rho_i / rho_liquid) if mode == 1 else dm
