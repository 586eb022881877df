"""The ``sloshroll`` command line.

Exit codes: 0 ok, 2 bad input (one line on stderr, no traceback), 1 internal error.
"""
import argparse
import logging
import math
import sys

from sloshing import SloshingError

from .forced_tank import (DEKAT_COMPARTMENT, forced_roll_run, linear_first_mode_period,
                          swe_first_mode_period)

EXIT_BAD_INPUT = 2


class InputError(ValueError):
    """Bad input from the user: reported on one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError(message)


def _finite(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _parser():
    parser = _Parser(prog="sloshroll", description="Water sloshing inside a rolling ship.")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    slosh = commands.add_parser(
        "slosh", help="roll the de Kat (1996) compartment harmonically and report the roll moment "
                      "of its water")
    slosh.add_argument("--fill", type=_finite, default=4.0, metavar="M",
                       help="fill depth at rest, m (default 4; the compartment is 20.87 m high)")
    slosh.add_argument("--roll-amplitude-deg", type=_finite, default=3.0, metavar="DEG",
                       help="roll amplitude, degrees (default 3)")
    slosh.add_argument("--period", type=_finite, default=None, metavar="S",
                       help="roll period, s (default: the shallow-water first sloshing period)")
    slosh.add_argument("--periods", type=int, default=20, metavar="N",
                       help="roll periods to run, the last 5 analysed (default 20)")
    slosh.add_argument("--cells", type=int, default=128, metavar="N",
                       help="cells across the compartment (default 128)")
    return parser


def _check_slosh(args):
    c = DEKAT_COMPARTMENT
    if not 0.0 < args.fill < c.height:
        raise InputError(f"--fill = {args.fill:g} m: must lie between 0 and the compartment "
                         f"height {c.height:g} m")
    if not 0.0 < abs(args.roll_amplitude_deg) <= 30.0:
        raise InputError(f"--roll-amplitude-deg = {args.roll_amplitude_deg:g}: must be nonzero "
                         "and at most 30 degrees")
    # The lid is not modelled: refuse a fill whose surface, heeled statically to the amplitude,
    # would already reach it.
    heeled_top = args.fill + 0.5 * c.breadth * math.tan(math.radians(abs(args.roll_amplitude_deg)))
    if heeled_top >= c.height:
        raise InputError(f"--fill = {args.fill:g} m with --roll-amplitude-deg = "
                         f"{args.roll_amplitude_deg:g}: the heeled surface would reach the lid "
                         f"({heeled_top:.2f} m >= {c.height:g} m above the floor); the lid is not "
                         "modelled")
    if args.period is not None and not args.period > 0.0:
        raise InputError(f"--period = {args.period:g} s: must be > 0")
    if args.periods < 6:
        raise InputError(f"--periods = {args.periods}: must be at least 6 (the last 5 are "
                         "analysed after a smooth start)")
    if not 8 <= args.cells <= 100_000:
        raise InputError(f"--cells = {args.cells}: must lie between 8 and 100000")


def _slosh(args):
    _check_slosh(args)
    c = DEKAT_COMPARTMENT
    g = 9.81
    swe_period = swe_first_mode_period(c.breadth, args.fill, g)
    linear_period = linear_first_mode_period(c.breadth, args.fill, g)
    result = forced_roll_run(fill_depth=args.fill,
                             roll_amplitude=math.radians(args.roll_amplitude_deg),
                             period=args.period, n_periods=args.periods, n_cells=args.cells, g=g)
    mn = 1e-6
    print(f"de Kat compartment: breadth {c.breadth:.2f} m, length {c.length:.2f} m, floor "
          f"{-c.floor_z:.2f} m below G; fill {args.fill:.2f} m (h/b = {args.fill / c.breadth:.3f})")
    print(f"first sloshing mode: shallow water {swe_period:.2f} s, linear theory "
          f"{linear_period:.2f} s")
    print(f"forced roll: {args.roll_amplitude_deg:.2f} deg at period {result.period:.2f} s, "
          f"{args.periods} periods, {args.cells} cells")
    print("roll moment of the water, last 5 periods (first harmonic / half peak-to-peak):")
    print(f"  {result.moment_first_harmonic * mn:9.3f} / {result.moment_peak * mn:9.3f} MN m per "
          f"metre of tank")
    print(f"  {result.moment_first_harmonic * c.length * mn:9.1f} / "
          f"{result.moment_peak * c.length * mn:9.1f} MN m for the {c.length:.1f} m compartment")
    print(f"  quasi-static (horizontal surface, wedge if partly dry) first harmonic: "
          f"{result.quasi_static_first_harmonic * mn:.3f} MN m per metre (dynamic / quasi-static "
          f"= {result.moment_first_harmonic / result.quasi_static_first_harmonic:.2f})")
    print(f"steps {result.steps}, largest Courant number {result.max_courant:.3f}, volume "
          f"correction {result.volume_added:+.3e} m3/m "
          f"({100.0 * result.volume_added / result.volume:+.3f} % of the volume)")
    print(f"wall time {result.wall_time:.2f} s for {result.simulated_time:.0f} s simulated "
          f"(real-time factor {result.simulated_time / result.wall_time:.0f})")
    return 0


def main(argv=None):
    logging.basicConfig(level=logging.WARNING, format="sloshroll: %(levelname)s: %(message)s")
    try:
        args = _parser().parse_args(argv)
        if args.command is None:
            _parser().print_help()
            return 0
        return {"slosh": _slosh}[args.command](args)
    except InputError as error:
        print(f"sloshroll: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SloshingError as error:
        # The model cannot follow the motion asked for (e.g. a roll so fast that the water would
        # leave the floor): a consequence of the input, so reported like bad input.
        print(f"sloshroll: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
