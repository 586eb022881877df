"""ship: hull hydrostatics, waves and the equations of ship motion.

Knows nothing about water inside the ship: the coupling hands it a force and moment each step.
So far: ``PrismaticHull`` (exact large-angle hydrostatics of a constant section) and
``analyse_decay`` (period and half-cycle decrement fit of a roll decay), and the 1-DOF roll
equation (``RollModel``, ``GZCurve``, ``simulate_roll``, fixed-step RK4), and steady-state
harmonic fits for RAOs (``harmonic_response``).
"""
from .decay import DecayAnalysis, DecayError, analyse_decay
from .hull import HullError, PrismaticHull
from .response import HarmonicFit, harmonic_response
from .roll import GZCurve, RollHistory, RollModel, simulate_roll

__all__ = ["DecayAnalysis", "DecayError", "GZCurve", "HarmonicFit", "HullError", "PrismaticHull",
           "RollHistory", "RollModel", "analyse_decay", "harmonic_response", "simulate_roll"]
