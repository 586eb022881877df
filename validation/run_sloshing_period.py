"""First sloshing period of the de Kat compartment (31.76 m wide) against fill ratio h/b: linear
theory, plain shallow water, and the period the Glimm solver itself rings at.

Reference: linear sloshing omega_1^2 = (pi g / b) tanh(pi h / b) and its shallow-water limit
pi sqrt(g h) / b (validation README); the solver must ring at the latter (it has no
dispersion) and the gap to the former shows where the oscillator model is needed (h/b > 0.15).
Cost: about 20 s.
Run:  python validation/run_sloshing_period.py [-o validation/figures/sloshing_period.png]
"""
import argparse
from pathlib import Path

from coupling.validation.suite import run_sloshing_periods, sloshing_checks
from coupling.validation.figures import sloshing_figure


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="validation/figures/sloshing_period.png")
    parser.add_argument("--data", default="validation/output/sloshing")
    args = parser.parse_args()
    rows = run_sloshing_periods(Path(args.data))
    print(f"{'h/b':>5s} {'fill m':>7s} {'linear s':>9s} {'SWE s':>7s} {'solver s':>9s}")
    for r in rows:
        print(f"{r['fill_ratio']:5.2f} {r['fill_depth_m']:7.2f} {r['linear_s']:9.3f} "
              f"{r['shallow_water_s']:7.3f} {r['solver_s']:9.3f}")
    for check in sloshing_checks(rows):
        print(f"{check.verdict:5s} {check.observation}: {check.measured}")
    print(f"figure: {sloshing_figure(rows, args.output)}")


if __name__ == "__main__":
    main()
