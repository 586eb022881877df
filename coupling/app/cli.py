"""The ``sloshroll`` command line.

Start-up: this module imports only the standard library and two light modules (the fluid
models' names, the version string); each command imports what it runs when it runs.

Exit codes: 0 ok, 2 bad input (one line on stderr, no traceback), 1 internal error.
"""
import argparse
import logging
import math
import os
import signal
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

# Only what the parser needs is imported here: every other import is deferred into the command
# handlers, so that `--version` and `--help` answer without loading numpy, numba, scipy, h5py or
# matplotlib (tests/test_cli_startup.py; benchmarks/README.md has the start-up times).
from coupling.dynamics.models import FLUID_MODELS
from coupling.results.provenance import creator

EXIT_BAD_INPUT = 2
FLUID_HELP = (f"fluid model of the case's tanks ({', '.join(FLUID_MODELS)}; default: the "
              "case's); refused for a case without tanks (its flooding spaces take theirs "
              "from the case)")


# 128 + the signal's number, as a shell reports a process stopped by it: SIGINT (Ctrl-C) and
# SIGTERM (kill, batch schedulers at the end of a job's time)
EXIT_INTERRUPTED = 130
# A decay or run that could not go on to its end as modelled (status "failed: ..."): its summary
# and its archive, up to the failure, are still written.
EXIT_RUN_FAILED = 1
EXIT_TERMINATED = 143


class InputError(ValueError):
    """Bad input from the user: reported on one line, exit code 2."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C raises KeyboardInterrupt, so that a run stops the same way
    whichever of the two arrives (its archive closed with status "interrupted")."""


class Interrupted(Exception):
    """A run stopped by SIGINT or SIGTERM: the one line saying what was kept, and the exit
    code."""

    def __init__(self, stop, kept):
        self.code = EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED
        super().__init__(f"{_stopped_by(stop)}: {kept}")


def _stopped_by(stop):
    return ("interrupted (SIGTERM)" if isinstance(stop, Terminated)
            else "interrupted (Ctrl-C, SIGINT)")


@contextmanager
def _stopping_on_signals():
    """SIGTERM handled like Ctrl-C (``Terminated`` raised in the main thread), and any further
    SIGINT or SIGTERM ignored once one has arrived, so that the archive is closed undisturbed;
    the previous handlers are restored after. A signal the process was started with ignored
    (``nohup``, a background job's SIGINT) stays ignored."""
    if threading.current_thread() is not threading.main_thread():
        yield                               # only the main thread may set handlers
        return
    received = []

    def stop(signum, frame):
        if received:
            return
        received.append(signum)
        raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

    expected = {signal.SIGINT: signal.default_int_handler, signal.SIGTERM: signal.SIG_DFL}
    previous = {}
    for signum, default in expected.items():
        if signal.getsignal(signum) is default:
            previous[signum] = signal.signal(signum, stop)
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


@contextmanager
def _logging_above_bars():
    """On a terminal, log records written through tqdm (above a progress bar, which is drawn
    again below them) rather than across it."""
    if not sys.stderr.isatty():
        yield
        return
    from tqdm.contrib.logging import logging_redirect_tqdm
    with logging_redirect_tqdm():
        yield


# What a rerun of each archive-writing command does with the partial archive of a stopped one.
_RESUMES = {"decay": False, "run": False, "rao": True, "survival": True}


def _kept_line(command, output):
    """What a stopped ``command`` kept of its archive ``output`` and how to go on, in words."""
    from coupling.results.archive import PARTIAL_SUFFIX, ArchiveError, read_archive
    from coupling.run.sweep import PERIOD_LAYOUT, SURVIVAL_LAYOUT
    partial = output.with_name(output.name + PARTIAL_SUFFIX)
    data = None
    if partial.is_file():
        try:
            data = read_archive(partial)
        except ArchiveError:
            pass
    again = ("run the same command again (the same -o) to start it" if _RESUMES[command]
             else "run it again to start afresh")
    if data is None:
        return f"the {command} stopped before anything was archived, nothing kept; {again}"
    where = f"in {partial} (complete = 0, status \"interrupted\")"
    variables = data["variables"]
    if not _RESUMES[command]:
        simulated = variables["time"]["values"]
        return (f"the first {simulated[-1] if simulated.size else 0.0:g} s of the {command} are "
                f"kept {where}; plot or export it as it is; a {command} does not resume: run "
                "it again to start afresh")
    unit = "periods" if command == "rao" else "realisations"
    finished = (PERIOD_LAYOUT if command == "rao" else SURVIVAL_LAYOUT).finished
    count = sum(str(status).startswith(finished)
                for status in variables.get("status", {}).get("values", ()))
    return (f"{count} finished {unit} kept {where}; run the same command again (the same -o) "
            "to resume from them")


@contextmanager
def _reporting_stop(command, output):
    """A KeyboardInterrupt (Ctrl-C or SIGTERM) inside turned into ``Interrupted``, its line
    saying what of ``output`` was kept."""
    try:
        yield
    except KeyboardInterrupt as stop:
        raise Interrupted(stop, _kept_line(command, output)) from None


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


def _force_option(command):
    command.add_argument("--force", action="store_true",
                         help="replace an existing file at the output path that is not an "
                              "archive of this command")


def _sweep_options(command, default_output):
    """The archive and the workers of a resumable sweep (rao, survival)."""
    command.add_argument("-o", "--output", metavar="FILE.h5",
                         help=f"archive (default: {default_output}); rerun to resume")
    _force_option(command)
    where = command.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="local worker processes (default: all cores)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="dask.distributed scheduler, e.g. tcp://host:8786")


