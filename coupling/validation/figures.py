"""Figures of the validation suite, each carrying the published observation it answers."""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from coupling.results.archive import read_archive  # noqa: E402

DECAY_OBSERVED = {
    "dekat-intact": "intact: decay well predicted, period ~10 s",
    "dekat-1m": "1 m: monotonic decay, period falling from ~11 s toward 10 s;\n"
                "more damping than the quasi-static model gives",
    "dekat-4m": "4 m: very fast decay over the first two cycles, then beats;\n"
                "period growing after the first cycle",
    "dekat-16m": "16 m: natural period ~1 s longer than intact, no sloshing",
}
RAO_OBSERVED = ("de Kat (1996): 4 m acts as a well-tuned anti-roll tank over the whole range; "
                "heave predicted well for all fills, falling as fluid mass grows")
STYLE = {"frozen": ("0.55", ":"), "quasi-static": ("tab:blue", "--"),
         "oscillator": ("tab:green", "-."), "multimodal": ("tab:olive", (0, (5, 1, 1, 1))),
         "swe1d": ("tab:red", "-")}
DECAY_WINDOW_S = 120.0      # the decays' roll panels show at most this much of the record
FILL_COLOURS = {"dekat-intact": "black", "dekat-1m": "tab:orange", "dekat-4m": "tab:red",
                "dekat-16m": "tab:purple"}


def ship_description(archive):
    """One line naming the ship model of a run from its archive's resolved case: the hull and
    the radiation model ("" if the archive holds no case)."""
    import tomllib
    text = read_archive(archive)["attributes"].get("case", "")
    if not text:
        return ""
    ship = tomllib.loads(text).get("ship", {})
    nan = float("nan")
    hull = (f"hull {ship['hull']!r} from offsets" if ship.get("hull") else
            f"box {ship.get('length_m', nan):g} m x {ship.get('breadth_m', nan):g} m")
    radiation = ship.get("radiation", "single-period")
    return (f"ship: {hull}, radiation "
            + ("memory (Cummins)" if radiation == "memory" else "at a single period"))


def decay_figure(folder, output, dpi=70):
    """Roll against time per fill and model, and the period of each cycle."""
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    cases = [c for c in DECAY_OBSERVED if any(e["case"] == c for e in summary)]
    figure, axes = plt.subplots(len(cases), 2, figsize=(12, 2.9 * len(cases)),
                                gridspec_kw={"width_ratios": [3, 1]}, squeeze=False)
    for row, name in enumerate(cases):
        ax_roll, ax_period = axes[row]
        longest = 0.0
        for entry in (e for e in summary if e["case"] == name):
            data = read_archive(folder / entry["archive"])["variables"]
            longest = max(longest, float(np.max(data["time"]["values"])))
            colour, dash = STYLE[entry["model"]]
            label = entry["model"] if name != "dekat-intact" else "no water"
            ax_roll.plot(data["time"]["values"], np.degrees(data["roll"]["values"]),
                         color=colour, ls=dash, lw=1.1, label=label)
            if "periods_s" in entry:
                periods = entry["periods_s"]
                ax_period.plot(np.arange(1, len(periods) + 1), periods, color=colour, ls=dash,
                               marker="o", ms=4, label=label)
        # the first DECAY_WINDOW_S of the record, or all of a shorter (quick) one
        ax_roll.set_xlim(0, min(DECAY_WINDOW_S, longest) if longest > 0 else DECAY_WINDOW_S)
        ax_roll.set_ylabel("roll (deg)")
        ax_roll.set_title(f"{name} - observed: {DECAY_OBSERVED[name]}", fontsize=8.5,
                          loc="left")
        ax_roll.grid(alpha=0.3)
        ax_roll.legend(fontsize=7, loc="upper right", ncol=2)
        ax_period.set_ylabel("period of cycle (s)")
        ax_period.set_xticks([1, 2, 3, 4])
        ax_period.grid(alpha=0.3)
    axes[-1][0].set_xlabel("time (s)")
    axes[-1][1].set_xlabel("cycle")
    ship = ship_description(folder / summary[0]["archive"]) if summary else ""
    figure.suptitle("de Kat (1996) tanker, roll decay from 10 deg, coupled sway-heave-roll"
                    + (f"\n{ship}" if ship else ""), fontsize=11)
    return _save(figure, output, dpi)


def rao_figure(results, output, dpi=70, ship=""):
    """Roll and heave RAOs against period, one column per wave height; ``ship`` a line naming
    the ship model (``ship_description``)."""
    heights = sorted({k[2] for k in results})
    figure, axes = plt.subplots(2, len(heights), figsize=(6.5 * len(heights), 7.5),
                                squeeze=False, sharex=True)
    for column, height in enumerate(heights):
        for (name, model, h), rows in sorted(results.items()):
            if h != height:
                continue
            done = [r for r in rows if str(r["status"]).startswith("done")]
            period = [r["period"] for r in done]
            colour = FILL_COLOURS[name]
            dash = STYLE[model][1]
            label = f"{name.split('-')[1]} {model if name != 'dekat-intact' else ''}".strip()
            axes[0][column].plot(period, [r["roll_rao_deg_per_m"] for r in done], color=colour,
                                 ls=dash, marker="o", ms=3, label=label)
            axes[1][column].plot(period, [r["heave_rao"] for r in done], color=colour, ls=dash,
                                 marker="o", ms=3, label=label)
        axes[0][column].set_title(f"H = {height:g} m", fontsize=10)
        axes[0][column].set_ylabel("roll RAO (deg/m)")
        axes[1][column].set_ylabel("heave RAO (m/m)")
        axes[1][column].set_xlabel("wave period (s)")
        for ax in axes[:, column]:
            ax.grid(alpha=0.3)
        axes[0][column].legend(fontsize=7)
    figure.suptitle("de Kat (1996) tanker in regular beam waves" + (f", {ship}" if ship else "")
                    + "\n" + RAO_OBSERVED, fontsize=9)
    return _save(figure, output, dpi)


def sloshing_figure(rows, output, dpi=70):
    """First sloshing period against fill ratio: linear theory, plain shallow water, solver."""
    ratio = [r["fill_ratio"] for r in rows]
    figure, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(ratio, [r["linear_s"] for r in rows], "k-", label="linear theory "
            "2pi / sqrt((pi g/b) tanh(pi h/b))")
    ax.plot(ratio, [r["shallow_water_s"] for r in rows], "b--", label="shallow water 2b/sqrt(gh)")
    ax.plot(ratio, [r["solver_s"] for r in rows], "ro", label="Glimm solver, free sloshing")
    ax.axvline(0.15, color="0.6", lw=0.8)
    ax.text(0.155, ax.get_ylim()[1] * 0.9, "h/b = 0.15: above it the\nsolver warns (no dispersion)",
            fontsize=7)
    ax.set_xlabel("fill ratio h/b (-)")
    ax.set_ylabel("first sloshing period (s)")
    ax.set_title("de Kat compartment, 31.76 m wide", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(figure, output, dpi)


def _save(figure, output, dpi):
    figure.tight_layout()
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(output, dpi=dpi)
    plt.close(figure)
    return output
