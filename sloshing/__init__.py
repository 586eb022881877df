"""sloshing: shallow water in a moving tank, solved with Glimm's random-choice method.

Public interface (README, using the solver): ``van_der_corput``, ``TankMotion``, ``Glimm1D``, the
2-D deck solver ``Glimm2D`` with ``DeckMotion`` and ``DeckLoads``, and the exact Riemann solver in
``sloshing.riemann``; the first-mode sloshing periods of a rectangular tank in ``sloshing.periods``.
"""
from .glimm1d import Glimm1D, SloshingError, SloshingHistory
from .glimm2d import DeckLoads, Glimm2D
from .motion import DeckMotion, ForcingTerms, HarmonicRoll, TankMotion
from .periods import linear_first_mode_period, swe_first_mode_period
from .sequence import van_der_corput

__all__ = ["Glimm1D", "Glimm2D", "DeckLoads", "DeckMotion", "SloshingError", "SloshingHistory",
           "ForcingTerms", "HarmonicRoll", "TankMotion", "linear_first_mode_period",
           "swe_first_mode_period", "van_der_corput"]