def _parser():
    parser = _Parser(prog="sloshroll", description="Water sloshing inside a rolling ship.")
    parser.add_argument("--version", action="version", version=creator())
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
    commands.add_parser("cases", help="list the built-in cases")
    decay = commands.add_parser("decay", help="roll decay in calm water of a case, coupled with "
                                              "its tank water; writes an HDF5 archive")
    decay.add_argument("case", metavar="CASE", help="built-in case name or TOML case file")
    decay.add_argument("--fluid", choices=FLUID_MODELS, metavar="MODEL",
                       help=FLUID_HELP)
    decay.add_argument("--roll0-deg", type=_finite, metavar="DEG",
                       help="initial heel, degrees (default: the case's, 10)")
    decay.add_argument("--duration", type=_finite, metavar="S",
                       help="simulated time, s (default: the case's, 300)")
    decay.add_argument("-o", "--output", metavar="FILE.h5",
                       help="archive (default: CASE-MODEL-decay.h5 in the current folder)")
    _force_option(decay)
    run = commands.add_parser("run", help="the case's own scenario (waves or calm) from rest")
    run.add_argument("case", metavar="CASE", help="built-in case name or TOML case file")
    run.add_argument("--fluid", choices=FLUID_MODELS, metavar="MODEL",
                     help=FLUID_HELP)
    run.add_argument("--duration", type=_finite, metavar="S", help="simulated time, s")
    run.add_argument("-o", "--output", metavar="FILE.h5",
                     help="archive (default: CASE-MODEL-run.h5)")
    _force_option(run)
    rao = commands.add_parser("rao", help="regular beam-wave RAO sweep of a case (roll, heave, "
                                          "sway), steady state detected, resumable")
    rao.add_argument("case", metavar="CASE", help="built-in case name or TOML case file")
    rao.add_argument("--fluid", choices=FLUID_MODELS, metavar="MODEL",
                     help=FLUID_HELP)
    rao.add_argument("--periods", default="8:12:0.25", metavar="A:B:STEP",
                     help="wave periods, s: A:B:STEP (inclusive) or a comma list "
                          "(default 8:12:0.25)")
    rao.add_argument("--wave-height", type=_finite, default=None, metavar="M",
                     help="wave height H = 2 zeta_a, m (default: the case's, 2)")
    rao.add_argument("--no-refine", action="store_true",
                     help="do not bisect the period grid around the roll peak")
    _sweep_options(rao, "CASE-MODEL-rao.h5")
    survival = commands.add_parser(
        "survival", help="survivability sweep of a damaged case: N seeded realisations per "
                         "significant wave height, capsize probability and water on deck; "
                         "resumable")
    survival.add_argument("case", metavar="CASE", help="built-in case name (roro-s1, roro-s2, "
                                                       "roro-s3) or TOML case file, with "
                                                       "flooding and a JONSWAP sea")
    survival.add_argument("--hs", default="1:5:0.5", metavar="A:B:STEP",
                          help="significant wave heights, m: A:B:STEP (inclusive) or a comma "
                               "list (default 1:5:0.5)")
    survival.add_argument("--kg", default=None, metavar="A:B:STEP",
                          help="KG of the ship above the keel, m: A:B:STEP (inclusive), a comma "
                               "list or one value; every height and seed at every KG, the roll "
                               "period re-estimated for each (docs/survival.md), and Hs_crit "
                               "against KG; default the case's own KG, no KG axis")
    survival.add_argument("--seeds", type=int, default=10, metavar="N",
                          help="realisations per height: the case's seed and the N - 1 after it "
                               "(default 10)")
    survival.add_argument("--duration", type=_finite, default=3600.0, metavar="S",
                          help="simulated time of every realisation, s (default 3600, one hour "
                               "at full scale)")
    # default None: MSC141_EXPOSURE_S, set in _survival (its module loads numpy and scipy)
    survival.add_argument("--min-exposure", type=_finite, default=None, metavar="S",
                          help="the least time after the damage a realisation must run, s "
                               "(default 1800: MSC.141(76)'s 30 min); a sweep shorter than it "
                               "is refused, one run to a lower minimum is flagged as short")
    survival.add_argument("--msc141", action="store_true",
                          help="the IMO MSC.141(76) model-test protocol: Tp = 4 sqrt(Hs) at every "
                               "height, the ship heeled 1 deg towards the damage at the start, "
                               "and the damage no sooner than three intact roll periods in "
                               "(runs of 30 min after it: give --duration)")
    survival.add_argument("--period-rule", choices=("fixed", "msc141", "stockholm"),
                          default=None,
                          help="how the period follows Hs: the case's peak period at every "
                               "height (fixed), Tp = 4 sqrt(Hs) (msc141), or Tz = 3.13 sqrt(Hs) "
                               "(stockholm); default the case's waves.period_rule")
    _sweep_options(survival, "CASE-survival.h5")
    validate = commands.add_parser("validate", help="run every validation case, write the "
                                                    "figures, print the pass/fail table")
    validate.add_argument("--quick", action="store_true",
                          help="short runs and thin grids (under a minute; the test suite "
                               "runs it)")
    validate.add_argument("-o", "--output", default="validation-output", metavar="DIR",
                          help="folder for archives and figures (default validation-output)")
    validate.add_argument("--workers", type=int, default=None, metavar="N",
                          help="local worker processes for the RAO sweeps (default: all cores)")
    hull = commands.add_parser("hull", help="a built-in hull's hydrostatics table and its GZ "
                                            "curve with free trim (dekat-tanker, vassalos-roro, "
                                            "wigley, box-barge); or a case's: hydrostatics "
                                            "around its loaded draft and the GZ curves of the "
                                            "ship without its tank water, with the water "
                                            "frozen and with it level")
    hull.add_argument("name", metavar="NAME", help="a built-in hull, or a case (built-in name "
                                                   "or TOML file); a built-in hull's name "
                                                   "wins over a case's")
    hull.add_argument("--drafts", metavar="A:B:STEP", help="drafts of the table, m (default: "
                                                          "20 to 120 %% of the design draft; "
                                                          "for a case 60 to 120 %% of the "
                                                          "loaded draft)")
    hull.add_argument("--kg", type=_finite, metavar="M", help="built-in hull: KG above the "
                                                             "keel, m, for the GZ curve "
                                                             "(default: the hull's design "
                                                             "condition)")
    hull.add_argument("--displacement-t", type=_finite, metavar="T",
                      help="built-in hull: displacement, t, for the GZ curve (default: the "
                           "design condition)")
    hull.add_argument("-o", "--output", metavar="FILE.png",
                      help="also draw the hydrostatic curves and the GZ curve(s)")
    damage = commands.add_parser(
        "damage", help="static damage stability of a damaged case: SOLAS 90 final and "
                       "intermediate stages, the Stockholm Agreement's water on deck, the "
                       "static equivalent method (SEM) and the limiting KG")
    damage.add_argument("case", metavar="CASE", help="built-in case name (roro-s1, roro-s2, "
                                                     "roro-s3) or TOML case file with an "
                                                     "opening to the sea")
    damage.add_argument("--kg", type=_finite, metavar="M",
                        help="the ship's own KG above the keel, m (default: the case's "
                             "ship.vcg_m)")
    damage.add_argument("--hs", type=_finite, metavar="M",
                        help="significant wave height for the Stockholm Agreement's water on "
                             "deck, m (default: the case's waves.significant_height_m)")
    damage.add_argument("-o", "--output", metavar="FILE.png",
                        help="also draw the GZ curves and the SEM elevation curve")
    animate = commands.add_parser("animate", help="animate an archive with depth snapshots "
                                                  "(swe1d or swe2d decays and runs, flooding "
                                                  "runs with shallow-water compartments): the "
                                                  "ship's section rolling with its water, each "
                                                  "swe2d deck's depth map beside it, a time "
                                                  "cursor on the roll trace")
    animate.add_argument("archive", metavar="FILE.h5")
    animate.add_argument("-o", "--output", metavar="FILE.gif",
                         help="FILE.gif (Pillow) or FILE.mp4 (needs ffmpeg); default FILE.gif")
    animate.add_argument("--fps", type=_finite, default=10.0, help="frames per second (default 10)")
    animate.add_argument("--every", type=int, default=1, metavar="N",
                         help="use every N-th snapshot (default 1)")
    export = commands.add_parser("export", help="write an archive's records (time series or "
                                                "an RAO table) as CSV with a units header")
    export.add_argument("archive", metavar="FILE.h5")
    export.add_argument("--csv", required=True, metavar="DIR",
                        help="folder for the CSV files (created if missing)")
    plot = commands.add_parser("plot", help="plot an archive (time series or RAOs; for swe1d "
                                            "also the tank water surface, for swe2d tanks and "
                                            "compartments deck depth maps; for flooding runs "
                                            "levels, flows, air pressure and heel) to PNG")
    plot.add_argument("archive", metavar="FILE.h5")
    plot.add_argument("-o", "--output", metavar="FILE.png", help="default: FILE.png")
    plot.add_argument("--times", metavar="T1,T2,...",
                      help="archives with snapshots: times (s) of the surface curves "
                           "(swe1d) or of the deck depth maps (swe2d, one per tank or "
                           "compartment), each at the nearest "
                           "snapshot (default: 4 evenly spaced snapshots)")
    return parser


