"""Energy, paper eq. (5), docs/model.md section 5 (Cleary's conduction form):

    dT_i/dt = (1/c_p,i) sum_j m_j/(rho_i rho_j) k~_ij (T_i - T_j) F_ij + latent_i
    k~_ij   = 4 k_i k_j / (k_i + k_j)        (harmonic: essential at the interface)
    latent_i = h_v mdot_i / (m_i c_p,l)      (liquid particles only; mdot_i < 0: cooling)

m_i c_p,i times the conduction term is antisymmetric in (i, j), so conduction
conserves sum m c_p T pair by pair; the walls (Dirichlet T) take the rest, tallied.
Optional (``evaporation.vapour_enthalpy``): a gas particle receiving vapour mass at
rate mdot from a liquid neighbour also gets dT_g/dt += (mdot/m_g)(T_l - T_g).
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def conduction_pair(m_j, rho_i, rho_j, k_t, T_i, T_j, F):
    """Contribution of j to c_p,i dT_i/dt; ``k_t`` = 4 k_i k_j/(k_i + k_j)."""
    return m_j / (rho_i * rho_j) * k_t * (T_i - T_j) * F


@njit(cache=True, inline="always")
def latent_rate(h_v, mdot_i, m_i, cp_i):
    """Latent-heat sink of a liquid particle losing mass at rate -mdot_i."""
    return h_v * mdot_i / (m_i * cp_i)


def conductivity_table(k):
    """4 k_a k_b/(k_a + k_b) for every pair of phases (twice the harmonic mean)."""
    import numpy as np

    n = len(k)
    return np.array([[4.0 * k[a] * k[b] / (k[a] + k[b]) if k[a] + k[b] > 0 else 0.0 for b in range(n)]
                     for a in range(n)])
