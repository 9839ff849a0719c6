"""Measuring and predicting a run: the history columns and shape measures of a particle
state (:mod:`evapsph.analysis.diagnostics`) and the built-in 1D transient reference of the
same model (:mod:`evapsph.analysis.transient_drop`). The analytic solutions live in
:mod:`evapsph.theory`.

Imports: NumPy, SciPy, :mod:`evapsph.physics` and :mod:`evapsph.theory`; never the engine
(diagnostics read a :class:`~evapsph.engine.solver.Simulation` by its attributes).
"""
