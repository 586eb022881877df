"""Where a case becomes a model: the ship (hull, strip theory, radiation memory, its BEM tables kept
between runs), its tanks and their fluid models, the flooding graph and the sea. Every change of
frame, unit and name between the case file and the models happens here, once.

The runs of one process share the immutable parts of their models (a sweep's points on one
worker, a long-lived dask worker's sweeps): the hull (``shared_hull``), the ship (``ship.strip``
keeps it, with its BEM tables and radiation memory), the moored ship model (``moored``), the
flood water's trim table (``flood_trim``) and a deck's cells outside the hull
(``deck_outside_hull``), each kept by the values it is made of (the last few of each). What
carries state through a run is made afresh for every run: the tanks' fluids
(``fluids_for``), the flooding graph with its compartments (``flooding_of``), the sea's
forcing and the coupled integrator."""
import logging
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ship import Sea, SwayMooring
from ship.dekat import assumption_lines
from ship.free_trim import free_trim_hull
from ship.radiation import PANELS_PER_WAVELENGTH
from ship.spaces import box_in_hull, inside_fraction
from ship.strip import (panel_resolution, ship_tables, solved_frequencies,
                        strip_theory_ship, table_name)

from ship.constants import GRAVITY, RHO_SEA

from coupling.case import case_hull, opening_shape, own_mass_and_kg, SEA_NAME
from coupling.dynamics.fluids import Tank
from coupling.dynamics.ladder import make_fluid
from coupling.flooding import (BoxCompartment, DeckCompartment, FloodingGraph, Opening, SEA,
                               SweCompartment)


logger = logging.getLogger(__name__)

# The immutable model parts kept in this process (module docstring), per table the last
# _KEPT made. A key naming an object by id() keeps the object in the value, so that the id is
# not reused while the entry is there.
_KEPT = 8
_HULLS, _MOORED, _TRIMS, _DECK_CELLS = {}, {}, {}, {}


def _kept(table, key, make):
    """``table[key]``, made by ``make()`` (and kept) when it is not there."""
    if key in table:
        return table[key]
    value = make()
    if len(table) >= _KEPT:
        table.pop(next(iter(table)))
    table[key] = value
    return value


def _hull_key(case):
    """What the hull of ``case`` is made of (``case_hull``), as a hashable key; with an offsets
    file, its path, size and modification time (an edited file is read again); None when the
    file cannot be looked at (``case_hull`` then says why)."""
    s = case.ship
    key = repr((case.name, s, case.hull_stations))
    if isinstance(s.hull, str) and s.hull.lower().endswith((".csv", ".toml")) \
            and not case.hull_stations:
        try:
            status = os.stat(s.hull)
        except OSError:
            return None
        key += repr((os.path.abspath(s.hull), status.st_size, status.st_mtime_ns))
    return key


def shared_hull(case):
    """``coupling.case.case_hull(case)``, the same object for the same ship in this process
    (a hull is not changed by the runs: its one-heel cache gives what a fresh hull would)."""
    key = _hull_key(case)
    if key is None:
        return case_hull(case)
    return _kept(_HULLS, key, lambda: case_hull(case))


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


def shell_of(case, hull):
    """The hull the compartments of a free ship are cut to: ``hull`` (the case's) as a hull from
    offsets (a prism as two stations), or None: a fixed ship (a rig without a hull) or
    ``flooding.clip_to_hull`` false."""
    if case.ship_fixed or not case.flooding.clip_to_hull:
        return None
    return free_trim_hull(hull, case.name)


def compartment_shape(c, hull, reference_z):
    """The quasi-static compartment ``c`` (a CompartmentCase) cut to ``hull`` in the axes on O
    (``reference_z`` m above the keel on the centre line), or None (no hull, or a shallow-water
    compartment)."""
    if hull is None or c.model != "quasi-static":
        return None
    return box_in_hull(hull, c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m, c.floor_above_keel_m,
                       c.ceiling_above_keel_m, origin=(0.0, reference_z), name=c.name)