def _check_slosh(args):
    from coupling.dynamics.forced_tank import DEKAT_COMPARTMENT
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
    from ship.constants import GRAVITY
    from sloshing.periods import linear_first_mode_period, swe_first_mode_period
    from coupling.dynamics.forced_tank import DEKAT_COMPARTMENT, forced_roll_run
    _check_slosh(args)
    c = DEKAT_COMPARTMENT
    g = GRAVITY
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
          f"correction {result.volume_added:+.3e} m3/m (+ given back, - taken)")
    from coupling.dynamics.trust import Trust
    # the fraction every summary gives (docs/archives.md), held to its limit
    print("\n".join(line.strip() for line in
                    Trust(abs(result.volume_added) / result.volume).summary_lines()))
    print(f"wall time {result.wall_time:.2f} s for {result.simulated_time:.0f} s simulated "
          f"(real-time factor {result.simulated_time / result.wall_time:.0f})")
    return 0


def _checked_fluid(args, case):
    """Refuse (InputError) --fluid for a case without tanks: their model is the only one it
    sets (a flooding space takes its own from the case)."""
    from coupling.case import fluid_option_error
    if args.fluid is not None and fluid_option_error(case):
        raise InputError(fluid_option_error(case))


def _case_for(args, section):
    from coupling.case import CaseError, load_case, with_overrides
    case = load_case(args.case)
    _checked_fluid(args, case)
    changes = {"fluid__model": args.fluid, f"{section}__duration_s": args.duration}
    if section == "decay":
        changes["decay__roll0_deg"] = args.roll0_deg
    try:
        return with_overrides(case, **changes)
    except CaseError as error:
        # Name the flag rather than the case field it overrides.
        text = str(error)
        for flag, field in (("--duration", f"{section}.duration_s"),
                            ("--roll0-deg", "decay.roll0_deg")):
            text = text.replace(field, flag)
        raise CaseError(text) from None


class _LineProgress:
    """Progress for a stderr that is not a terminal (a log file, a pipe): a plain line at every
    tenth of the way, no carriage returns."""

    def __init__(self, total, unit, desc):
        self.total, self.unit, self.desc = total, unit, desc
        self.n = 0
        self._reported = 0
        self._counted = total          # the total the tenths are counted against

    def refresh(self):
        if not self.total:
            return
        if self.total != self._counted:
            # a sweep that refines its grid adds points: say so, and count the tenths of the
            # new total from where the work stands
            print(f"sloshroll: {self.desc}: {self.total - self._counted:+g} {self.unit} "
                  f"(refined), {self.total:g} in all", file=sys.stderr, flush=True)
            self._counted = self.total
            self._reported = int(10 * self.n / self.total)
        tenth = int(10 * self.n / self.total)
        if tenth > self._reported:
            self._reported = tenth
            print(f"sloshroll: {self.desc}: {10 * tenth} % ({self.n:g} of {self.total:g} "
                  f"{self.unit})", file=sys.stderr, flush=True)

    def update(self, count):
        self.n += count
        self.refresh()

    def close(self):
        pass


def _bar(total, unit, desc, **options):
    """A tqdm bar on a terminal's stderr, else ``_LineProgress``."""
    if not sys.stderr.isatty():
        return _LineProgress(total, unit, desc)
    from tqdm import tqdm
    return tqdm(total=total, unit=unit, desc=desc, leave=False, file=sys.stderr, **options)


def _sweep_bar(total, unit, desc):
    """A bar over a sweep's points and its ``progress(done, total)`` for ``run_sweep`` (the
    total grows when the sweep refines its grid)."""
    bar = _bar(total, unit, desc)

    def progress(done, new_total):
        bar.total = new_total
        bar.n = done
        bar.refresh()

    return bar, progress


def _progress_bar(total_seconds, label):
    """Progress over simulated seconds (a bar shown for runs of more than a few seconds)."""
    bar = _bar(round(total_seconds), "sim s", label, mininterval=0.5, delay=2.0)
    state = {"done": 0}

    def update(fraction):
        now = int(fraction * round(total_seconds))
        if now > state["done"]:
            bar.update(now - state["done"])
            state["done"] = now
    return bar, update


def _output_path(args, case, suffix):
    from coupling.case import models_tag
    if args.output:
        return Path(args.output)
    return Path(f"{case.name}-{models_tag(case)}-{suffix}.h5")


def _checked_output(args, output, command):
    """Refuse (InputError) an ``output`` path that is the case file read, or an existing file
    that is not an archive of ``command`` (unless --force): the archive would replace it."""
    from coupling.results.archive import archive_scenario
    case_file = Path(args.case)
    if case_file.is_file() and output.exists() and case_file.samefile(output):
        raise InputError(f"-o {output}: is the case file this command reads; give the "
                         "archive another name")
    if not output.exists() or output.is_dir():
        return                          # the archive writer names a folder in one line
    held = archive_scenario(output)
    if held == command or getattr(args, "force", False):
        return
    what = ("not a sloshroll archive" if held is None else
            f"a sloshroll {held} archive" if held else "a sloshroll archive of another kind")
    raise InputError(f"-o {output}: exists and is {what}, not a {command} archive: give "
                     "another name, or --force to replace it")


def _timed(args, section, runner):
    """Load the case with the flags applied, run ``runner(case, output, progress)`` under a
    progress bar; returns (case, output, result, wall time s)."""
    from coupling.case import models_tag
    case = _case_for(args, section)
    output = _output_path(args, case, section)
    _checked_output(args, output, section)
    duration = getattr(case, section).duration_s
    bar, update = _progress_bar(duration, f"{case.name} {section} ({models_tag(case)})")
    start = time.perf_counter()
    try:
        with _reporting_stop(section, output):
            result = runner(case, output, update)
    finally:
        bar.close()
    return case, output, result, time.perf_counter() - start


