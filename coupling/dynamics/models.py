"""The names of the fluid models, the rungs of the ladder (``coupling.dynamics.ladder``), lowest
first, without the models themselves: standard library only, so that the command line can offer
them (``--fluid MODEL``) without loading numpy, numba or the solvers."""

FLUID_MODELS = ("frozen", "quasi-static", "oscillator", "multimodal", "swe1d", "swe2d")
