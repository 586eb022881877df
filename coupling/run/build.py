"""Where a case becomes a model: the ship (hull, strip theory, radiation memory, its BEM tables kept
between runs), its tanks and their fluid models, the flooding graph and the sea. Every change of
frame, unit and name between the case file and the models happens here, once."""
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ship import Sea
from ship.dekat import assumption_lines
from ship.strip import strip_theory_ship

from ship.constants import GRAVITY, RHO_SEA

from coupling.case import case_hull, opening_shape, own_mass_and_kg, SEA_NAME
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from coupling.flooding import (BoxCompartment, DeckCompartment, FloodingGraph, Opening, SEA,
                               SweCompartment)



@dataclass
class Prepared:
    case: object
    strip: object              # ship.strip.StripShip
    tanks: list                # coupling.dynamics.fluids.Tank

    @property
    def fluid_model(self):
        return self.case.fluid.model


def ship_description(prepared):
    """The ship model's derived numbers and their sources, as text for the archive: what the
    case's ship keys turned into (added mass, damping, inertia, and the assumptions behind
    them for the built-in de Kat tanker)."""
    if prepared.strip is None:
        return (f"ship held fixed upright at rest, the sea at "
                f"{prepared.case.flooding.sea_level_above_keel_m:g} m above the keel (a "
                "flooding rig: no ship dynamics)")
    hull_lines = list(getattr(prepared.strip.model.hull, "assumptions", ()))
    return "\n".join(hull_lines + assumption_lines(prepared.strip, prepared.case.ship.builtin))


def tanks_of(case):
    ship = case.ship
    return [Tank(breadth=t.breadth_m, length=t.length_m, height=t.height_m,
                 floor_z=t.floor_above_keel_m - ship.vcg_m, fill_depth=t.fill_depth_m,
                 center_y=t.center_y_m, density=t.density_kg_m3,
                 name=f"tanks[{i}]" if len(case.tanks) > 1 else "")
            for i, t in enumerate(case.tanks)]


def initial_flood_mass(case):
    """Mass (kg) of the water in the compartments at the start."""
    return RHO_SEA * sum(c.initial_volume_m3 for c in case.compartments)


def _given(value):
    """A case value whose nan means "as the default": None for the flooding layer."""
    return None if math.isnan(value) else float(value)


def flooding_of(case, reference_z, sea=None):
    """The case's flooding graph on the reference point O, ``reference_z`` m above the keel on
    the centre line (G, or the keel itself for a fixed ship)."""
    index = {c.name: k for k, c in enumerate(case.compartments)}
    compartments = []
    for c in case.compartments:
        box = (c.name, c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m,
               c.floor_above_keel_m - reference_z, c.ceiling_above_keel_m - reference_z,
               c.air_pipe, c.initial_volume_m3)
        if c.model == "swe1d":
            compartments.append(SweCompartment(*box, cells=c.cells, jet=c.jet_inflow,
                                               scheme=c.scheme))
        elif c.model == "swe2d":
            compartments.append(DeckCompartment(*box, cells=c.cells, cells_x=c.cells_x,
                                                jet=c.jet_inflow, scheme=c.scheme))
        else:
            compartments.append(BoxCompartment(*box, permeability=c.permeability))
    openings = [Opening(o.name, SEA if o.first == SEA_NAME else index[o.first], index[o.second],
                        opening_shape(o),
                        o.plane, (o.center_x_m, o.center_y_m,
                                  o.center_z_above_keel_m - reference_z),
                        o.discharge_coefficient, opens_at=o.opens_at_s,
                        cd_inflow_dry=_given(o.discharge_coefficient_inflow_dry),
                        cd_outflow_dry=_given(o.discharge_coefficient_outflow_dry))
                for o in case.openings]
    f = case.flooding
    return FloodingGraph(compartments, openings, sea, rho=RHO_SEA, g=GRAVITY,
                         p_atm=f.atmospheric_pressure_pa, substeps=f.substeps)


def trim_stiffness(model):
    """Delta g GM_L (N m/rad) of the ship model at its loaded draft: the hydrostatic restoring
    moment per radian of trim (the prismatic hull trims about its mid-length, x = 0)."""
    upright = model.hull.upright(model.displacement, model.vcg, model.rho)
    return model.displacement * model.g * upright["GML"]


CACHE_VARIABLE = "SLOSHROLL_CACHE_DIR"


def bem_cache_dir(environ=None):
    """The folder where the ship's BEM tables are kept between runs (``ship.strip``): the
    environment's SLOSHROLL_CACHE_DIR, else $XDG_CACHE_HOME/sloshroll, else ~/.cache/sloshroll;
    None (nothing kept) when SLOSHROLL_CACHE_DIR is set but empty."""
    environ = os.environ if environ is None else environ
    if CACHE_VARIABLE in environ:
        return Path(environ[CACHE_VARIABLE]) if environ[CACHE_VARIABLE] else None
    base = environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sloshroll"


def prepare(case):
    """The ship (its own mass, the tank and flood water carried at the loaded draft) and its
    tanks; for a fixed ship (flooding rig) no ship model (``strip`` None)."""
    s = case.ship
    hull = case_hull(case)
    tanks = tanks_of(case)
    if case.ship_fixed:
        return Prepared(case, None, tanks)
    carried = sum(t.mass for t in tanks) + initial_flood_mass(case)
    mass, vcg = own_mass_and_kg(case)
    strip = strip_theory_ship(hull, mass, vcg, s.roll_period_s, s.coefficient_period_s,
                              s.viscous_decrement_per_deg, carried_mass=carried, panels=s.panels,
                              rho=RHO_SEA, g=GRAVITY, radiation=s.radiation,
                              cache_dir=bem_cache_dir())
    return Prepared(case, strip, tanks)


def fluids_for(prepared):
    f = prepared.case.fluid
    options = {"frozen": {}, "quasi-static": {},
               "oscillator": {"damping_ratio": f.oscillator_damping_ratio},
               "multimodal": {"modes": f.modes, "damping_ratio": f.oscillator_damping_ratio},
               "swe1d": {"n_cells": f.cells, "cfl": f.cfl, "sequence_start": f.sequence_start,
                         "manning": f.manning_s_m13,
                         "laminar_viscosity": f.laminar_viscosity_m2_s, "scheme": f.scheme},
               "swe2d": {"n_cells_x": f.cells_x, "n_cells_y": f.cells_y, "cfl": f.cfl,
                         "sequence_start": f.sequence_start, "manning": f.manning_s_m13,
                         "scheme": f.scheme}}
    return [make_fluid(prepared.fluid_model, tank, GRAVITY, **options[prepared.fluid_model])
            for tank in prepared.tanks]


def sea_of(case):
    w = case.waves
    if w.kind == "regular":
        return Sea.regular(w.height_m, w.period_s, math.radians(w.phase_deg))
    if w.kind == "jonswap":
        return Sea.jonswap(w.significant_height_m, peak_period=w.peak_period_s, gamma=w.gamma,
                           seed=w.seed, components=w.components)
    return None


def excitation_periods(sea, points=40):
    """Periods (s) at which to solve the BEM for a sea: the one period of a regular wave, else
    ``points`` periods spanning the band the components were drawn from (the same for every
    seed, so the realisations of a sweep share one table; else the components' own span); the
    table interpolates between them."""
    periods = 2.0 * math.pi / sea.omegas
    if sea.is_regular:
        return periods
    if sea.band is not None:
        return np.geomspace(2.0 * math.pi / sea.band[1], 2.0 * math.pi / sea.band[0], points)
    return np.geomspace(periods.min(), periods.max(), points)