def _decay(args):
    from coupling.case import water_models
    from coupling.run.analysis import amplitude_after_cycles
    from coupling.run.scenario import run_decay
    case, output, result, wall = _timed(args, "decay", run_decay)
    history = result.history
    print(f"{case.name}: roll decay from {case.decay.roll0_deg:g} deg, water: "
          f"{water_models(case)}, {history.time[-1]:.6g} s simulated, status: {result.status}")
    for tank in case.tanks:
        print(f"  tank {tank.breadth_m:g} m x {tank.length_m:g} m, fill {tank.fill_depth_m:g} m "
              f"(h/b = {tank.fill_depth_m / tank.breadth_m:.3f}, "
              f"{tank.volume_m3:,.0f} m3)")
    print(f"  mooring: {result.mooring}")
    decay = result.decay
    if decay is None:
        print(f"  decay analysis: not possible ({result.decay_error})")
    else:
        periods = ", ".join(f"{p:.2f}" for p in decay.periods[:5])
        print(f"  period of the first two cycles {decay.first_period:.3f} s (cycles: {periods} "
              f"s; mean over all {decay.periods.size}: {decay.period:.3f} s)")
        if decay.mean_heel:
            print(f"  analysed about the final mean heel {math.degrees(decay.mean_heel):+.3f} "
                  "deg (+ starboard down)")
        print(f"  decrement fit dphi = a phi_m + b phi_m^2: a = {decay.a:.4f}, b = "
              f"{decay.b:.4f} /rad (zeta = {decay.damping_ratio:.4f}); p-q form (deg): p = "
              f"{decay.p:.4f}, q = {decay.q_per_degree:.5f} /deg")
        damping = result.roll_damping
        if damping is not None:
            from coupling.run.analysis import EQUIVALENT_DAMPING_AMPLITUDE_DEG
            print(f"  roll damping for I + A44 = {damping['inertia']:.4g} kg m2: B1 = "
                  f"{damping['B1']:.4g} N m s/rad, B2 = {damping['B2']:.4g} N m s2/rad2, "
                  f"equivalent linear B44 = {damping['Be']:.4g} N m s/rad at "
                  f"{EQUIVALENT_DAMPING_AMPLITUDE_DEG:g} deg")
        if decay.negative_damping:
            print("  NOTE: negative damping in the fit (a or b < 0): the decay is not that of "
                  "one damped mode (beats, energy handed back by the water); read a and b with "
                  "care")
        print(f"  amplitude after two cycles: {math.degrees(amplitude_after_cycles(decay)):.2f} "
              "deg")
    for line in _energy_lines(result, case, calm=True):
        print(line)
    if result.trust.bodies:
        # every tank and compartment with its model and scheme, and the figure it is held to
        print("\n".join(result.trust.summary_lines()))
    print(f"  archive: {output}  (wall time {wall:.1f} s, real-time factor "
          f"{history.time[-1] / wall:.0f})")
    return _run_exit_code(result.status)


def _run_exit_code(status):
    """0 for a run that went to its end or to a capsize (flagged or not), ``EXIT_RUN_FAILED``
    for one that could not go on (its status says why: the flooding stopped, the hull left its
    hydrostatic range, a non-finite state)."""
    return 0 if status.startswith(("done", "capsized")) else EXIT_RUN_FAILED


def _energy_lines(result, case, calm):
    """The energy budget of a run: where the energy of the start (and the waves' work, and the
    flood water's fall from a calm sea) went; one line saying why when it is not given."""
    from coupling.run.analysis import (FLOOD_WATER_SHARE, WATER_ENERGY, energy_booking,
                                       energy_budget)
    if case.ship_fixed:
        return []                   # a rig: no ship dynamics to budget
    booking = energy_booking(case, calm)
    if booking not in ("water", "dry", "inflow"):
        return [f"  energy budget: {booking}"]
    budget = energy_budget(result.history, booking)
    if budget is None:
        return []
    supplied = budget["initial"] + budget["wave_work"] + budget.get("inflow", 0.0)
    if not supplied > 0.0:
        return []

    def share(value):
        return f"{value:.4g} J ({100.0 * value / supplied:.1f} %)"

    waves = f" plus the waves' work {budget['wave_work']:.4g} J" if budget["wave_work"] else ""
    model = case.fluid.model if case.tanks else ""
    if booking == "dry":
        return [f"  energy budget: start {budget['initial']:.4g} J{waves}; taken out by the "
                f"ship's damping {share(budget['ship_damping'])}; left "
                f"{share(budget['final'])}; no water on board (the integration's own "
                f"residual {budget['water']:.3g} J)"]
    if booking == "inflow":
        return [f"  energy budget: start {budget['initial']:.4g} J{waves} plus "
                f"{budget['inflow']:.4g} J released by the flood water falling in from the "
                f"calm sea's surface; taken out by the ship's damping "
                f"{share(budget['ship_damping'])}, by the flood water ({FLOOD_WATER_SHARE}) "
                f"{share(budget['water'])}; left in the ship's motion and heel "
                f"{share(budget['final'])}"]
    why = f" ({WATER_ENERGY[model][0]})" if model in WATER_ENERGY else ""
    lines = [f"  energy budget: start {budget['initial']:.4g} J{waves}; taken out by the ship's "
             f"damping {share(budget['ship_damping'])}, by the water{why} "
             f"{share(budget['water'])}; left {share(budget['final'])}"]
    if model in WATER_ENERGY:
        lines.append(f"  left out of the {model} water's energy: {WATER_ENERGY[model][1]}")
    return lines


def _run_scenario(args):
    from coupling.case import water_models
    from coupling.run.scenario import run_scenario
    case, output, result, wall = _timed(args, "run", run_scenario)
    history = result.history
    roll = history.state[:, 2]
    sea = {"none": "calm water", "regular": "regular waves",
           "jonswap": "JONSWAP waves"}[case.waves.kind]
    print(f"{case.name}: {sea}, water: {water_models(case)}, {history.time[-1]:.6g} s "
          f"simulated, status: {result.status}")
    if case.waves.kind != "none" and not case.ship_fixed:
        from coupling.run.build import sea_of
        print(f"  sea: {sea_of(case).description}")
    if result.mooring:
        print(f"  mooring: {result.mooring}")
    print(f"  largest roll {math.degrees(abs(roll).max()):.2f} deg, largest heave "
          f"{abs(history.state[:, 1]).max():.3f} m")
    if result.statistics is not None:
        wave, roll_stats, heave = (result.statistics[k] for k in ("wave", "roll", "heave"))
        print(f"  irregular sea, from t = {wave.start:.0f} s: measured Hs "
              f"{wave.significant_height:.2f} m (4 sqrt(m0)); significant amplitude (2 sqrt(m0)) "
              f"roll {roll_stats.significant_amplitude:.2f} deg, heave "
              f"{heave.significant_amplitude:.3f} m; largest roll {roll_stats.maximum:.2f} deg, "
              f"heave {heave.maximum:.3f} m")
    elif result.statistics_error:
        print(f"  irregular-sea statistics: {result.statistics_error}")
    if result.trust.bodies:
        print("\n".join(result.trust.summary_lines()))
    if case.floods:
        fixed = " (ship held fixed)" if case.ship_fixed else ""
        print(f"  flooding{fixed}: final heel {math.degrees(roll[-1]):.3f} deg (+ starboard "
              f"down), heave {history.state[-1, 1]:.4f} m, water on board "
              f"{history.fluid_volume[-1]:.4f} m3")
        if result.pressed_up:
            print(f"  pressed up: {result.pressed_up}")
        if output is not None and output.exists():
            from coupling.results.archive import read_archive
            data = read_archive(output)["variables"]
            if "trim" in data:
                print(f"    final trim {math.degrees(data['trim']['values'][-1]):+.3f} deg (+ bow "
                      "down, quasi-static)")
            for k, name in enumerate(data["compartment"]["values"]):
                volume = data['compartment_volume']['values'][-1, k]
                if data["compartment_pressed_up"]["values"][-1, k]:
                    top = data["compartment_top_pressure"]["values"][-1, k]
                    print(f"    {name}: {volume:.4f} m3, pressed up (full), water at "
                          f"{top * 1e-3:.3f} kPa gauge at its top")
                    continue
                print(f"    {name}: {volume:.4f} m3, level "
                      f"{data['compartment_level']['values'][-1, k]:+.4f} m above calm water, "
                      f"air {data['air_pressure']['values'][-1, k] * 1e-3:.3f} kPa gauge")
    if result.outcomes is not None:
        print("\n".join(outcome_lines(result.outcomes, case)))
    for line in _energy_lines(result, case, calm=case.waves.kind == "none"):
        print(line)
    print(f"  archive: {output}  (wall time {wall:.1f} s)")
    return _run_exit_code(result.status)


