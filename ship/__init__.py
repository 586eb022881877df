"""ship: hull hydrostatics, waves and the equations of ship motion.

Knows nothing about water inside the ship: the coupling hands it a force and moment each step.
So far: ``PrismaticHull`` (exact large-angle hydrostatics of a constant section) and
``analyse_decay`` (period and half-cycle decrement fit of a roll decay).
"""
from .decay import DecayAnalysis, DecayError, analyse_decay
from .hull import HullError, PrismaticHull

__all__ = ["DecayAnalysis", "DecayError", "HullError", "PrismaticHull", "analyse_decay"]
