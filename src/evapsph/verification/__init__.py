"""Verification against solutions nobody tuned (docs/theory.md, reference solutions):
:mod:`.checks` (the :class:`~.checks.Check` record and the signal tools),
:mod:`.capillary` (static, oscillating, square and coalescing drops),
:mod:`.evaporation` (contact temperature, diffusion step, Stefan tube, frozen and moving
drops) and :mod:`.report` (``evapsph validate``).

Imports: config, physics, analysis, engine, io; never the studies or the CLI.
"""
