"""The box geometry of the flooded compartments: ``ship.boxes`` (exact hydrostatics of the water
in a box under heel and trim), under the name the flooding code and its users know."""
from ship.boxes import box_level, box_water, earth_height

__all__ = ["box_level", "box_water", "earth_height"]
