"""Flooding: water entering a damaged ship through openings, from compartment to compartment.

* ``openings``: opening shapes (rectangular, circular, trapezoidal), the hydraulic flow law;
* ``compartments``: box compartments with a quasi-static free surface, or shallow water across
  the deck (``SweCompartment``, swe1d) or over the whole floor (``DeckCompartment``, swe2d);
* ``graph``: the flooding graph (compartments, openings, the sea), entrapped air, integration;
* ``water``: the flood water on the ship (its loads, advanced with the coupled loop).
"""
from .compartments import BoxCompartment, CompartmentError, DeckCompartment, SweCompartment
from .graph import ATMOSPHERIC_PRESSURE, SEA, FloodingGraph, FloodingStopped, Pose
from .openings import (PLANES, SHAPES, SOLAS_SIDE_ANGLE_DEG, Opening, OpeningError, Shape,
                       hydraulic_flow, wetted_area)
from .water import FloodWater

__all__ = ["ATMOSPHERIC_PRESSURE", "BoxCompartment", "CompartmentError", "DeckCompartment",
           "FloodWater",
           "FloodingGraph", "FloodingStopped", "Opening", "OpeningError", "PLANES", "Pose",
           "SEA", "SHAPES", "SOLAS_SIDE_ANGLE_DEG", "Shape", "SweCompartment", "hydraulic_flow", "wetted_area"]