def _listed(names):
    """Names in words: "a", "a and b", "a, b and c"."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def outcome_lines(o, case):
    """Summary lines of a flooding run's outcomes (coupling.survival.outcomes), the water on
    deck and in the other spaces under the names of the compartments that hold it (``case``'s,
    by role: ``coupling.case.is_deck``); what a case has no space for is left out."""
    from coupling.case import is_deck
    from coupling.survival.outcomes import MSC141_EXPOSURE_S
    decks = [c.name for c in case.compartments if is_deck(c)]
    others = [c.name for c in case.compartments if not is_deck(c)]
    on_deck = f"water on deck ({_listed(decks)})" if decks else ""
    side = {1: "to starboard", -1: "to port"}.get(o["capsize_heel_sign"], "")
    towards = ("" if math.isnan(o["capsize_towards_damage"]) else
               ", towards the damage" if o["capsize_towards_damage"] else ", away from the damage")
    before = (f"; {on_deck} over the last 60 s before: mean height "
              f"{o['deck_water_height_before_capsize_m']:.3f} m" if decks else "")
    fate = (f"CAPSIZED {side}{towards} ({o['capsize_rule']}) at t = {o['capsize_time_s']:.1f} s, "
            f"{o['time_to_capsize_s']:.1f} s after the damage (t = {o['damage_time_s']:g} s)"
            f"{before}"
            if o["capsized"] else f"survived {o['exposure_after_damage_s']:g} s after the "
            f"damage (t = {o['damage_time_s']:g} s)")
    short = o.get("short_exposure", "none")
    warning = [f"  SHORT EXPOSURE: {short}, so surviving it is no verdict; give --duration "
               f"{o['damage_time_s'] + MSC141_EXPOSURE_S:g} or more"] if short != "none" else []
    window = [f"{on_deck}, asymptotic mean height {o['deck_water_height_asymptotic_m']:.3f} m"
              ] if decks else []
    window.append(f"mean heel {o['mean_heel_deg']:+.2f} deg (+ starboard down)")
    water = [f"{on_deck}: largest {o['deck_water_volume_max_m3']:.1f} m3, at the end "
             f"{o['deck_water_volume_final_m3']:.1f} m3"] if decks else []
    if others:
        water.append(f"water in {_listed(others)} at the end "
                     f"{o['hold_water_volume_final_m3']:.1f} m3")
    water.append(f"largest roll {o['roll_max_deg']:.2f} deg")
    return [f"  outcome: {fate}", *warning,
            f"    over {o['outcome_window_start_s']:.0f}-{o['outcome_window_end_s']:.0f} s: "
            + "; ".join(window),
            "    " + "; ".join(water)]


def _grid(text, option, what, unit, low, high):
    """Values of a grid option: A:B:STEP (inclusive) or a comma list, each in [low, high]."""
    try:
        if ":" in text:
            start, stop, step = (float(x) for x in text.split(":"))
            if not (step > 0 and stop >= start > 0):
                raise ValueError
            count = int(math.floor((stop - start) / step + 1e-9)) + 1
            values = [round(start + i * step, 9) for i in range(count)]
        else:
            values = [float(x) for x in text.split(",")]
    except ValueError:
        raise InputError(f"{option} = {text!r}: must be A:B:STEP with 0 < A <= B and STEP > 0, "
                         f"or a comma list of {what} in {unit}") from None
    if not values or not all(math.isfinite(v) and low <= v <= high for v in values):
        raise InputError(f"{option} = {text!r}: every value must lie between {low:g} and "
                         f"{high:g} {unit}")
    if len(values) > 2000:
        raise InputError(f"{option} = {text!r}: {len(values)} values, at most 2000")
    return values


def _cores():
    """The processor cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _check_workers(workers):
    """--workers: None (all cores) or 1 up to the cores of this machine; InputError else. A
    sweep's points are computation only: workers beyond the cores would share them, each
    point slower, no sweep sooner."""
    if workers is None:
        return
    if workers < 1:
        raise InputError(f"--workers = {workers}: must be >= 1")
    if workers > _cores():
        raise InputError(f"--workers = {workers}: at most {_cores()}, the processor cores "
                         "this process may use (more workers would only share them); leave "
                         "it out for all of them, or give --scheduler for a cluster")


def _periods(text):
    return _grid(text, "--periods", "periods", "s", 0.5, 60.0)


def _sweep_speed(output):
    """", N workers, speed-up S, parallel efficiency E" from a finished sweep's archive
    (its timing attributes, docs/archives.md); "" if the archive has none."""
    from coupling.results.archive import read_archive
    attributes = read_archive(output)["attributes"]
    if "parallel_efficiency" not in attributes:
        return ""
    workers = int(attributes["workers"])
    return (f", {workers} worker{'s' if workers != 1 else ''}, speed-up "
            f"{attributes['speed_up']:.2f}, parallel efficiency "
            f"{attributes['parallel_efficiency']:.2f}")


