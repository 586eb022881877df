"""ship: hull hydrostatics, waves and the equations of ship motion.

Knows nothing about water inside the ship: the coupling hands it a force and moment each step.
So far: ``PrismaticHull`` (exact large-angle hydrostatics of a constant section).
"""
from .hull import HullError, PrismaticHull

__all__ = ["HullError", "PrismaticHull"]