def initial_volume(c, shape, reference_z):
    """The water (m3) in compartment ``c`` at the start, at rest upright: its permeable part of
    the box below the fill depth, or of the box cut to the hull (``shape``) below it."""
    if shape is None or c.fill_depth_m <= 0.0:
        return c.initial_volume_m3
    level = c.floor_above_keel_m + c.fill_depth_m - reference_z
    return c.permeability * shape.submerged(level, 0.0, 0.0)[0]


def initial_flood_mass(case, hull):
    """Mass (kg) of the water in the compartments at the start (``hull``: the case's)."""
    hull = shell_of(case, hull)
    return RHO_SEA * sum(initial_volume(c, compartment_shape(c, hull, 0.0), 0.0)
                         for c in case.compartments)


def _given(value):
    """A case value whose nan means "as the default": None for the flooding layer."""
    return None if math.isnan(value) else float(value)


def deck_outside_hull(hull, c):
    """(cells_x, cells) bool: the cells of the swe2d compartment ``c`` (a CompartmentCase)
    whose centre at its floor lies less than half inside the hull (``ship.spaces``); a fresh
    array each call, its values kept per hull and compartment (module docstring)."""
    mask = _kept(_DECK_CELLS, (id(hull), repr(c)),
                 lambda: (hull, _deck_outside_hull(hull, c)))[1]
    return mask.copy()


def _deck_outside_hull(hull, c):
    edges_x = np.linspace(c.x_min_m, c.x_max_m, c.cells_x + 1)
    edges_y = np.linspace(c.y_min_m, c.y_max_m, c.cells + 1)
    # A hair above the floor: the deck's own outline, not the shell's knuckle below it.
    z = c.floor_above_keel_m + 1e-6 * (c.ceiling_above_keel_m - c.floor_above_keel_m)
    return np.array([[inside_fraction(hull, x, y, z) < 0.5
                      for y in 0.5 * (edges_y[:-1] + edges_y[1:])]
                     for x in 0.5 * (edges_x[:-1] + edges_x[1:])])


def flooding_of(case, reference_z, sea=None, hull=None):
    """The case's flooding graph on the reference point O, ``reference_z`` m above the keel on
    the centre line (G, or the keel itself for a fixed ship). ``hull`` (a hull from offsets):
    the compartments cut to its shell - a quasi-static one's box to the part inside
    (``ship.spaces.box_in_hull``), a swe2d deck's cells outside it made solid; a swe1d
    cross-section stays a box (it has no extent along the ship to cut)."""
    index = {c.name: k for k, c in enumerate(case.compartments)}
    compartments = []
    for c in case.compartments:
        shape = compartment_shape(c, hull, reference_z)
        box = (c.name, c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m,
               c.floor_above_keel_m - reference_z, c.ceiling_above_keel_m - reference_z,
               c.air_pipe, initial_volume(c, shape, reference_z))
        if c.model == "swe1d":
            compartments.append(SweCompartment(*box, cells=c.cells, jet=c.jet_inflow,
                                               scheme=c.scheme))
        elif c.model == "swe2d":
            solid = None if hull is None else deck_outside_hull(hull, c)
            compartments.append(DeckCompartment(*box, cells=c.cells, cells_x=c.cells_x,
                                                jet=c.jet_inflow, scheme=c.scheme,
                                                solid=solid))
        else:
            compartments.append(BoxCompartment(*box, permeability=c.permeability,
                                               shape=shape))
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


# The trim table's draft step (m): from the loaded draft less 1 m (a ship lifted by a crest) to
# 98 % of the depth every 5 cm, linear between (the waterplane changes smoothly with the draft).
TRIM_TABLE_STEP = 0.05