def _rao(args):
    from coupling.case import load_case, models_tag, tank_fluid_model, water_models, with_overrides
    from coupling.run.rao import SWEEP_VARIABLES, rao_point_function
    from coupling.run.sweep import run_sweep
    periods = _periods(args.periods)
    if args.wave_height is not None and not args.wave_height > 0:
        raise InputError(f"--wave-height = {args.wave_height:g} m: must be > 0")
    case = load_case(args.case)
    _checked_fluid(args, case)
    from coupling.case import BREAKING_STEEPNESS, breaking_period, steepness
    height = case.waves.height_m if args.wave_height is None else args.wave_height
    if steepness(height, min(periods)) > BREAKING_STEEPNESS:
        raise InputError(f"--periods = {args.periods!r}: at {min(periods):g} s the {height:g} m "
                         f"wave would be steeper than breaking (H/lambda = "
                         f"{steepness(height, min(periods)):.3f} > 1/7); the shortest period for "
                         f"that height is {breaking_period(height):.2f} s")
    # The sweep sets every point's period; the case's own wave period only has to be valid.
    period = min(periods) if steepness(height, case.waves.period_s) > BREAKING_STEEPNESS \
        else None
    case = with_overrides(case, fluid__model=args.fluid, waves__height_m=args.wave_height,
                          waves__period_s=period)
    _check_workers(args.workers)
    output = _output_path(args, case, "rao")
    _checked_output(args, output, "rao")
    _check_rao_height(output, case.waves.height_m)
    from coupling.run.build import warn_panel_resolution
    warn_panel_resolution(case, periods)            # once for the sweep, its points do not
    bar, progress = _sweep_bar(len(periods), "periods", f"{case.name} RAO ({models_tag(case)})")

    start = time.perf_counter()
    try:
        with _reporting_stop("rao", output):
            rows = run_sweep(rao_point_function(case, case.waves.height_m), periods, output,
                             variables=SWEEP_VARIABLES, case=case.to_toml(),
                             fluid_model=tank_fluid_model(case),
                             sequence_start=case.fluid.sequence_start,
                             attributes={"scenario": "rao",
                                         "wave_height_m": float(case.waves.height_m),
                                         "water_models": water_models(case)},
                             workers=args.workers, scheduler=args.scheduler,
                             refine_variable=None if args.no_refine else "roll_rao_deg_per_m",
                             progress=progress)
    finally:
        bar.close()
    wall = time.perf_counter() - start
    print(f"{case.name}: RAOs in regular beam waves H = {case.waves.height_m:g} m, water: "
          f"{water_models(case)}, {len(rows)} periods ({wall:.0f} s wall{_sweep_speed(output)})")
    print(f"  {'period s':>8s} {'roll deg/m':>10s} {'roll/slope':>10s} {'heave m/m':>9s} "
          f"{'H/lambda':>8s} {'vol. corr. %':>12s}  status")
    # only Glimm water has a volume correction: for any other it is not applicable
    glimm = bool(case.tanks) and case.fluid.model in ("swe1d", "swe2d") \
        and case.fluid.scheme == "glimm"
    for row in rows:
        print(rao_row_line(row, glimm))
    print(f"  archive: {output}")
    return 0


def _check_rao_height(output, height):
    """InputError when the RAO archive at ``output`` (finished or partial) was swept at another
    wave height than ``height`` (m): a rerun resumes its archive, and only at its height."""
    from coupling.results.archive import (PARTIAL_SUFFIX, ArchiveError, archive_scenario,
                                          read_archive)
    for path in (output.with_name(output.name + PARTIAL_SUFFIX), output):
        if not path.is_file() or archive_scenario(path) != "rao":
            continue
        try:
            archived = read_archive(path)["attributes"].get("wave_height_m")
        except ArchiveError:
            continue
        if archived is not None and round(float(archived), 9) != round(float(height), 9):
            raise InputError(f"--wave-height = {height:g} m: {path} holds an RAO sweep at wave "
                             f"height {float(archived):g} m; a rerun resumes its archive at its "
                             f"own height: give --wave-height {float(archived):g} to resume it, "
                             "or another -o for the new height")


def rao_row_line(row, glimm):
    """One row of the RAO table; its volume correction "n/a" unless the water is Glimm's
    (``glimm``), the only scheme with one."""
    correction = f"{100 * row['volume_correction']:12.2f}" if glimm else f"{'n/a':>12s}"
    return (f"  {row['period']:8.3f} {row['roll_rao_deg_per_m']:10.3f} "
            f"{row['roll_rao_per_slope']:10.3f} {row['heave_rao']:9.3f} "
            f"{row['steepness']:8.4f} {correction}  {row['status']}")


def _kg_cases(text, case):
    """The --kg grid as {KG m: the case at that KG} (``coupling.run.survival.case_at_kg``);
    InputError unless every KG lies above the keel, below the deck and leaves the intact ship
    a positive GM."""
    from coupling.case import CaseError
    from coupling.run.survival import case_at_kg
    kgs = _grid(text, "--kg", "KG values above the keel", "m", 0.01, case.ship.depth_m)
    cases = {}
    for kg in kgs:
        try:
            cases[kg] = case_at_kg(case, kg)
        except CaseError as error:
            # name the flag rather than the case field it sets
            reason = str(error).replace(f"ship.vcg_m = {kg:g} m: ", "")
            raise InputError(f"--kg = {text!r}: at KG {kg:g} m {reason}") from None
    return cases


def _survival(args):
    from coupling.case import damage_time, load_case, with_overrides
    from coupling.survival.outcomes import MSC141_EXPOSURE_S, short_exposure
    from coupling.run.survival import case_at_kg, msc141_case, run_survival
    from coupling.survival.statistics import critical_height, limiting_kg, limiting_kg_table
    from coupling.survival.summary import per_kg, summarise, summary_table
    if args.min_exposure is None:
        args.min_exposure = MSC141_EXPOSURE_S
    heights = _grid(args.hs, "--hs", "significant wave heights", "m", 0.01, 30.0)
    if not 1 <= args.seeds <= 10_000:
        raise InputError(f"--seeds = {args.seeds}: must lie in 1..10000")
    _check_workers(args.workers)
    case = load_case(args.case)
    if not case.floods or not case.openings or case.ship_fixed:
        raise InputError(f"case {case.name!r}: a survival sweep needs a free ship with "
                         "compartments and openings ([[compartments]], [[openings]])")
    kg_cases = None if args.kg is None else _kg_cases(args.kg, case)
    if args.msc141:
        if args.period_rule not in (None, "msc141"):
            raise InputError(f"--period-rule = {args.period_rule}: --msc141 takes Tp = 4 "
                             "sqrt(Hs); give one or the other")
        # with a KG axis, settled for the longest roll period of its ships: one damage time
        case = msc141_case(case, None if kg_cases is None else
                           max(c.ship.roll_period_s for c in kg_cases.values()))
    elif args.period_rule is not None:
        case = with_overrides(case, waves__period_rule=args.period_rule)
    if case.waves.kind != "jonswap":
        raise InputError(f"case {case.name!r}: waves.kind = {case.waves.kind!r}; a survival "
                         "sweep needs a JONSWAP sea (waves.kind = \"jonswap\")")
    if not args.duration > damage_time(case):
        raise InputError(f"--duration = {args.duration:g} s: must exceed the damage time, "
                         f"{damage_time(case):g} s")
    if not args.min_exposure >= 0.0:
        raise InputError(f"--min-exposure = {args.min_exposure:g} s: must be >= 0")
    exposure = args.duration - damage_time(case)
    if exposure < args.min_exposure:
        source = (" a survival verdict needs (MSC.141(76): 30 min)"
                  if args.min_exposure == MSC141_EXPOSURE_S else " of --min-exposure")
        raise InputError(f"--duration = {args.duration:g} s: {exposure:g} s after the damage at "
                         f"{damage_time(case):g} s, under the {args.min_exposure:g} s{source}; "
                         "give --duration "
                         f"{damage_time(case) + args.min_exposure:g} or more, or --min-exposure "
                         "S to accept less")
    output = Path(args.output) if args.output else Path(f"{case.name}-survival.h5")
    _checked_output(args, output, "survival")
    kgs = None if kg_cases is None else list(kg_cases)
    bar, progress = _sweep_bar(len(heights) * args.seeds * (1 if kgs is None else len(kgs)),
                               "runs", f"{case.name} survival")

    start = time.perf_counter()
    try:
        with _reporting_stop("survival", output):
            rows = run_survival(case, heights, args.seeds, args.duration, output, kgs=kgs,
                                workers=args.workers, scheduler=args.scheduler,
                                progress=progress, minimum_exposure=args.min_exposure)
    finally:
        bar.close()
    wall = time.perf_counter() - start
    periods = {"fixed": f"Tp {case.waves.peak_period_s:.3g} s",
               "msc141": "Tp = 4 sqrt(Hs) (MSC.141(76))",
               "stockholm": "Tz = 3.13 sqrt(Hs) (Stockholm Agreement)"}[case.waves.period_rule]
    heel = (f", started heeled {case.run.initial_roll_deg:+g} deg"
            if case.run.initial_roll_deg else "")
    at_kgs = "" if kgs is None else f" over {len({r['kg_m'] for r in rows})} KGs"
    print(f"{case.name}: survivability in JONSWAP beam seas ({periods}, gamma "
          f"{case.waves.gamma:g}){heel}, {len(rows)} realisations of {args.duration:g} s"
          f"{at_kgs}, the damage at {damage_time(case):g} s ({wall:.0f} s wall"
          f"{_sweep_speed(output)})")
    short = short_exposure(exposure)
    if short:
        print(f"  SHORT EXPOSURE (--min-exposure {args.min_exposure:g}): {short}; the survived "
              "fractions below are no survival verdict")
    note = ("  deck water: the asymptotic mean height of water on deck (all realisations; a "
            "capsized one's up to its capsize); t capsize: mean time from the damage to the "
            "capsize of those that capsized")
    if kgs is None:
        print("\n".join(summary_table(summarise(rows))))
        print(note)
        print(f"  {critical_height(rows).describe()}, within {exposure:g} s after the damage")
    else:
        curve = limiting_kg(rows)
        for (kg, group), (_, fit) in zip(per_kg(rows), curve):
            # a KG of an earlier run of the same archive may lie outside this --kg grid
            at_kg = kg_cases[kg] if kg in kg_cases else case_at_kg(case, kg)
            own = ", the case's own" if kg == case.ship.vcg_m else ""
            print(f"  KG {kg:.2f} m (intact roll period {at_kg.ship.roll_period_s:.2f} s{own}):")
            print("\n".join(summary_table(summarise(group))))
            print(f"  {fit.describe()}")
        print(note)
        print(f"  limiting KG: Hs_crit (50 % capsize within {exposure:g} s after the damage) "
              "against KG")
        print("\n".join(limiting_kg_table(curve)))
    print(f"  archive: {output}")
    return 0


