"""The engine that evaluates the physics and integrates it: the particle state
(:mod:`evapsph.engine.state`), the initial particles (:mod:`evapsph.engine.geometry`), the neighbour list
(:mod:`evapsph.engine.neighbours`), the named records the particle loops take (:mod:`evapsph.engine.records`),
the fused gather passes (:mod:`evapsph.engine.rates`), the time-step limits (:mod:`evapsph.engine.timestep`),
the evaporation clock (:mod:`evapsph.engine.clock`), and the solver that orders one step
(:mod:`evapsph.engine.solver`) with its parts: the flow's kick and drift (:mod:`evapsph.engine.integrate`),
the heat and mass transfer and its stepping (:mod:`evapsph.engine.transport`, :mod:`evapsph.engine.supersteps`),
particle topology (:mod:`evapsph.engine.topology`), checkpoints (:mod:`evapsph.engine.restart`) and audits
(:mod:`evapsph.engine.audit`).

Imports: :mod:`evapsph.physics`, :mod:`evapsph.theory`, :mod:`evapsph.config`. The
passes are gather-style Numba loops calling the physics' per-pair functions, so a GPU
backend replaces :mod:`evapsph.engine.rates` and :mod:`evapsph.engine.neighbours` without touching the physics or
the solver's callers.
"""
