"""The open far field: the Dirichlet far field as an ambient reservoir the gas can flow
into and out of (``[domain] far_field_open``, the default with ``far_field_radius``; not
in the paper, whose box is closed; docs/model.md "The open far field").

Why. The particle model keeps each gas particle's air (:mod:`evapsph.physics.mass_transfer`):
vapour that arrives adds to a particle's mass, so the gas that holds the drop's vapour
cloud takes up more room than the air it started as. In the continuum (the 1D reference,
:mod:`evapsph.analysis.transient_drop`) that air leaves through R_inf while the cloud builds
and comes back while it shrinks. A closed far field keeps it in: around a drop with
Y_s = 0.667 in a gas ten times lighter than its liquid (D = 2e-3 m^2/s, R_inf = 4 R) the
cloud took a fifth more mass than the gas held, and the gas stood +10 % over its reference
density at the far field and +45 % next to the drop, where the run stopped. What the open
far field does, each step:

* **exchange** (in the transport pass): a gas particle i next to a far-field wall particle
  w exchanges mass with it at

      mdot_{i<-w} = (h c_g / K) V_i V_w F_iw (rho_i - rho_ref,g),

  F_iw < 0 the Laplacian's pair factor: a gas over its reference density gives mass to
  the reservoir, one under it takes mass from it. Summed over the walls of the first gas
  row, V_w F ~ -1/h^2, so an over-density relaxes in about an acoustic time h / c_g: what
  the far field's ambient pressure p_r would do to an open boundary. 1/K undoes the
  evaporation clock's factor, since this is flow, not transport. The mass carries the
  composition (and the velocity) of the particle it leaves: the gas's Y out, the
  reservoir's Y0 in; the walls tally it, so mass, vapour and momentum budgets hold;
* **outlet**: a gas particle whose centre has gone more than half a spacing past the
  far field's radius has left: it is removed, and its mass, vapour, energy and momentum
  are tallied as the walls' (:func:`leaving`);
* **refinement**: a gas particle the exchange made heavy (over ``ring_split_above``) splits,
  one it made light (under ``ring_merge_below``) merges, in planar runs as in axisymmetric
  ones (:mod:`evapsph.physics.ring_refinement`, with the planar areal mass m / (rho_ref dx^2)).

Measured on that drop (R/dx = 10): the gas's largest density deviation is 25 % during the
start-up (6 us), below 10 % from 12 us and below 3 % from 60 us to d^2/d0^2 = 0.055.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from evapsph.physics.phases import GAS


@njit(cache=True, inline="always")
def exchange_pair(coeff, V_gas, V_wall, F, rho_gas, rho_ref_gas):
    """Mass the gas particle gains from the far-field wall particle per unit time
    (negative: it gives). ``coeff`` = h c_g / K; the product is ordered so that both
    sides of the pair compute the same number."""
    return coeff * (V_gas * V_wall) * F * (rho_gas - rho_ref_gas)


def leaving(x: np.ndarray, phase: np.ndarray, centre: tuple[float, float], radius: float, dx: float) -> np.ndarray:
    """The gas particles that have left through the far field: farther than radius + dx/2
    from the drop's centre."""
    far = np.hypot(x[:, 0] - centre[0], x[:, 1] - centre[1]) > radius + 0.5 * dx
    return far & (phase == GAS)
