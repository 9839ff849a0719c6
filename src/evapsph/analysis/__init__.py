"""Measuring and predicting: the history columns and shape measures of a particle state
(:mod:`evapsph.analysis.diagnostics`), the analytic reference solutions (:mod:`evapsph.analysis.theory`: Laplace,
Rayleigh and Lamb, the 2D quasi-steady drop and the 3D D^2 law, the wet bulb, Stefan's
tube, contact and diffusion problems) and the lattice's elasticity (:mod:`evapsph.analysis.lattice`).

Imports: NumPy, SciPy and :mod:`evapsph.physics`; never the engine (diagnostics read a
:class:`~evapsph.engine.solver.Simulation` by its attributes).
"""