class TrimTable:
    """(C55 N m/rad, x_F m) of a hull from offsets at a mean draft, interpolated in a table of
    its upright hydrostatics: C55 = rho g V(d) (KM_L(d) - KG), x_F = LCF(d) (the flood water's
    trim, ``coupling.flooding.water``). Beyond the table the end values hold."""

    def __init__(self, hull, draft, vcg, rho, g):
        top = 0.98 * hull.depth
        self.drafts = np.arange(max(draft - 1.0, 0.05 * draft), top, TRIM_TABLE_STEP)
        rows = [hull.hydrostatics(float(d)) for d in self.drafts]
        self.stiffness = np.array([rho * g * h.volume * (h.kml - vcg) for h in rows])
        self.flotation_x = np.array([h.lcf for h in rows])

    def __call__(self, draft):
        return (float(np.interp(draft, self.drafts, self.stiffness)),
                float(np.interp(draft, self.drafts, self.flotation_x)))


def flood_trim(model):
    """The flood water's trim hydrostatics for ``FloodWater``: a ``TrimTable`` of a hull from
    offsets (kept per hull, draft, KG, rho and g: it is not changed by a run), else (a prism)
    the fixed ``trim_stiffness`` about mid-length."""
    if hasattr(model.hull, "stations"):
        key = (id(model.hull), float(model.draft), float(model.vcg), float(model.rho),
               float(model.g))
        return _kept(_TRIMS, key, lambda: (model.hull, TrimTable(
            model.hull, model.draft, model.vcg, model.rho, model.g)))[1]
    return trim_stiffness(model)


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


def carried_mass(case, hull):
    """Mass (kg) of the tank and flood water on board at the start (``hull``: the case's)."""
    return sum(t.mass for t in tanks_of(case)) + initial_flood_mass(case, hull)


def loaded_draft(case, hull):
    """The draft (m) the ship floats at with its water on board (``hull``: the case's), as
    ``prepare`` builds it."""
    return hull.draft(own_mass_and_kg(case)[0] + carried_mass(case, hull), RHO_SEA)


def _ship_arguments(case):
    """The hull and the arguments ``prepare`` builds the case's ship with (a free ship)."""
    s = case.ship
    hull = shared_hull(case)
    mass, vcg = own_mass_and_kg(case)
    return hull, dict(mass=mass, vcg=vcg, roll_period=s.roll_period_s,
                      coefficient_period=s.coefficient_period_s,
                      carried_mass=carried_mass(case, hull), radiation=s.radiation)


def prepare(case):
    """The ship (its own mass, the tank and flood water carried at the loaded draft) and its
    tanks; for a fixed ship (flooding rig) no ship model (``strip`` None)."""
    s = case.ship
    tanks = tanks_of(case)
    if case.ship_fixed:
        return Prepared(case, None, tanks)
    hull, arguments = _ship_arguments(case)
    strip = strip_theory_ship(hull, viscous_decrement_per_deg=s.viscous_decrement_per_deg,
                              panels=s.panels, rho=RHO_SEA, g=GRAVITY,
                              cache_dir=bem_cache_dir(), **arguments)
    return Prepared(case, strip, tanks)


def bem_table_names(case):
    """The file names (``ship.strip.table_name``) of the BEM tables the case's ship is built on
    (``prepare``) and its ``run`` scenario's waves are solved on (``excitation_periods``); none
    for a fixed ship. Geometry and hydrostatics only: no BEM is solved."""
    if case.ship_fixed:
        return []
    hull, arguments = _ship_arguments(case)
    tables = ship_tables(hull, **arguments, rho=RHO_SEA, g=GRAVITY)
    sea = sea_of(case)
    if sea is not None:
        loaded = hull.draft(arguments["mass"] + arguments["carried_mass"], RHO_SEA)
        tables.append((loaded, 2.0 * math.pi / np.asarray(excitation_periods(sea), dtype=float)))
    return [table_name(hull, draft, frequencies, arguments["vcg"], RHO_SEA, GRAVITY,
                       case.ship.panels) for draft, frequencies in tables]


