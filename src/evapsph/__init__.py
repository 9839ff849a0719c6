"""evapsph: 2D weakly-compressible multiphase SPH for evaporating droplets.

Python API::

    import evapsph
    data = evapsph.run("square-droplet", "runs/square", overrides=["run.end_time=1e-3"])
    data = evapsph.load("runs/square")      # the same data from disk
    data.history["equivalent_radius"]        # history.csv columns as arrays
    frame = data.frame(-1)                   # last frame: x, v, rho, p, m, phase, T, Y, M

Lower level: :class:`evapsph.Simulation` steps a configured particle system directly;
:mod:`evapsph.theory` holds the reference solutions; :func:`evapsph.sweep` runs studies.
"""
from .config import Config, ConfigError, builtin_cases, load_config, to_toml
from .output import RunData, load
from .runner import run
from .saturation import Saturation
from .solver import Simulation, SimulationUnstable
from .sweep import sweep

__version__ = "0.1.0"
__all__ = ["Config", "ConfigError", "RunData", "Saturation", "Simulation", "SimulationUnstable", "builtin_cases",
           "load", "load_config", "run", "sweep", "to_toml", "__version__"]
