"""evapsph: 2D weakly-compressible multiphase SPH for evaporating droplets.

Python API::

    import evapsph
    data = evapsph.run("square-droplet", "runs/square", overrides=["run.end_time=1e-3"])
    data = evapsph.load("runs/square")      # the same data from disk
    data.history["equivalent_radius"]        # history.csv columns as arrays
    frame = data.frame(-1)                   # last frame: x, v, rho, p, m, phase, T, Y, M

Lower level: :class:`evapsph.Simulation` steps a configured particle system directly;
:mod:`evapsph.analysis.diagnostics` measures a frame; :mod:`evapsph.theory.solutions` holds the
reference solutions; :func:`evapsph.reference` the 1D transient drop of a case; :func:`evapsph.studies.sweep` runs studies.

The packages, each importing only those above it in this list:

* :mod:`evapsph.config`       the case schema (TOML <-> validated models);
* :mod:`evapsph.physics`      one module per equation of the paper;
* :mod:`evapsph.theory`       analytic references and the estimates a case starts from;
* :mod:`evapsph.analysis`     diagnostics and the 1D transient reference;
* :mod:`evapsph.engine`       state, neighbours, fused passes, time step, solver;
* :mod:`evapsph.io`           run directories and figures;
* :mod:`evapsph.driver`       one run to its end: progress, checkpoints, resume, the stops;
* :mod:`evapsph.studies`      sweeps, the clock study, the 1D reference, the paper;
* :mod:`evapsph.verification` the checks against analytic solutions and their report;
* :mod:`evapsph.cli`          the ``evapsph`` command.
"""
import sys as _sys

from evapsph.config import Config, ConfigError, builtin_cases, load_config, to_toml
from evapsph.io.output import RunData, load
from evapsph.driver.runner import RunFailed, run
from evapsph.physics.saturation import Saturation
from evapsph.engine.solver import Simulation, SimulationUnstable
from evapsph.studies.sweep import sweep
from evapsph.studies.reference import reference
from evapsph.analysis import diagnostics

# ``import evapsph.analysis.diagnostics`` keeps working (the module lives in evapsph.analysis)
_sys.modules.setdefault("evapsph.analysis.diagnostics", diagnostics)

__version__ = "0.1.0"
__all__ = ["Config", "ConfigError", "RunData", "RunFailed", "Saturation", "Simulation", "SimulationUnstable", "builtin_cases",
           "diagnostics", "load", "load_config", "reference", "run", "sweep", "to_toml", "__version__"]
