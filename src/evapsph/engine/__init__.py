"""The engine that evaluates the physics and integrates it: the particle state
(:mod:`evapsph.engine.state`), the initial particles (:mod:`evapsph.engine.geometry`), the neighbour list
(:mod:`evapsph.engine.neighbours`), the fused gather passes over it (:mod:`evapsph.engine.rates`), the time-step
limits (:mod:`evapsph.engine.timestep`), the evaporation clock (:mod:`evapsph.engine.clock`) and the solver that
orders one step (:mod:`evapsph.engine.solver`).

Imports: :mod:`evapsph.physics`, :mod:`evapsph.analysis`, :mod:`evapsph.config`. The
passes are gather-style Numba loops calling the physics' per-pair functions, so a GPU
backend replaces :mod:`evapsph.engine.rates` and :mod:`evapsph.engine.neighbours` without touching the physics or
the solver's callers.
"""