def panel_warning(case, periods=()):
    """One line naming the case key ``ship.panels`` when the BEM of the case's ship (the
    frequencies its model is built on, ``ship.strip.solved_frequencies``, and the excitation
    ``periods``, s, of its runs) lays panels longer than 1/PANELS_PER_WAVELENGTH of the shortest
    wave solved for; "" when it resolves them, or the ship is held fixed. Geometry only."""
    if case.ship_fixed:
        return ""
    s = case.ship
    hull = shared_hull(case)
    draft = loaded_draft(case, hull)
    omega = np.concatenate([
        solved_frequencies(hull, draft, s.roll_period_s, s.coefficient_period_s, s.radiation,
                           g=GRAVITY),
        2.0 * math.pi / np.atleast_1d(np.asarray(periods, dtype=float))])
    longest, wave, needed = panel_resolution(hull, draft, s.panels, omega, GRAVITY)
    if not needed:
        return ""
    return (f"ship.panels = {s.panels}: panels up to {longest:.3g} m long on the hull at "
            f"draft {draft:.3f} m resolve the shortest wave solved for ({wave:.3g} m, at "
            f"{np.max(omega):.3g} rad/s) with fewer than {PANELS_PER_WAVELENGTH} per "
            f"wavelength; give ship.panels = {needed} or more")


def warn_panel_resolution(case, periods=()):
    """Log ``panel_warning`` once for ``case`` and the excitation ``periods`` (s) of all its
    runs (a sweep checks once, its points not at all); returns it."""
    warning = panel_warning(case, periods)
    if warning:
        logger.warning(warning)
    return warning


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
    """The case's sea (None in calm water), ramped up from calm over ``waves.ramp_periods``
    of its period (a JONSWAP sea's peak period)."""
    w = case.waves
    if w.kind == "regular":
        sea = Sea.regular(w.height_m, w.period_s, math.radians(w.phase_deg))
        return sea.ramped(w.ramp_periods * w.period_s)
    if w.kind == "jonswap":
        sea = Sea.jonswap(w.significant_height_m, peak_period=w.peak_period_s, gamma=w.gamma,
                          seed=w.seed, components=w.components)
        return sea.ramped(w.ramp_periods * w.peak_period_s)
    return None


def sway_inertia(model):
    """The sway inertia (kg) a mooring is sized on: the displacement at the loaded draft (the
    ship with its tank and flood water) plus the sway added mass the ship's equations carry
    (the infinite-frequency one with radiation memory)."""
    return float(model.displacement + model.added_mass[0, 0])


def moored(case, model, in_waves):
    """``model`` (a ship.ShipModel) with the case's sway mooring (``mooring``) if a run of the
    case in waves (``in_waves``) or in calm water is moored (``Case.moored``), else as it is.
    The moored model is kept per model and mooring (both frozen; module docstring)."""
    if not case.moored(in_waves):
        return model
    m = case.mooring

    def make():
        mooring = SwayMooring.from_period(sway_inertia(model), m.sway_period_s,
                                          m.damping_ratio)
        return model, replace(model, mooring=mooring)

    return _kept(_MOORED, (id(model), repr(m)), make)[1]


def mooring_description(case, model):
    """The mooring of a run as a line of text (archive attribute, run summary): its period,
    damping ratio, stiffness and damping, or that sway is free."""
    if model.mooring is None:
        return "none: sway free (no horizontal restoring force)"
    m = case.mooring
    return (f"soft sway spring and damper at G: natural period {m.sway_period_s:g} s, damping "
            f"ratio {m.damping_ratio:g} on a sway inertia of {sway_inertia(model):.4g} kg "
            f"(k = {model.mooring.stiffness:.4g} N/m, c = {model.mooring.damping:.4g} N s/m)")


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
