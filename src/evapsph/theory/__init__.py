"""What theory says about a case before it runs: the analytic reference solutions
(:mod:`evapsph.theory.solutions`: Laplace, Rayleigh and Lamb, the 2D quasi-steady drop
and the 3D D^2 law, the wet bulb, Stefan's tube, contact and diffusion problems), and the
estimates the engine sets itself up with: the Stefan outflow and the drop's lifetime
(:mod:`evapsph.theory.outflow`), the automatic sound speeds
(:mod:`evapsph.theory.sound_speeds`), the surface start-up (:mod:`evapsph.theory.start_up`)
and the lattice's kernel sums and elasticity (:mod:`evapsph.theory.lattice`).

Imports: NumPy, SciPy and :mod:`evapsph.physics`. It reads a case (a
:class:`~evapsph.config.Config`) by its attributes, so the engine, the analysis and the
reports can all use it.
"""
