"""The binary diffusivity of a vapour in a gas: Fuller, Schettler & Giddings (1966).

    D_AB = 1.43e-7 T^1.75 / (p M_AB^(1/2) (V_A^(1/3) + V_B^(1/3))^2)   [m^2/s]

with T in K, p in bar, M_AB = 2 / (1/M_A + 1/M_B) in g/mol and V the molecules' diffusion
volumes: the sums of the atomic increments, or the tabulated volume of a simple molecule,
of Fuller, Ensley & Giddings (1969) (as Poling, Prausnitz & O'Connell, The Properties of
Gases and Liquids, 5th ed., Table 11-1, gives them). The correlation's error is about 5 %
at low pressure (ibid.); it scales as 1/p, so at high pressure it is the dilute-gas value.
"""
from __future__ import annotations

import math

#: atomic and structural diffusion-volume increments (Fuller, Ensley & Giddings 1969)
ATOMIC = {"C": 15.9, "H": 2.31, "O": 6.11, "N": 4.54, "F": 14.7, "Cl": 21.0, "Br": 21.9, "I": 29.8, "S": 22.9}
AROMATIC_RING = -18.3
#: diffusion volumes of simple molecules, by CoolProp name
MOLECULES = {"Helium": 2.67, "Neon": 5.98, "Argon": 16.2, "Krypton": 24.5, "Xenon": 32.7, "Hydrogen": 6.12,
             "Deuterium": 6.84, "Nitrogen": 18.5, "Oxygen": 16.3, "Air": 19.7, "CarbonMonoxide": 18.0,
             "CarbonDioxide": 26.9, "NitrousOxide": 35.9, "Ammonia": 20.7, "Water": 13.1,
             "SulfurHexafluoride": 71.3, "Chlorine": 38.4, "SulfurDioxide": 41.8}
#: aromatic rings of the CoolProp fluids that have them (the formula does not tell)
RINGS = {"Benzene": 1, "Toluene": 1, "EthylBenzene": 1, "m-Xylene": 1, "o-Xylene": 1, "p-Xylene": 1}


def diffusion_volume(name: str, atoms: dict[str, int]) -> float:
    """The diffusion volume of a molecule: tabulated for a simple one, else the sum of its
    atoms' increments (with the ring correction)."""
    if name in MOLECULES:
        return MOLECULES[name]
    unknown = sorted(set(atoms) - set(ATOMIC))
    if not atoms or unknown:
        raise ValueError(f"Fuller's correlation has no diffusion volume for {name} "
                         f"({'atoms ' + ', '.join(unknown) if unknown else 'no formula'})")
    return sum(ATOMIC[a] * n for a, n in atoms.items()) + AROMATIC_RING * RINGS.get(name, 0)


def fuller(T: float, p: float, M_a: float, M_b: float, V_a: float, V_b: float) -> float:
    """D_AB [m^2/s] at T [K] and p [Pa], molar masses in kg/mol, diffusion volumes as tabulated."""
    M_ab = 2.0 / (1.0 / (1e3 * M_a) + 1.0 / (1e3 * M_b))
    return 1.43e-7 * T ** 1.75 / ((p / 1e5) * math.sqrt(M_ab) * (V_a ** (1 / 3) + V_b ** (1 / 3)) ** 2)
