"""The survivability figure of the damaged Ro-Ro (validation/figures/roro_survival.png): water
height on deck and capsize probability against Hs, from the archives of run_roro_survival.py
(one panel pair per archive found, each labelled with its case and KG).

Reference and cost: see run_roro_survival.py; plotting takes a few seconds.
Run:  python validation/plot_roro_survival.py [ARCHIVE.h5 ...]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from coupling.case import parse_case  # noqa: E402
from coupling.results.archive import read_archive  # noqa: E402
from coupling.survival.summary import CONFIDENCE, archive_rows, summarise  # noqa: E402

HERE = Path(__file__).parent
SEED_POINT_HS = 2.45     # m: the seed's point on the survivability boundary (Tz 6.0 s)


def rows_of(path):
    data = read_archive(path)
    rows = archive_rows(data["variables"])
    case = parse_case(data["attributes"]["case"], str(path))
    return rows, case, data["attributes"]


def main(paths):
    paths = [Path(p) for p in paths] or sorted((HERE / "output").glob("roro-*-survival.h5"))
    if not paths:
        sys.exit("no survival archives: run validation/run_roro_survival.py first")
    figure, axes = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for path in paths:
        rows, case, attributes = rows_of(path)
        summaries = summarise(rows)
        x = np.array([s.significant_height for s in summaries])
        label = (f"{case.name}, KG {case.ship.vcg_m:g} m ({summaries[0].runs} x "
                 f"{float(attributes['duration_s']) / 60:.0f} min per Hs)")
        line, = axes[0].plot(x, [s.deck_height for s in summaries], "o-", label=label)
        axes[1].fill_between(x, [s.low for s in summaries], [s.high for s in summaries],
                             color=line.get_color(), alpha=0.15)
        axes[1].plot(x, [s.fraction for s in summaries], "o-", color=line.get_color(),
                     label=label)
    for ax in axes:
        ax.axvline(SEED_POINT_HS, color="0.4", ls="--", lw=0.9)
        ax.grid(alpha=0.3)
    axes[0].text(SEED_POINT_HS, axes[0].get_ylim()[1], " seed: boundary at Hs 2.45 m",
                 va="top", fontsize=8, color="0.3")
    axes[0].set_ylabel("asymptotic mean height of\nwater on deck (m)")
    axes[0].legend(fontsize=8, loc="best")
    axes[1].set_ylim(-0.02, 1.02)
    axes[1].set_ylabel(f"capsize probability (-)\nband: {100 * CONFIDENCE:.0f} % exact binomial")
    axes[1].set_xlabel("significant wave height Hs (m), JONSWAP Tz 6.0 s, beam seas")
    figure.suptitle("Damaged Ro-Ro (Vassalos & Letizia): survivability in beam seas",
                    fontsize=10)
    figure.tight_layout()
    output = HERE / "figures" / "roro_survival.png"
    figure.savefig(output, dpi=100)
    print(f"figure: {output}")


if __name__ == "__main__":
    main(sys.argv[1:])
