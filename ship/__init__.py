"""ship: hull hydrostatics, waves and the equations of ship motion.

Knows nothing about water inside the ship: the coupling hands it a force and moment each step.

* ``PrismaticHull``: exact large-angle hydrostatics of a constant section;
* ``StationHull``, ``read_offsets``, ``builtin_hull``, ``builtin_hulls``, ``hull_parameters``:
  hulls from offsets (sections at stations),
  exact large-angle hydrostatics with free trim and sinkage; ``Hydrostatics``: upright particulars;
* ``GZCurve``, ``RollModel``, ``simulate_roll``: the 1-DOF nonlinear roll equation;
* ``ShipModel``, ``ShipIntegrator``, ``simulate_ship``: sway-heave-roll about G;
* ``Sea``, ``FroudeKrylovExcitation``, ``ExcitationTable``, ``WaveForcing``: beam-sea waves and
  their loads;
* ``analyse_decay``, ``harmonic_response``, ``rao_point``: decay and RAO analysis;
* ``ship.radiation``: 2-D BEM hydrodynamics of a section; ``ship.strip``: a ship model from a
  hull with them; ``ship.dekat``: the intact de Kat (1996) tanker, every assumption stated;
* ``ship.free_trim``: the free-trim GZ curve and slope GM of a G that moves with heel and trim;
  ``ship.boxes``: a box of water clipped by a level plane; ``ship.spaces``: a box cut to the
  part inside a hull; ``ship.constants``: RHO_SEA, GRAVITY.
"""
from .decay import DecayAnalysis, DecayError, analyse_decay
from .dynamics import (ShipHistory, ShipIntegrator, ShipModel, ShipState, SwayMooring,
                       simulate_ship)
from .hull import HullError, Hydrostatics, PrismaticHull
from .catalogue import builtin_hull, builtin_hulls, hull_parameters
from .offsets import StationHull, read_offsets
from .response import HarmonicFit, RAOPoint, harmonic_response, rao_point
from .roll import GZCurve, RollHistory, RollModel, simulate_roll
from .waves import (ExcitationTable, FroudeKrylovExcitation, Sea, WaveError, WaveForcing,
                    froude_krylov_section, jonswap_spectrum, wavenumber)

__all__ = ["DecayAnalysis", "DecayError", "ExcitationTable", "FroudeKrylovExcitation",
           "GZCurve", "HarmonicFit", "HullError", "Hydrostatics", "PrismaticHull", "RAOPoint",
           "RollHistory", "RollModel", "Sea", "ShipHistory", "ShipIntegrator", "ShipModel",
           "ShipState", "SwayMooring", "StationHull", "WaveError", "WaveForcing", "analyse_decay",
           "builtin_hull", "builtin_hulls", "froude_krylov_section", "hull_parameters", "harmonic_response", "jonswap_spectrum",
           "rao_point", "read_offsets", "simulate_roll", "simulate_ship", "wavenumber"]
