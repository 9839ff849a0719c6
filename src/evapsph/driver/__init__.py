"""The run driver: one case run to its end (:mod:`evapsph.driver.runner`), with its run
directory and lock, progress, history and frames, checkpoints and resume, the stop on an
instability or an unforeseen error (status "failed", what was written kept), and the
figures at the end. ``evapsph run`` and :func:`evapsph.run` are this; the studies and the
paper run their cases through it.

Imports: everything below it (config, physics, theory, analysis, engine, io); never
:mod:`evapsph.studies`, :mod:`evapsph.verification` or the CLI.
"""
