import math

import numpy as np

from evapsph import diagnostics as dg
from evapsph.state import GAS, LIQUID


def disc(radius, dx, centre=(0.0, 0.0), square=False):
    n = int(3 * radius / dx)
    i = np.arange(-n, n + 1)
    X, Y = np.meshgrid(i * dx, i * dx)
    x = np.column_stack([X.ravel() + centre[0], Y.ravel() + centre[1]])
    d = x - centre
    inside = (np.abs(d).max(axis=1) < radius) if square else (np.hypot(*d.T) < radius)
    phase = np.where(inside, LIQUID, GAS)
    return x, phase, np.ones(len(x))


def test_roundness_of_a_lattice_disc_and_a_square():
    x, ph, m = disc(15.0, 1.0)
    assert dg.roundness(x, ph, m, 1.0) < 1.08
    x, ph, m = disc(10.0, 1.0, square=True)
    assert abs(dg.roundness(x, ph, m, 1.0) - math.sqrt(2)) < 0.1


def test_gas_penetration_detects_a_gas_particle_inside():
    x, ph, m = disc(15.0, 1.0)
    assert dg.gas_penetration(x, ph, m, 1.0) == 0.0
    centre = np.argmin(np.hypot(*x.T))
    ph[centre] = GAS
    assert dg.gas_penetration(x, ph, m, 1.0) > 14


def test_pressure_jump_and_second_moment():
    x, ph, m = disc(15.0, 1.0)
    p = np.where(ph == LIQUID, 392.7, 150.0)
    assert abs(dg.pressure_jump(x, ph, p, (0, 0), 15.0, 3.0) - 242.7) < 1e-9
    assert abs(dg.second_moment_difference(x, ph, m)) < 1e-9
    x[:, 0] *= 1.1
    assert dg.second_moment_difference(x, ph, m) > 0
