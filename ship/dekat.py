"""The intact MARIN tanker of de Kat (1996) as a built-in ship, every assumption next to its number.

de Kat tested a 1:82.5 tanker model at zero speed in beam seas with a soft-spring mooring
(validation README). The paper gives the main particulars and the intact roll period; it is
silent on hull lines, damping and wave excitation, so those are assumptions here, each listed in
``DekatTanker.assumptions`` with its source, and written into every decay and run archive by the
coupling (attribute ``ship_model``).

What is taken as published (de Kat 1996):
    Lpp 310.20 m, B 47.20 m, D 26.07 m, T 16.00 m, displacement 202,600 t, KG 10.0 m, GM 9.50 m,
    intact natural roll period 10 s.

What is assumed (source in the table below the code):
* the hull: the built-in case ship (coupling's ``dekat-tanker``) sails on the equivalent hull
  from offsets, ``ship.builtin_hull("dekat-tanker")`` (``ship.seed_hulls``: the published Lpp,
  B, D and T, two form parameters solved so that the offsets meet the published displacement
  and KM 19.50 m, hence GM 9.50 m at KG 10.0 m; Cb 0.8437 against "about 0.84" published),
  with radiation memory. ``dekat_hull`` and ``dekat_tanker`` below keep the earlier equivalent
  prismatic box of the same displacement at the same draft, L_eq = displacement volume / (B T)
  = 261.8 m, square bilges, for comparison and for fast tests. The box's GM is 9.60 m (KB 8.00
  + BM 11.61 - KG 10.0), 1 % above the published 9.50 m: a real hull's fine ends carry less
  waterplane inertia than a box of the same volume. KG is kept as published rather than GM,
  because the water's moments act about G;
* the roll inertia (rigid body, about G) is whatever gives the published 10 s intact period with
  the model's own GM and its sway-roll coupled added inertia: with sway free,
  I + A44 - A24^2 / (m + A22) = Delta g GM (T_roll / 2 pi)^2;
* added mass, radiation damping and wave excitation in sway, heave and roll come from 2-D linear
  potential flow on the box section (``ship.radiation``, Frank close-fit sources, excitation by
  the Haskind relations) times the hull length: strip theory without end effects. They are
  evaluated at one period (``coefficient_period``, default the roll period 10 s) because the
  equations use constant coefficients; a regular-wave run should pass its own wave period;
* viscous roll damping (eddies at the bilges, friction) is quadratic in roll rate, sized from
  the decrement coefficient N = 0.0122 per degree at 10 deg of the roll-decay example in the
  IMO explanatory notes to the interim guidelines for the alternative assessment of the
  weather criterion (section 4.5.1: "model initially inclined up to heel angles larger than
  25 deg"; read at imorules.com, page GUID-6287D83E-4128-4441-852A-87A292D7596B; the notes are,
  as far as we can tell, MSC.1/Circ.1227 of 2007), a ship whose wave damping is small, so that N
  there is mostly viscous. The wave (radiation) part is the BEM's own, added linearly. The half-cycle
  decrement d(phi) = N phi_m^2 (degrees) is b = N * 180 / pi per radian in the project's
  d(phi) = a phi_m + b phi_m^2, and B2 = (3/4) b (I + A) (validation README). de Kat's intact
  decay record should replace this number once digitised.
"""
import math
from dataclasses import dataclass

from .constants import GRAVITY, RHO_SEA
from .hull import PrismaticHull
from .strip import strip_theory_ship
from .waves import ExcitationTable


PUBLISHED = {
    "length_between_perpendiculars": (310.20, "m", "de Kat (1996)"),
    "breadth": (47.20, "m", "de Kat (1996)"),
    "depth": (26.07, "m", "de Kat (1996)"),
    "draft": (16.00, "m", "de Kat (1996)"),
    "displacement": (202_600e3, "kg", "de Kat (1996), 202,600 t"),
    "vcg": (10.0, "m", "de Kat (1996), KG"),
    "metacentric_height": (9.50, "m", "de Kat (1996), GM"),
    "roll_period": (10.0, "s", "de Kat (1996), intact natural roll period"),
}

# de Kat's regular waves: 8-12 s (validation README), with a margin.
DEKAT_EXCITATION_PERIODS = (6.0, 7.0, 8.0, 8.5, 9.0, 9.5, 10.0, 10.5, 11.0, 11.5, 12.0, 13.0, 14.0)

BILGE_DECREMENT_N_PER_DEG = 0.0122
BILGE_DECREMENT_SOURCE = ("IMO explanatory notes to the interim guidelines for the alternative "
                          "assessment of the weather criterion (MSC.1/Circ.1227), section 4.5.1 "
                          "roll-decay example: N = 0.0122 1/deg at 10 deg, a ship with small "
                          "wave damping")


@dataclass(frozen=True)
class Assumption:
    quantity: str
    value: float
    unit: str
    source: str


@dataclass(frozen=True)
class DekatTanker:
    model: object                     # ShipModel
    excitation: ExcitationTable       # whole ship, per m of wave amplitude
    coefficient_period: float         # s, where the added mass and damping were evaluated
    assumptions: tuple                # of Assumption

    def assumption_table(self):
        """The assumptions as printable lines: quantity = value unit (source)."""
        return [f"{a.quantity} = {a.value:.6g} {a.unit}  ({a.source})" for a in self.assumptions]



