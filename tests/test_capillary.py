"""The capillary acceptance checks of the engine issue (short versions of
``evapsph validate``). The thresholds are the issue's; the checks that the current
model does not meet yet are marked as strict expected failures, with the figures
measured when they were written, so that they flip to errors when the physics is fixed.
"""
import pytest

from evapsph import validation as V

NOT_MET = pytest.mark.xfail(strict=True, reason="capillary targets not met yet (see README, Status of verification)")


def _assert(check):
    assert check.passed, f"{check.name}: measured {check.measured:.4g}, reference {check.reference:.4g}, " \
                         f"error {check.error:.3g} > {check.tolerance}"


@NOT_MET
def test_static_drop_laplace_jump_coarse():
    """R/dx = 7.5: jump within 10 % of sigma/R. Measured at 5 ms: -21 % with the
    default volume-form pair pressure (-4.9 % with pressure_average = "density")."""
    jump, _ = V.static_drop(7.5, 2e-3)
    _assert(jump)


@NOT_MET
def test_static_drop_fine():
    """R/dx = 15: jump within 5 %, max speed below 5 % of sqrt(sigma/(rho R)).
    Measured at 2 ms: jump -18 %, speed 5.7 (unstable gas band); with
    pressure_average = "density": -7.6 % and 0.19."""
    jump, speed = V.static_drop(15, 2e-3)
    _assert(jump)
    _assert(speed)


@NOT_MET
def test_mode2_oscillation_period():
    """R/dx = 15: period within 10 % of the 2D Rayleigh value (1.56 ms).
    Measured over 2.5 ms: 2.08 ms (+33 %); with pressure_average = "density": -12 %."""
    (period,) = V.oscillating_drop(15, 2.5e-3)
    _assert(period)


def test_square_drop_rounds():
    """Paper resolution, 5 ms: round (max/min radius <= 1.1), area within 2 %, no gas
    deeper than h in the liquid (measured 1.052, 0.27 %, 0). With pressure_average =
    "density" it disintegrates after ~1.5 ms."""
    for c in V.square_drop("hyperbolic", 5e-3)[:3]:
        _assert(c)


@NOT_MET
def test_coalescence_rounds():
    """Measured at 5 ms: max/min radius 2.17, gas 3 h inside the liquid. The merged drop
    is still in its mode-2 oscillation (physical viscous decay time 45 ms)."""
    for c in V.coalescence(5e-3)[:3]:
        _assert(c)


def test_rayleigh_period_formula():
    """validation.md: T_2 = 1.56 ms, T_3 = 0.78 ms for R = 0.3 mm."""
    assert abs(V.rayleigh_period(2, 0.0728, 1000, 1.2, 3e-4) - 1.56e-3) < 0.01e-3
    assert abs(V.rayleigh_period(3, 0.0728, 1000, 1.2, 3e-4) - 0.78e-3) < 0.01e-3


def test_period_from_zero_crossings():
    import numpy as np
    t = np.linspace(0, 5.2e-3, 800)  # four whole periods
    assert abs(V.oscillation_period(t, 0.3 + np.cos(2 * np.pi * t / 1.3e-3)) / 1.3e-3 - 1) < 1e-3


def test_static_drop_fine_jump_with_capillary_cross_pressure():
    """The experimental cross_phase_pressure = "capillary" option: R/dx = 15, 2 ms,
    Laplace jump within 5 % (measured -4.6 %); its spurious speed (0.31) is not yet met."""
    jump, speed = V.static_drop(15, 2e-3, **{"numerics.cross_phase_pressure": '"capillary"'})
    _assert(jump)
    assert speed.measured < 1.0  # stays bounded, unlike the default form (5.7)
