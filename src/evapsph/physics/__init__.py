"""The physical models, one module per equation of the paper (Xiao et al. 2023), each
citing its equation numbers: the per-pair and per-particle functions that the engine's
passes evaluate.

============================  ===============================================  ==========
module                        what it computes                                 paper
============================  ===============================================  ==========
:mod:`evapsph.physics.kernels`               hyperbolic, cubic and quintic kernels            eq. 2
:mod:`evapsph.physics.continuity`            density rate with the mass source                eq. 3
:mod:`evapsph.physics.momentum`              pressure and viscous pair force                  eq. 4
:mod:`evapsph.physics.energy`                conduction and the latent-heat sink              eq. 5
:mod:`evapsph.physics.mass_transfer`         gas-liquid and gas-gas vapour transfer           eqs. 6, 9-12
:mod:`evapsph.physics.saturation`            Clausius-Clapeyron Y_s(T)                        eq. 7
:mod:`evapsph.physics.equation_of_state`     Tait-type pressure                               eq. 8
:mod:`evapsph.physics.surface_tension`       colour, normals, curvature, CSF force            eqs. 13-16
:mod:`evapsph.physics.artificial_stress`     Monaghan's artificial stress                     eqs. 17-19
:mod:`evapsph.physics.shepard`               same-phase Shepard filter                        eq. 20
:mod:`evapsph.physics.xsph`                  XSPH velocity correction                         eq. 21
:mod:`evapsph.physics.merge_split`           particle merging and splitting                   section 3.2
:mod:`evapsph.physics.gradient_correction`   Bonet-Lok kernel gradient correction (option)    -
:mod:`evapsph.physics.wall_pressure`         the walls' pressure: p_r or the fluid's (option) eq. 4
:mod:`evapsph.physics.axisymmetric`          hoop terms and the axis of the (r, z) mode       -
:mod:`evapsph.physics.ring_refinement`       splitting and merging rings (r, z mode)          -
:mod:`evapsph.physics.far_field`             the matched far field's outer solution (option)  -
:mod:`evapsph.physics.properties`            k(T) and D(T) per particle (option)              -
:mod:`.phases`                the phase ids (gas, liquid, boundary)            -
============================  ===============================================  ==========

Imports: NumPy, Numba and this package only. A new model is a new module here, plus
the line of the engine's pass (:mod:`evapsph.engine.rates`) that calls it.
"""
