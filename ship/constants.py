"""Physical constants the ship, the coupling and the runs share: one definition each.

Every function that uses one still takes it as an argument (``rho=``, ``g=``); these are only the
defaults, so a case with fresh water or another gravity passes its own value.
"""

RHO_SEA = 1025.0    # kg/m^3, sea water (the density de Kat's tests and the Ro-Ro seed assume)
GRAVITY = 9.81      # m/s^2
