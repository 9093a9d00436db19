"""Lateral (flexural) rotor dynamics: the groundwork of issue 14.

:mod:`torsion.rotor.parts` holds the model parts (``[[disk]]``, ``[[beam]]``,
``[[bearing]]``), :mod:`torsion.rotor.assembly` the Timoshenko finite-element matrices
and :mod:`torsion.rotor.modes` the lateral modes with forward/backward whirl.
:mod:`torsion.rotor.coupled` (model), :mod:`torsion.rotor.coupled_forces`,
:mod:`torsion.rotor.coupled_sim` (``simulate_coupled``) and
:mod:`torsion.rotor.coupled_result` are the coupled flexural-torsional transients of
seed 004 (docs/rotor.md, "Coupled transients").
"""
