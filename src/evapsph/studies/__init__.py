"""Running things: one case with its progress bar, checkpoints and figures
(:mod:`evapsph.studies.runner`), parameter sweeps (:mod:`evapsph.studies.sweep`), the evaporation clock's equivalence
study (:mod:`evapsph.studies.clock_study`) and every experiment of the paper (:mod:`evapsph.studies.paper`).

Imports: everything below it (config, physics, analysis, engine, io); never
:mod:`evapsph.verification` or the CLI.
"""
