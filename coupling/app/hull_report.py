"""``sloshroll hull NAME``: a built-in hull's particulars, hydrostatics table and free-trim GZ
curve, as text and as a figure (units on every column and axis).

``sloshroll hull CASE``: the case's hull (as its runs build it) around the loaded draft, and the
free-trim GZ curves of the ship without its tank water, with the water frozen (a solid at the
centroid of its upright volume) and with the water level at every heel (the quasi-static static
answer: the weight at the centroid of the tank box clipped by the horizontal plane holding the
water's volume - ``ship.boxes.box_level`` / ``box_water``, floor, walls and lid
included: the exact large-angle free-surface effect, not the GM-reduction formula)."""
import math
from dataclasses import dataclass

import numpy as np

from ship import builtin_hull
from ship.boxes import box_level, box_water
from ship.constants import RHO_SEA
from ship.free_trim import SLOPE_HEEL_DEG, free_trim_gz, free_trim_hull, slope_gm
from ship.seed_hulls import DESIGN_CONDITIONS

from coupling.case import case_hull, own_mass_and_kg

GZ_HEELS_DEG = np.arange(0.0, 91.0, 5.0)


def hull_report(name, drafts=None, vcg=None, displacement=None, rho=RHO_SEA):
    """A dict with the hull, its hydrostatics at ``drafts`` (m; default 12 from 20 % of the
    design draft, or of the depth, to 120 %), and - when a loading is known (the built-in
    design condition, or ``vcg`` m and ``displacement`` kg given) - its free-trim floating
    position and GZ curve."""
    hull = builtin_hull(name)
    design = DESIGN_CONDITIONS.get(name)
    reference = design[0] if design else 0.6 * hull.depth
    if drafts is None:
        drafts = np.linspace(0.2, 1.2, 11) * reference
    drafts = [float(d) for d in drafts if 0.0 < d < hull.depth]
    table = [hull.hydrostatics(d) for d in drafts]
    report = {"hull": hull, "table": table, "rho": rho, "loading": None}
    if design is not None or (vcg is not None and displacement is not None):
        mass = displacement if displacement is not None else design[1]
        kg = vcg if vcg is not None else design[2]
        draft, trim = hull.equilibrium(mass, kg, rho=rho)
        heels = np.radians(GZ_HEELS_DEG)
        report["loading"] = {"displacement": mass, "kg": kg, "draft": draft, "trim": trim,
                             "gm": hull.hydrostatics(draft).km - kg,
                             "heel": heels, "gz": np.asarray(hull.gz(heels, mass, kg, rho=rho))}
    return report


def _clean(value):
    """``value`` with rounding-level magnitudes shown as 0 (no "-0.000" in the tables)."""
    return 0.0 if abs(value) < 5e-7 else value


def report_lines(report):
    hull = report["hull"]
    stations = hull.stations
    lines = [f"hull {hull.name}: length {hull.length:.2f} m (stations {stations[0]:+.2f} to "
             f"{stations[-1]:+.2f} m from amidships, {len(stations)} stations), depth "
             f"{hull.depth:.2f} m"]
    lines += [f"  {line}" for line in hull.assumptions]
    lines.append(f"hydrostatics, upright at even keel (rho {report['rho']:g} kg/m3; heights from "
                 "the keel, LCB and LCF from amidships, + forward):")
    lines.append(f"  {'T m':>7s} {'volume m3':>11s} {'displ. t':>10s} {'LCB m':>7s} "
                 f"{'KB m':>7s} {'BM m':>7s} {'KM m':>7s} {'Awp m2':>9s} {'LCF m':>7s} "
                 f"{'BML m':>8s}")
    for h in report["table"]:
        lines.append(f"  {h.draft:7.3f} {h.volume:11.1f} {h.volume * report['rho'] / 1e3:10.1f} "
                     f"{_clean(h.lcb):7.3f} {h.kb:7.3f} {h.bm:7.3f} {h.km:7.3f} "
                     f"{h.waterplane_area:9.1f} {_clean(h.lcf):7.3f} {h.bml:8.2f}")
    loading = report["loading"]
    if loading is not None:
        lines.append(f"loading: displacement {loading['displacement'] / 1e3:,.0f} t, KG "
                     f"{loading['kg']:.3f} m, LCG at the LCB: draft {loading['draft']:.4f} m, "
                     f"trim {_clean(math.degrees(loading['trim'])):+.4f} deg, GM {loading['gm']:.3f} m")
        lines.append("GZ with free trim and sinkage (m, + righting):")
        lines.append("  " + " ".join(f"{h:6.0f}" for h in np.degrees(loading["heel"]))
                     + "  deg")
        lines.append("  " + " ".join(f"{_clean(z):6.3f}" for z in loading["gz"]) + "  m")
    return lines


