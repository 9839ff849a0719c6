"""The moving evaporating sphere's checks, shared by test_axisymmetric and test_far_field."""
import numpy as np

from evapsph import Simulation
from evapsph.analysis.diagnostics import history_row
from evapsph.theory.solutions import rate_sphere


def sphere_rows(cfg, samples: int, every: float) -> list[dict]:
    """History rows of the case every ``every`` seconds, checked for stability at each."""
    sim = Simulation(cfg)
    rows = []
    for k in range(1, samples + 1):
        sim.advance(k * every)
        sim.check()
        rows.append(history_row(sim))
    return rows


def assert_cools_shrinks_and_follows_the_sphere(cfg, rows, first: int, tolerance: float) -> None:
    """The liquid cools and d^2 falls at every sample, and from row ``first`` on the rate is
    the exact quasi-steady sphere's for the far field at its own interface Y within
    ``tolerance``."""
    T = np.array([r["liquid_T_mean"] for r in rows])
    d2 = np.array([r["d2"] for r in rows])
    assert np.all(np.diff(T) < 0) and np.all(np.diff(d2) < 0), (T, d2)
    for r in rows[first:]:
        exact = rate_sphere(r["equivalent_radius"], cfg.domain.far_field_radius, cfg.gas.rho, cfg.gas.D,
                            r["interface_Y_mean"])
        assert abs(r["evaporation_rate"] / exact - 1) < tolerance, (r["t"], r["evaporation_rate"], exact)
