"""``sloshroll hull NAME``: a built-in hull's particulars, hydrostatics table and free-trim GZ
curve, as text and as a figure (units on every column and axis)."""
import math

import numpy as np

from ship import builtin_hull
from ship.seed_hulls import DESIGN_CONDITIONS

RHO_SEA = 1025.0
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


def plot_report(report, output):
    """Hydrostatic curves against draft and the GZ curve, to ``output``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    table, loading = report["table"], report["loading"]
    panels = 2 if loading is not None else 1
    figure, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4.5), squeeze=False)
    ax = axes[0, 0]
    drafts = [h.draft for h in table]
    for name, label in (("kb", "KB"), ("bm", "BM"), ("km", "KM")):
        ax.plot([getattr(h, name) for h in table], drafts, label=f"{label} (m)")
    ax.set_xlabel("height above the keel (m)")
    ax.set_ylabel("draft T (m)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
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
