"""The defaults of the solvers' physical constants.

``sloshing`` stands on its own (it imports neither ``ship`` nor ``coupling``), so it holds its own
defaults; ``tests/test_layers.py`` checks that they equal ``ship.constants``. Every solver takes
them as arguments (``g=``, ``density=``).
"""

DENSITY = 1025.0    # kg/m^3, sea water
GRAVITY = 9.81      # m/s^2
