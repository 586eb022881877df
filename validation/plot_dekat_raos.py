"""Figure of the de Kat (1996) RAOs written by run_dekat_raos.py: roll and heave RAO against
period, per fill and fluid model, one column per wave height, the published observation in the
title.

Reference: de Kat (1996), validation README.
Cost: a few seconds.
Run:  python validation/plot_dekat_raos.py [-i validation/output/dekat_raos]
                                           [-o validation/figures/dekat_raos.png]
"""
import argparse
import json
from pathlib import Path

from coupling.validation.figures import rao_figure, ship_description


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-i", "--input", default="validation/output/dekat_raos")
    parser.add_argument("-o", "--output", default="validation/figures/dekat_raos.png")
    args = parser.parse_args()
    table = json.loads((Path(args.input) / "rao_summary.json").read_text())
    results = {(t["case"], t["model"], t["wave_height_m"]): t["rows"] for t in table}
    archives = sorted(Path(args.input).glob("*-rao.h5"))
    ship = ship_description(archives[0]) if archives else ""
    print(f"figure: {rao_figure(results, args.output, ship=ship)}")


if __name__ == "__main__":
    main()
