"""Phase ids of the particles: ``GAS = 0``, ``LIQUID = 1``, ``BOUNDARY = 2`` (fixed wall
particles, docs/model.md section 8). Every per-phase table is indexed by them."""

GAS = 0
LIQUID = 1
BOUNDARY = 2
PHASE_NAMES = {GAS: "gas", LIQUID: "liquid", BOUNDARY: "boundary"}
