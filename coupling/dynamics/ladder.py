"""The fluid-model ladder by name: ``make_fluid(model, tank)`` builds any rung (``FLUID_MODELS``),
from the frozen weight to the 2-D shallow-water deck. Above both modules that define the rungs
(``fluids`` and ``multimodal``, which builds on ``fluids``), so neither imports the other back.
"""
from ship.constants import GRAVITY
from coupling.dynamics.fluids import (DeckWater, FrozenWater, OscillatorWater, QuasiStaticWater,
                                      SweWater)
from coupling.dynamics.models import FLUID_MODELS
from coupling.dynamics.multimodal import MultimodalWater


def make_fluid(model, tank, g=GRAVITY, **options):
    """The fluid model named ``model`` (one of FLUID_MODELS) for ``tank``."""
    classes = {"frozen": FrozenWater, "quasi-static": QuasiStaticWater,
               "oscillator": OscillatorWater, "multimodal": MultimodalWater,
               "swe1d": SweWater, "swe2d": DeckWater}
    if model not in classes:
        raise ValueError(f"fluid model {model!r}: must be one of {', '.join(FLUID_MODELS)}")
    return classes[model](tank, g, **options)