def _validate(args):
    from coupling.validation.suite import validate
    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"-o {args.output}: exists and is not a folder")
    _check_workers(args.workers)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"-o {args.output}: cannot create the folder ({error.strerror})") \
            from None
    start = time.perf_counter()
    try:
        checks = validate(folder, quick=args.quick, workers=args.workers)
    except KeyboardInterrupt as stop:
        raise Interrupted(stop, f"the archives and figures finished so far are in {folder}/; "
                                "run validate again with the same -o: its RAO sweeps resume "
                                "from their archives") from None
    wall = time.perf_counter() - start
    width = max(len(c.observation) for c in checks)
    print(f"validation ({'quick' if args.quick else 'full'}), {wall:.0f} s; figures and "
          f"archives in {folder}/")
    print(f"{'observation':{width}s}  {'the runs give':s}")
    for check in checks:
        print(f"{check.observation:{width}s}  {check.measured}  [{check.verdict}]")
    passed = sum(c.passed for c in checks)
    known = sum((not c.passed) and bool(c.known) for c in checks)
    unexpected = len(checks) - passed - known
    print(f"{passed} passed, {known} known failures, {unexpected} unexpected failures")
    return 0 if unexpected == 0 else 1


def _hull(args):
    """``hull NAME``: a built-in hull (its name wins), else a case (built-in or TOML file)."""
    from ship import HullError
    from coupling.case import builtin_cases, load_case
    import numpy as np
    from ship import builtin_hull, builtin_hulls
    from coupling.app.hull_report import (CaseReportError, case_lines, case_report,
                                          hull_report, plot_case_report, plot_report,
                                          report_lines)
    drafts = None
    if args.drafts is not None:
        try:
            start, stop, step = (float(x) for x in args.drafts.split(":"))
            if not (step > 0 and stop >= start > 0):
                raise ValueError
        except ValueError:
            raise InputError(f"--drafts = {args.drafts!r}: must be A:B:STEP (m) with "
                             "0 < A <= B and STEP > 0") from None
        drafts = np.arange(start, stop + 0.5 * step, step)
    if args.name in builtin_hulls():
        if (args.kg is None) != (args.displacement_t is None):
            raise InputError("--kg and --displacement-t: give both, or neither for the design "
                             "condition")
        if args.kg is not None and not (args.kg > 0 and args.displacement_t > 0):
            raise InputError(f"--kg = {args.kg:g} m, --displacement-t = "
                             f"{args.displacement_t:g} t: both must be > 0")
        if args.kg is not None:
            depth = builtin_hull(args.name).depth
            if not args.kg < depth:
                raise InputError(f"--kg = {args.kg:g} m: the centre of gravity must lie below "
                                 f"the deck, KG < D = {depth:g} m (the {args.name} hull's "
                                 "depth)")
        try:
            report = hull_report(args.name, drafts, args.kg, None if args.displacement_t is None
                                 else 1e3 * args.displacement_t)
        except HullError as error:
            raise InputError(str(error)) from None
        lines, plot = report_lines(report), plot_report
    else:
        if args.kg is not None or args.displacement_t is not None:
            raise InputError(f"--kg / --displacement-t with NAME = {args.name!r}: only for a "
                             f"built-in hull ({', '.join(builtin_hulls())}); a case gives its "
                             "ship's mass and KG (ship.mass_kg, ship.vcg_m)")
        if not Path(args.name).suffix and not Path(args.name).exists() \
                and args.name not in builtin_cases():
            raise InputError(f"builtin hull = {args.name!r}: unknown, known are "
                             f"{', '.join(builtin_hulls())}; nor is it a built-in case "
                             f"({', '.join(builtin_cases())}) or a case file")
        case = load_case(args.name)
        try:
            report = case_report(case, drafts)
        except CaseReportError as error:
            raise InputError(str(error)) from None
        lines, plot = case_lines(report), plot_case_report
    if not report["table"]:
        raise InputError(f"--drafts = {args.drafts!r}: no draft between the keel and the deck "
                         f"({report['hull'].depth:g} m)")
    print("\n".join(lines))
    _write_figure(plot, report, _figure_output(args.output))
    return 0


def _figure_output(text):
    """The figure's path of ``-o text`` (None without one), its folder checked before any
    work is done."""
    if not text:
        return None
    output = Path(text)
    if not output.parent.is_dir():
        raise InputError(f"-o {text}: folder {output.parent} does not exist (the figure's "
                         "folder must exist)")
    return output


def _write_figure(plot, report, output):
    """``plot(report, output)`` when there is an ``output``, a failure in one line."""
    if output is None:
        return
    try:
        plot(report, output)
    except (OSError, ValueError) as error:
        raise InputError(f"-o {output}: cannot write the figure ({error})") from None
    print(f"figure: {output}")