def dekat_hull():
    """The equivalent prismatic box of validation README: L_eq = 261.8 m (displacement volume
    197,660 m3 / (B T); 202,600 t / 1025 kg/m3 / (B T) gives 261.73 m, and the box floats at
    15.997 m)."""
    return PrismaticHull.box(length=261.8, breadth=PUBLISHED["breadth"][0],
                             depth=PUBLISHED["depth"][0])


def dekat_tanker(coefficient_period=10.0, panels=64):
    """The intact de Kat tanker, its added mass and damping evaluated at ``coefficient_period``
    (s), with the table of its assumptions."""
    hull = dekat_hull()
    strip = strip_theory_ship(hull, PUBLISHED["displacement"][0], PUBLISHED["vcg"][0],
                              PUBLISHED["roll_period"][0], coefficient_period,
                              BILGE_DECREMENT_N_PER_DEG, panels=panels, rho=RHO_SEA, g=GRAVITY)
    return DekatTanker(strip.model, strip.excitation(DEKAT_EXCITATION_PERIODS),
                       float(coefficient_period), assumptions(strip, "dekat-tanker"))


def assumptions(strip, builtin=""):
    """What a strip-theory ship's numbers are and where they come from; for the built-in de Kat
    tanker with the sources of its assumptions."""
    model = strip.model
    added, damping = model.added_mass, model.damping
    stations = hasattr(model.hull, "stations")
    dekat_ship = builtin == "dekat-tanker"
    dekat = dekat_ship and not stations       # the equivalent box
    memory = getattr(strip, "radiation", "single-period") == "memory"
    where = (f"strip theory over the {len(model.hull.stations)} stations of hull "
             f"{model.hull.name!r}" if stations else f"the section x L = {model.hull.length} m")
    at = (f"2-D BEM, {where}, infinite-frequency added mass (radiation memory: the Cummins "
          "equation, retardation functions from the BEM damping)" if memory else
          f"2-D BEM at T = {strip.coefficient_period:g} s, {where}")
    return (
        Assumption("hull_length", model.hull.length, "m",
                   f"hull {model.hull.name!r} from offsets (its assumption lines above)"
                   if stations else
                   "equivalent prismatic box: displacement / (rho B T) (validation README); "
                   "Lpp 310.2 m in de Kat (1996)" if dekat else "case"),
        Assumption("bilge_radius", 0.0 if dekat else math.nan, "m",
                   "assumed square bilges (no lines published)" if dekat else
                   "the offsets'" if stations else "case"),
        Assumption("draft", model.draft, "m", "hull floating the ship plus its tank water "
                   f"(202,600 t alone: {model.hull.draft(model.mass, model.rho):.3f} m; "
                   "published 16.00 m)" if dekat_ship else
                   "hull floating the ship plus its tank water"),
        Assumption("metacentric_height", model.upright["GM"], "m", "hull hydrostatics at this "
                   "draft with the ship's own KG (tank water acts through its loads)"
                   + ("; published intact GM 9.50 m" if dekat_ship else "")
                   + (", the box gives 9.60" if dekat else "")),
        Assumption("roll_inertia", model.roll_inertia, "kg m2", "rigid-body I_xx about G giving "
                   "the intact roll period (case roll_period_s; de Kat 10 s) as the damped "
                   "coupled period of the linearised intact ship"),
        Assumption("roll_gyradius", math.sqrt(model.roll_inertia / model.mass), "m",
                   "follows from roll_inertia"),
        Assumption("added_mass_sway", added[0, 0], "kg", at),
        Assumption("added_mass_heave", added[1, 1], "kg", at),
        Assumption("added_inertia_roll", added[2, 2], "kg m2", at),
        Assumption("added_mass_sway_roll", added[0, 2], "kg m", at),
        Assumption("damping_sway", damping[0, 0], "N s/m", at),
        Assumption("damping_heave", damping[1, 1], "N s/m", at),
        Assumption("damping_roll_linear", damping[2, 2], "N m s/rad",
                   "none beyond the radiation memory" if memory else
                   at + " (wave radiation only)"),
        Assumption("damping_sway_roll", damping[0, 2], "N s", at),
        Assumption("damping_roll_quadratic", model.roll_quadratic_damping, "N m s2/rad2",
                   f"B2 = (3/4) b (I + A), b = N 180/pi = {strip.decrement_b:.4g}/rad"
                   + ("; " + BILGE_DECREMENT_SOURCE if dekat_ship else
                      " (case viscous_decrement)")),
        Assumption("wave_excitation", math.nan, "-", f"2-D BEM (Frank close-fit sources, "
                   f"Haskind relations), {where}, deep water"),
    )


def assumption_lines(strip, builtin=""):
    """``assumptions`` as printable lines: quantity = value unit (source)."""
    return [f"{a.quantity} = {a.value:.6g} {a.unit}  ({a.source})"
            for a in assumptions(strip, builtin)]
