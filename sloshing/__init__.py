"""sloshing: shallow water in a moving tank, solved with Glimm's random-choice method.

Public interface (README, using the solver): ``van_der_corput``, ``TankMotion``, ``Glimm1D`` and the
exact Riemann solver in ``sloshing.riemann``.
"""
from .glimm1d import Glimm1D, SloshingError, SloshingHistory
from .motion import ForcingTerms, HarmonicRoll, TankMotion
from .sequence import van_der_corput

__all__ = ["Glimm1D", "SloshingError", "SloshingHistory", "ForcingTerms", "HarmonicRoll",
           "TankMotion", "van_der_corput"]