def _damage(args):
    """``damage CASE``: the static damage stability report of a damaged case."""
    from coupling.case import load_case
    from coupling.app.damage_report import (DamageReportError, damage_lines, damage_report,
                                            plot_damage_report)
    if args.hs is not None and not args.hs >= 0.0:
        raise InputError(f"--hs = {args.hs:g} m: must be >= 0 (a significant wave height)")
    output = _figure_output(args.output)
    case = load_case(args.case)
    try:
        report = damage_report(case, kg=args.kg, hs=args.hs)
    except DamageReportError as error:
        raise InputError(str(error)) from None
    print("\n".join(damage_lines(report)))
    _write_figure(plot_damage_report, report, output)
    return 0


def _archive_argument(text):
    """The FILE.h5 argument as a Path; InputError unless it names an existing file."""
    from coupling.results.archive import PARTIAL_SUFFIX
    source = Path(text)
    if source.is_dir():
        raise InputError(f"archive {str(source)!r}: is a folder, not a file")
    partial = source.with_name(source.name + PARTIAL_SUFFIX)
    if not source.is_file() and partial.is_file():
        raise InputError(f"archive {str(source)!r}: not there, but {str(partial)!r} is: the "
                         "run is unfinished (still running, or stopped or failed before its "
                         "end); give that name to read what it holds so far")
    if not source.is_file():
        raise InputError(f"archive {str(source)!r}: no such file")
    return source


def _output_argument(text, source, suffix):
    """The -o argument (default: the archive's name with ``suffix``); InputError unless its
    folder exists."""
    output = Path(text) if text else source.with_suffix(suffix)
    if not output.parent.is_dir():
        raise InputError(f"-o {text}: folder {output.parent} does not exist")
    return output


def _animate(args):
    from coupling.views.animation import AnimationError, animate_archive
    source = _archive_argument(args.archive)
    output = _output_argument(args.output, source, ".gif")
    try:
        frames = animate_archive(source, output, fps=args.fps, every=args.every)
    except AnimationError as error:
        raise InputError(str(error)) from None
    except OSError as error:
        raise InputError(f"-o {output}: cannot write ({error.strerror or error})") from None
    print(f"animation: {output} ({frames} frames at {args.fps:g} per second)")
    return 0


def _export(args):
    from coupling.views.export import export_csv
    source = _archive_argument(args.archive)
    folder = Path(args.csv)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"--csv {args.csv}: exists and is not a folder")
    try:
        written = export_csv(source, folder)
    except OSError as error:
        raise InputError(f"--csv {args.csv}: cannot write ({error.strerror or error})") \
            from None
    for path in written:
        print(f"csv: {path}")
    return 0


def _cases(args):
    from coupling.case import builtin_cases, load_case
    for name in builtin_cases():
        case = load_case(name)
        print(f"{name:14s} {case.description}")
    print(f"fluid models (--fluid MODEL): {', '.join(FLUID_MODELS)}")
    return 0


def _map_times(text):
    """The --times of ``plot``: None, or 1 to MAX_MAPS finite times (s) of the snapshots shown
    (tank surface curves or deck depth maps)."""
    from coupling.views.plotting import MAX_MAPS
    if text is None:
        return None
    try:
        times = [float(item) for item in text.split(",")]
    except ValueError:
        raise InputError(f"--times = {text!r}: must be a comma list of times in s, e.g. "
                         "0,30,60") from None
    if not all(math.isfinite(t) for t in times):
        raise InputError(f"--times = {text!r}: every time must be a finite number of s")
    if len(times) > MAX_MAPS:
        raise InputError(f"--times = {text!r}: {len(times)} times, at most {MAX_MAPS} "
                         "snapshots")
    return times


def _plot(args):
    from coupling.views.plotting import plot_archive
    source = _archive_argument(args.archive)
    output = Path(args.output) if args.output else source.with_suffix(".png")
    formats = ("png", "pdf", "svg", "jpg", "jpeg", "eps", "ps", "tif", "tiff", "webp")
    if output.suffix.lstrip(".").lower() not in formats:
        raise InputError(f"-o {args.output}: the figure format comes from the suffix; allowed: "
                         f"{', '.join('.' + f for f in formats)}")
    output = _output_argument(args.output, source, ".png")
    try:
        plot_archive(source, output, _map_times(args.times))
    except OSError as error:
        raise InputError(f"-o {output}: cannot write the figure ({error.strerror or error})") \
            from None
    print(f"figure: {output}")
    return 0


# The exceptions reported as bad input (one line, EXIT_BAD_INPUT), by the package or module
# that exports them: these are imported by the commands, not here.
_BAD_INPUT_ERRORS = (("coupling.case", "CaseError"), ("coupling.results.archive", "ArchiveError"),
                     ("ship", "HullError"), ("ship", "WaveError"),
                     ("coupling.run.sweep", "SweepError"), ("sloshing", "SloshingError"))


def _bad_input_errors():
    """``InputError`` and those of ``_BAD_INPUT_ERRORS`` whose modules are loaded: an exception
    of a module not loaded cannot have been raised, and looking it up imports nothing (an
    ``except`` clause is evaluated for every exception that reaches it, ``--version``'s
    SystemExit included)."""
    loaded = (getattr(sys.modules.get(module), name, None) for module, name in _BAD_INPUT_ERRORS)
    return (InputError, *(error for error in loaded if error is not None))


def main(argv=None):
    logging.basicConfig(level=logging.WARNING, format="sloshroll: %(levelname)s: %(message)s")
    # The one long silent step before a run starts: the hull's BEM table (once per draft).
    logging.getLogger("ship.strip").setLevel(logging.INFO)
    command = None
    try:
        with _stopping_on_signals(), _logging_above_bars():
            args = _parser().parse_args(argv)
            command = args.command
            if command is None:
                raise InputError(f"a command is needed: {_parser().format_usage().strip()} "
                                 "(sloshroll --help lists them)")
            return {"slosh": _slosh, "cases": _cases, "decay": _decay, "run": _run_scenario,
                    "rao": _rao, "survival": _survival, "validate": _validate, "plot": _plot,
                    "hull": _hull, "damage": _damage, "export": _export,
                    "animate": _animate}[command](args)
    except _bad_input_errors() as error:
        # the model cannot follow the motion asked for (SloshingError, e.g. a roll so fast that
        # the water would leave the floor) is a consequence of the input too
        print(f"sloshroll: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Interrupted as stop:
        print(f"sloshroll: {stop}", file=sys.stderr)
        return stop.code
    except KeyboardInterrupt as stop:
        # Outside a run's archive (setting up, or a command that writes none)
        what = f"the {command}" if command else "sloshroll"
        print(f"sloshroll: {_stopped_by(stop)}: {what} stopped before it finished; nothing "
              "of it was kept", file=sys.stderr)
        return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED
    except BrokenPipeError:
        # Output piped into a reader that stopped early (`sloshroll cases | head`): not an error
        # of the run; stdout is pointed at devnull so the interpreter's final flush stays quiet.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
