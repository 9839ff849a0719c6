"""Input and output of runs: the run directory (history, HDF5 frames, ParaView series,
checkpoints, status, timing; :mod:`evapsph.io.output`) and the figures (:mod:`evapsph.io.plotting`). The case
schema itself is :mod:`evapsph.config`.

Imports: :mod:`evapsph.config`, :mod:`evapsph.physics`, :mod:`evapsph.analysis`; never the
engine or the studies.
"""
