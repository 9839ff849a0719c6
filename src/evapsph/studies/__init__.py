"""Studies of many runs, each run through the driver (:mod:`evapsph.driver`): parameter
sweeps (:mod:`evapsph.studies.sweep`), the evaporation clock's equivalence study
(:mod:`evapsph.studies.clock_study`), the 1D reference of a case (:mod:`evapsph.studies.reference`)
and every experiment of the paper (:mod:`evapsph.studies.paper`).

Imports: everything below it (config, physics, theory, analysis, engine, io, driver); never
:mod:`evapsph.verification` or the CLI.
"""
