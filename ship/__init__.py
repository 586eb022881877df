"""ship: hull hydrostatics, waves and the equations of ship motion (issue: ship motion).

Knows nothing about water inside the ship: the coupling hands it a force and moment each step.
"""