def _hydrostatic_curves(ax, table):
    drafts = [h.draft for h in table]
    for name, label in (("kb", "KB"), ("bm", "BM"), ("km", "KM")):
        ax.plot([getattr(h, name) for h in table], drafts, label=f"{label} (m)")
    ax.set_xlabel("height above the keel (m)")
    ax.set_ylabel("draft T (m)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


def plot_report(report, output):
    """Hydrostatic curves against draft and the GZ curve, to ``output``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    table, loading = report["table"], report["loading"]
    panels = 2 if loading is not None else 1
    figure, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4.5), squeeze=False)
    _hydrostatic_curves(axes[0, 0], table)
    if loading is not None:
        ax = axes[0, 1]
        ax.plot(np.degrees(loading["heel"]), loading["gz"], "o-", ms=3)
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("heel (deg)")
        ax.set_ylabel("GZ, free trim (m)")
        ax.set_title(f"{loading['displacement'] / 1e3:,.0f} t, KG {loading['kg']:g} m, "
                     f"GM {loading['gm']:.2f} m", fontsize=9)
        ax.grid(alpha=0.3)
    figure.suptitle(f"hull {report['hull'].name}", fontsize=10)
    figure.tight_layout()
    figure.savefig(output, dpi=110)
    plt.close(figure)
    return output


# ---- a case: the ship with its tank water ------------------------------------------------------
# The static answer of every fluid model: frozen - the water a solid mass at the centroid of its
# upright volume; quasi-static, and swe1d and swe2d at rest - the water level (horizontal free
# surface) at every heel. The oscillator at rest carries its one sloshing mode's share of the
# free-surface moment, 96 / pi^4 of it at small heel (8 / pi^4 of the 1/12 in i_t = l b^3 / 12).
STATIC_ANSWERS = {"frozen": "frozen", "quasi-static": "level water",
                  "swe1d": "level water (at rest)", "swe2d": "level water (at rest)",
                  "oscillator": "level water to first order in heel, with 96/pi^4 = 98.6 % of "
                                "its free-surface moment (one sloshing mode)",
                  "multimodal": "level water to first order in heel, short of its free-surface "
                                "moment by 2/(pi^4 N^3) for N modes (4e-5 at 8)"}
OSCILLATOR_SHARE = 96.0 / math.pi ** 4


class CaseReportError(ValueError):
    """A case this report cannot take (its ship held fixed): the message says why."""


def _free_trim_hull(hull, case):
    """A hull with ``floating_position`` (free trim and sinkage at any heel, off-centre G): the
    StationHull itself, or a prism as two identical stations (exact)."""
    stations = free_trim_hull(hull, case.ship.hull or f"{case.name} box")
    if stations is hull:
        return hull, []
    lines = [f"box {hull.length:g} m long from the case's ship keys (breadth "
             f"{case.ship.breadth_m:g} m, depth {case.ship.depth_m:g} m, bilge radius "
             f"{case.ship.bilge_radius_m:g} m), as two identical stations (exact)"]
    return stations, lines


@dataclass(frozen=True)
class CaseTank:
    """A case's tank in hull axes (x from amidships, y to port, z above the keel; m): the box
    and its water (mass kg, volume m3)."""
    name: str
    x_min: float
    x_max: float
    y_min: float
    y_max: float
    floor: float
    lid: float
    fill: float
    density: float

    @property
    def volume(self):
        return (self.x_max - self.x_min) * (self.y_max - self.y_min) * self.fill

    @property
    def mass(self):
        return self.density * self.volume

    @property
    def free_surface_inertia(self):
        """i_t = l b^3 / 12 (m4) of the upright free surface about its centre line."""
        return (self.x_max - self.x_min) * (self.y_max - self.y_min) ** 3 / 12.0

    def rest_centroid(self):
        return (0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max),
                self.floor + 0.5 * self.fill)

    def level_centroid(self, heel, trim):
        """Centroid (x, y, z) of the water under a horizontal surface at ``heel`` and ``trim``
        (rad): the tank box clipped by the earth plane holding its volume (floor, walls, lid)."""
        box = (self.x_min, self.x_max, self.y_min, self.y_max, self.floor, self.lid)
        level = box_level(self.volume, *box, heel, trim)
        return box_water(*box, level, heel, trim)[1]


def case_tanks(case, lcg):
    """The case's tanks (``CaseTank``), centred along the ship on G's x (``lcg``, m from
    amidships), as the runs place them."""
    out = []
    for i, t in enumerate(case.tanks):
        half_l, half_b = 0.5 * t.length_m, 0.5 * t.breadth_m
        out.append(CaseTank(f"tanks[{i}]", lcg - half_l, lcg + half_l, t.center_y_m - half_b,
                            t.center_y_m + half_b, t.floor_above_keel_m,
                            t.floor_above_keel_m + t.height_m, t.fill_depth_m,
                            t.density_kg_m3))
    return out


def case_report(case, drafts=None, rho=RHO_SEA, heels_deg=GZ_HEELS_DEG):
    """A dict with the case's hull, its hydrostatics at ``drafts`` (m; default 60 to 120 % of
    the loaded draft) and the loadings: "ship" (without its tank water), "frozen" (the water a
    solid at the centroid of its upright volume) and "quasi-static" (the water level at every
    heel, its weight at the centroid of the heeled tank volume) - each with its mass, upright
    floating draft and trim, GM (m: from KM at that draft and the upright G; the quasi-static one
    also by the free-surface formula) and GZ curve (free trim and sinkage)."""
    if case.ship_fixed:
        raise CaseReportError(f"case {case.name!r}: its ship is held fixed (flooding.ship_motion "
                              "= \"fixed\"): no floating ship to report")
    hull, notes = _free_trim_hull(case_hull(case), case)
    ship_mass, kg = (float(v) for v in own_mass_and_kg(case))
    water_mass = sum(t.mass_kg for t in case.tanks)
    mass = ship_mass + water_mass
    loaded_draft = hull.draft(mass, rho)
    lcg = hull.hydrostatics(loaded_draft).lcb        # the loaded ship floats at even keel
    tanks = case_tanks(case, lcg)
    if drafts is None:
        drafts = np.linspace(0.6, 1.2, 7) * loaded_draft
    drafts = [float(d) for d in drafts if 0.0 < d < hull.depth]
    heels = np.radians(np.asarray(heels_deg, dtype=float))

    def ship_g(heel, trim):
        return lcg, 0.0, kg

    def frozen_g(heel, trim):
        moments = np.array([ship_mass * lcg, 0.0, ship_mass * kg])
        for t in tanks:
            moments += t.mass * np.asarray(t.rest_centroid())
        return tuple(moments / mass)

    def level_g(heel, trim):
        moments = np.array([ship_mass * lcg, 0.0, ship_mass * kg])
        for t in tanks:
            moments += t.mass * np.asarray(t.level_centroid(heel, trim))
        return tuple(moments / mass)

    loadings = {}
    free_surface = sum(t.density * t.free_surface_inertia for t in tanks) / mass
    for key, m, g_of in (("ship", ship_mass, ship_g), ("frozen", mass, frozen_g),
                         ("quasi-static", mass, level_g)):
        if key != "ship" and not tanks:
            break
        upright = hull.floating_position(m, g_of(0.0, 0.0)[2], g_of(0.0, 0.0)[0], rho=rho,
                                         tcg=g_of(0.0, 0.0)[1])
        km = hull.hydrostatics(hull.draft(m, rho)).km
        gz, trims, floating = free_trim_gz(hull, m, g_of, heels, rho)
        solid = km - g_of(0.0, 0.0)[2]
        loadings[key] = {"mass": m, "kg": g_of(0.0, 0.0)[2], "tcg": g_of(0.0, 0.0)[1],
                         "draft": upright.draft, "trim": upright.trim, "km": km,
                         "gm_solid": solid,
                         "gm": solid - free_surface if key == "quasi-static" else solid,
                         "gm_slope": slope_gm(hull, m, g_of, rho),
                         "heel": heels, "gz": gz, "trims": trims, "drafts": floating}
    return {"hull": hull, "table": [hull.hydrostatics(d) for d in drafts], "rho": rho,
            "loading": None, "case": case, "notes": notes, "tanks": tanks, "lcg": lcg,
            "free_surface_correction": free_surface, "loadings": loadings}


def case_lines(report):
    """The case report as text lines (units in every column)."""
    case, loadings = report["case"], report["loadings"]
    lines = [f"case {case.name}: ship {report['loadings']['ship']['mass'] / 1e3:,.0f} t, KG "
             f"{report['loadings']['ship']['kg']:.3f} m (without its tank water; ship.loading "
             f"{case.ship.loading}), G {_clean(report['lcg']):+.3f} m "
             "from "
             "amidships (the loaded ship's LCB: it floats at even keel)"]
    lines += [f"  {line}" for line in report["notes"]]
    lines += report_lines(report)
    for t in report["tanks"]:
        lines.append(f"{t.name}: {t.x_max - t.x_min:g} m long x {t.y_max - t.y_min:g} m wide, "
                     f"centre y {_clean(0.5 * (t.y_min + t.y_max)):+.2f} m, floor {t.floor:g} m and lid "
                     f"{t.lid:g} m above the keel, filled {t.fill:g} m: {t.volume:,.0f} m3, "
                     f"{t.mass / 1e3:,.0f} t (rho {t.density:g} kg/m3), i_t = l b^3 / 12 = "
                     f"{t.free_surface_inertia:,.0f} m4")
    if not report["tanks"]:
        lines.append("no tanks: the ship alone")
    if case.compartments:
        lines.append(f"note: the {len(case.compartments)} flooding compartment(s) and their "
                     "water are not part of this static report")
    titles = {"ship": "ship without its tank water",
              "frozen": "tank water frozen (a solid at its upright centroid)",
              "quasi-static": "tank water level (horizontal surface at every heel)"}
    lines.append("loadings (GZ with free trim and sinkage; draft at amidships, trim + bow down):")
    lines.append(f"  {'loading':52s} {'displ. t':>10s} {'KG m':>7s} {'draft m':>8s} "
                 f"{'trim deg':>9s} {'GM m':>7s} {'GM slope m':>11s}")
    for key, loading in loadings.items():
        lines.append(f"  {titles[key]:52s} {loading['mass'] / 1e3:10,.0f} {loading['kg']:7.3f} "
                     f"{loading['draft']:8.4f} {_clean(math.degrees(loading['trim'])):+9.4f} "
                     f"{loading['gm']:7.3f} {loading['gm_slope'][0]:11.3f}")
    if "quasi-static" in loadings:
        q = loadings["quasi-static"]
        lines.append(f"  GM solid {q['gm_solid']:.3f} m; free-surface corrected GM = solid - sum "
                     f"rho_w i_t / Delta = {q['gm_solid']:.3f} - "
                     f"{report['free_surface_correction']:.3f} = {q['gm']:.3f} m; from the level "
                     f"water's GZ slope {q['gm_slope'][0]:.3f} m (+- {q['gm_slope'][1]:.1e} m, "
                     f"the heel^2 term removed at {SLOPE_HEEL_DEG:g} deg)")
        model = case.fluid.model
        lines.append(f"  static answers of the fluid models: frozen - frozen; quasi-static, and "
                     "swe1d and swe2d at rest - level water; oscillator at rest - level water to "
                     "first order in heel (96/pi^4 = 98.6 % of the free-surface moment: one "
                     "sloshing mode); multimodal at rest - the same, short by 2/(pi^4 N^3) for N "
                     f"modes. The case's model {model}: "
                     f"{STATIC_ANSWERS.get(model, 'no static answer known')}")
    heels = np.degrees(next(iter(loadings.values()))["heel"])
    lines.append("GZ (m, + righting):")
    lines.append(f"  {'heel deg':>8s} " + " ".join(f"{titles_short:>12s}" for titles_short in
                                                   (_SHORT[key] for key in loadings)))
    for k, heel in enumerate(heels):
        lines.append(f"  {heel:8.0f} " + " ".join(f"{_clean(loading['gz'][k]):12.4f}"
                                                  for loading in loadings.values()))
    return lines


_SHORT = {"ship": "ship m", "frozen": "frozen m", "quasi-static": "level m"}
_LEGEND = {"ship": "ship without its tank water", "frozen": "tank water frozen (solid)",
           "quasi-static": "tank water level (quasi-static; swe at rest)"}


def plot_case_report(report, output):
    """Hydrostatic curves against draft and the GZ curves of the loadings, to ``output``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (left, right) = plt.subplots(1, 2, figsize=(11.5, 4.8))
    try:
        _hydrostatic_curves(left, report["table"])
        loaded = report["loadings"].get("frozen", report["loadings"]["ship"])
        left.axhline(loaded["draft"], color="0.4", lw=0.8, ls="--")
        left.text(0.02, loaded["draft"], f" loaded draft {loaded['draft']:.2f} m", fontsize=8,
                  va="bottom", transform=left.get_yaxis_transform())
        for key, loading in report["loadings"].items():
            right.plot(np.degrees(loading["heel"]), loading["gz"], "o-", ms=3,
                       label=f"{_LEGEND[key]}, GM {loading['gm']:.2f} m")
        right.axhline(0.0, color="0.5", lw=0.8)
        right.set_xlabel("heel (deg)")
        right.set_ylabel("GZ, free trim and sinkage (m)")
        right.legend(fontsize=8, loc="best")
        right.grid(alpha=0.3)
        figure.suptitle(f"case {report['case'].name}: hull {report['hull'].name}", fontsize=10)
        figure.tight_layout()
        figure.savefig(output, dpi=110)
    finally:
        plt.close(figure)
    return output
