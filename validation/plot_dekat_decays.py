"""Figure of the de Kat (1996) roll decays written by run_dekat_decays.py: roll against time for
each fill and fluid model, the period of each cycle, and the published observation on each panel.

Reference: de Kat (1996), validation README (observations quoted on the figure).
Cost: a few seconds.
Run:  python validation/plot_dekat_decays.py [-i validation/output/dekat_decays]
                                             [-o validation/figures/dekat_decays.png]
"""
import argparse

from coupling.validation.figures import decay_figure


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-i", "--input", default="validation/output/dekat_decays")
    parser.add_argument("-o", "--output", default="validation/figures/dekat_decays.png")
    args = parser.parse_args()
    print(f"figure: {decay_figure(args.input, args.output)}")


if __name__ == "__main__":
    main()
