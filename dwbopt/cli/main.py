"""The ``dwbopt`` command line: arguments, signals, output streams and exit codes; the commands
are in :mod:`dwbopt.cli.commands`.

Exit codes: 0 success, 1 a solver or geometry failure (the report is still written), 2 bad
input, 130 a stop signal (SIGINT, SIGTERM, SIGHUP).
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import logging
import math
import os
import signal
import sys
import warnings
from pathlib import Path

from .. import interrupts
from ..errors import DwboptError, InputError, printable, shorten
from ..io import result_folder
from . import commands
from .commands import MAX_STATES, parse_range


def _rolls(args: argparse.Namespace) -> list[float] | None:
    """``--roll``'s angles (degrees of body roll), checked; None when not given."""
    rolls = parse_range(args.roll, "--roll") if args.roll is not None else None
    if rolls is not None and not rolls:
        raise InputError("command line", "--roll", "needs at least one roll angle")
    if rolls is not None and max(abs(r) for r in rolls) >= 30:
        raise InputError("command line", "--roll", "roll angles are degrees of body roll, "
                         f"|roll| < 30; got {max(abs(r) for r in rolls):g}")
    return rolls


def _analyze(args: argparse.Namespace) -> int:
    from ..io.car_file import car_kind
    if car_kind(args.file) == "car":
        for flag, value in (("--stroke", args.stroke), ("--arm-angle", args.arm_angle),
                            ("--cases", args.cases)):
            if value is not None:
                raise InputError("command line", flag, "a car is analysed at car states: "
                                 "--heave, --pitch, --roll and --rack")
        given = {key: None if value is None else parse_range(value, f"--{key}")
                 for key, value in (("heave", args.heave), ("pitch", args.pitch),
                                    ("roll", args.roll), ("rack", args.rack))}
        return commands.run_analyze_car(Path(args.file), given, args.out, args.force,
                                        not args.no_plots, args.max_states)
    if args.heave is not None or args.pitch is not None:
        raise InputError("command line", "--heave" if args.heave is not None else "--pitch",
                         "is a car state: give a car file (one with a 'car:' block)")
    args.rack = "0" if args.rack is None else args.rack
    args.stroke = "-60:60:5" if args.stroke is None else args.stroke
    strokes = parse_range(args.stroke, "--stroke") if args.arm_angle is None else None
    arm = parse_range(args.arm_angle, "--arm-angle") if args.arm_angle is not None else None
    racks = parse_range(args.rack, "--rack")
    if not racks:
        raise InputError("command line", "--rack", "needs at least one rack stroke")
    if args.max_states < 1:
        raise InputError("command line", "--max-states", f"must be at least 1, got {args.max_states}")
    rolls = _rolls(args)
    return commands.run_analyze(Path(args.file), strokes, arm, racks, args.out, args.force,
                                args.max_states, not args.no_plots, rolls,
                                Path(args.cases) if args.cases else None)


def _is_car_problem(path: str) -> bool:
    """Whether a design problem's file is a car problem; a car file given where a design
    problem is wanted says what to do with it."""
    from ..io.car_file import car_kind
    kind = car_kind(path)
    if kind == "car":
        raise InputError(path, None, "is a car file, not a design problem: analyze it (dwbopt "
                         "analyze), or name it in a car problem's 'car:'")
    return kind == "car_problem"


def _solve(args: argparse.Namespace) -> int:
    if _is_car_problem(args.file):
        return commands.run_solve_car(Path(args.file), args.out, args.force, args.quiet,
                                      args.no_compile, not args.no_plots, args.construction)
    return commands.run_solve(Path(args.file), args.out, args.force, args.quiet, args.no_compile,
                              not args.no_plots, args.construction)


def _loads(args: argparse.Namespace) -> int:
    return commands.run_loads(Path(args.file), Path(args.cases), parse_range(args.stroke, "--stroke"),
                              parse_range(args.rack, "--rack"), args.out, args.force,
                              not args.no_plots, args.frame, _rolls(args))


def _compare(args: argparse.Namespace) -> int:
    strokes = parse_range(args.stroke, "--stroke") if args.stroke is not None else None
    racks = parse_range(args.rack, "--rack") if args.rack is not None else None
    return commands.run_compare([Path(f) for f in args.files], args.out, args.force,
                                not args.no_plots, strokes, racks)


def _study(args: argparse.Namespace) -> int:
    return commands.run_study(Path(args.file), args.out, args.force, args.no_compile,
                              not args.no_plots)


#: The most starts one explore run takes: each is one IPOPT solve, and a run of more would
#: take hours on a local cluster (split it into runs with different seeds).
MAX_STARTS = 100_000


def _check_seed(args: argparse.Namespace) -> None:
    if not 0 <= args.seed < 2**32:
        raise InputError("command line", "--seed", f"a whole number from 0 to {2**32 - 1}, "
                         f"got {args.seed}")


def _check_workers(args: argparse.Namespace) -> None:
    """``--workers`` and ``--scheduler`` checked before any cluster starts."""
    from ..studies.engine import address_problem, workers_problem

    if args.workers is not None:
        if args.workers < 1:
            raise InputError("command line", "--workers", f"must be at least 1, got {args.workers}")
        problem = workers_problem(args.workers)
        if problem:
            raise InputError("command line", "--workers", problem)
    if args.scheduler is not None:
        problem = address_problem(args.scheduler)
        if problem:
            raise InputError("command line", "--scheduler", problem)


def _explore(args: argparse.Namespace) -> int:
    if args.starts < 0:
        raise InputError("command line", "--starts", f"must not be negative, got {args.starts}")
    if args.starts > MAX_STARTS:
        raise InputError("command line", "--starts", f"at most {MAX_STARTS} in one run (each is "
                         f"one solve), got {args.starts}; split it into runs with other --seed")
    _check_seed(args)
    _check_workers(args)
    if _is_car_problem(args.file):
        return commands.run_explore_car(Path(args.file), args.starts, args.seed, args.workers,
                                        args.scheduler, args.out, args.force, not args.no_plots)
    return commands.run_explore(Path(args.file), args.starts, args.seed, args.workers,
                                args.scheduler, args.out, args.force, not args.no_plots)


def _pareto(args: argparse.Namespace) -> int:
    if args.points is not None and not 2 <= args.points <= 200:
        raise InputError("command line", "--points", f"between 2 and 200, got {args.points}")
    _check_workers(args)
    if _is_car_problem(args.file):
        return commands.run_pareto_car(Path(args.file), args.points, args.out, args.force,
                                       not args.no_plots)
    return commands.run_pareto(Path(args.file), args.points, args.workers, args.scheduler,
                               args.out, args.force, not args.no_plots)


def _tolerance(args: argparse.Namespace) -> int:
    quantities = [q.strip() for q in args.quantities.split(",") if q.strip()] if args.quantities else None
    if args.samples < 100:
        raise InputError("command line", "--samples", f"at least 100, got {args.samples}")
    _check_seed(args)
    _check_workers(args)
    return commands.run_tolerance(Path(args.file), Path(args.tolerances),
                                  parse_range(args.stroke, "--stroke"), parse_range(args.rack, "--rack"),
                                  quantities, args.samples, args.seed, args.workers, args.scheduler,
                                  args.out, args.force, not args.no_plots)


def _origin(text: str | None) -> tuple[float, float, float] | None:
    if text is None:
        return None
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError("command line", "--origin", f"expected X,Y,Z in mm, got '{text}'")
    return values


def _export(args: argparse.Namespace) -> int:
    if not 0 <= args.decimals <= 12:
        raise InputError("command line", "--decimals", f"between 0 and 12, got {args.decimals}")
    return commands.run_export(Path(args.file), Path(args.to), args.frame,
                               _origin(args.origin) or (0.0, 0.0, 0.0), args.decimals, args.force)


def _import(args: argparse.Namespace) -> int:
    return commands.run_import(Path(args.file), Path(args.to), args.frame, _origin(args.origin),
                               args.force)


def _view(args: argparse.Namespace) -> int:
    strokes = parse_range(args.stroke, "--stroke")
    racks = parse_range(args.rack, "--rack")
    if len(strokes) != 1 or len(racks) != 1:
        raise InputError("command line", "--stroke/--rack", "the views are of one state: give one "
                         "stroke and one rack stroke (--animate sweeps the ranges)")
    travel = parse_range(args.travel, "--travel") if args.travel is not None else None
    return commands.run_view(Path(args.file), strokes[0], racks[0], args.animate, args.out,
                             args.force, travel)


def _sensitivity(args: argparse.Namespace) -> int:
    quantities = [q.strip() for q in args.quantities.split(",") if q.strip()] if args.quantities else None
    return commands.run_sensitivity(Path(args.file), parse_range(args.stroke, "--stroke"),
                                    parse_range(args.rack, "--rack"), quantities, args.out, args.force)


def _serve(args: argparse.Namespace) -> int:
    return commands.run_serve(Path(args.target), args.port, not args.no_browser,
                              Path(args.screenshots) if args.screenshots else None)


def _bench(args: argparse.Namespace) -> int:
    sizes = parse_range(args.sizes, "--sizes") if args.sizes else None
    return commands.run_bench(args.quick, args.out, args.states, args.budget, sizes, args.force)


def _cluster_options(parser: argparse.ArgumentParser,
                     workers_help: str = "local worker processes (default: the machine's cores)"
                     ) -> None:
    """``--workers N`` or ``--scheduler ADDRESS``: where a study's tasks run on Dask."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, help=workers_help)
    where.add_argument("--scheduler", default=None,
                       help="an existing Dask cluster's scheduler, tcp://HOST:PORT")


FORCE_HELP = ("replace the output folder even if it holds another command's results or results "
              "for another input")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dwbopt", description="Double-wishbone suspension kinematics and hardpoint design.")
    sub = parser.add_subparsers(dest="command", required=True)

    a = sub.add_parser("analyze", help="all kinematic characteristics of a fixed layout")
    a.add_argument("file", help="layout (or solution) YAML file, or a car file")
    group = a.add_mutually_exclusive_group()
    group.add_argument("--stroke", default=None,
                       help="wheel strokes in mm, START:STOP:STEP or a list (default -60:60:5)")
    group.add_argument("--arm-angle", default=None,
                       help="sweep the lower-arm angle θ_L in degrees instead (paper's parameter)")
    a.add_argument("--rack", default=None, help="rack strokes in mm, a list (default 0; of a "
                   "car, its file's states)")
    a.add_argument("--heave", default=None, help="a car file's heaves in mm (bump +), "
                   "START:STOP:STEP or a list (default the file's states)")
    a.add_argument("--pitch", default=None, help="a car file's pitch angles in deg (nose down +)")
    a.add_argument("--roll", default=None,
                   help="body roll angles in degrees, START:STOP:STEP or a list: both wheels on "
                   "the rolled ground (writes roll.csv and roll.png)")
    a.add_argument("--max-states", type=int, default=MAX_STATES,
                   help=f"refuse grids of more states than this (default {MAX_STATES:,})")
    a.add_argument("--cases", default=None,
                   help="load-case YAML file: with the layout's compliance block, the toe and "
                   "camber under each case (compliance.csv, elastokinematics.png)")
    a.set_defaults(func=_analyze)

    s = sub.add_parser("solve", help="find the hardpoints that meet a design problem's targets")
    s.add_argument("file", help="problem YAML file, or a car problem (car: FILE)")
    s.add_argument("--quiet", action="store_true", help="no progress on a terminal")
    s.add_argument("--construction", choices=("structured", "expanded"), default="structured",
                   help="the NLP's construction: structured derivatives (default) or the whole "
                   "NLP expanded by CasADi (the baseline, for comparison)")
    s.set_defaults(func=_solve)

    c = sub.add_parser("compare", help="layouts side by side in the paper's figures and a table")
    c.add_argument("files", nargs="+", help="layout or solution YAML files; the first is the reference")
    c.add_argument("--stroke", default=None, help="wheel strokes in mm, START:STOP:STEP or a list "
                   "(default -60:60:1, the paper's)")
    c.add_argument("--rack", default=None, help="rack strokes in mm, a list (default 0,25,50, the "
                   "paper's); steer angles are reported at each")
    c.set_defaults(func=_compare)

    st = sub.add_parser("study", help="solve a design problem and compare it with reference layouts")
    st.add_argument("file", help="study YAML file (problems/mori2014_study.yaml)")
    st.set_defaults(func=_study)

    ex = sub.add_parser("explore", help="a design problem from many starts: its distinct optima, "
                        "on Dask")
    ex.add_argument("file", help="problem YAML file, or a car problem")
    ex.add_argument("--starts", type=int, default=64,
                    help="scrambled-Sobol starts in the packaging box, besides the problem's own "
                    "(default 64)")
    ex.add_argument("--seed", type=int, default=0, help="the Sobol sequence's seed (default 0)")
    _cluster_options(ex)
    ex.set_defaults(func=_explore)

    pa = sub.add_parser("pareto", help="the Pareto front between a problem's two target groups, "
                        "on Dask")
    pa.add_argument("file", help="problem YAML file (or a car problem) with a 'pareto:' block")
    pa.add_argument("--points", type=int, default=None,
                    help="points on the front (default: the problem's pareto.points)")
    _cluster_options(pa)
    pa.set_defaults(func=_pareto)

    to = sub.add_parser("tolerance", help="how far the characteristics spread with hardpoint "
                        "tolerances: linear stack and Monte Carlo")
    to.add_argument("file", help="layout (or solution) YAML file")
    to.add_argument("--tolerances", required=True, help="tolerance YAML file (± mm per point or "
                    "coordinate, and a distribution)")
    to.add_argument("--stroke", default="-60:60:10", help="wheel strokes in mm (default -60:60:10)")
    to.add_argument("--rack", default="0", help="rack strokes in mm (default 0)")
    to.add_argument("--quantities", default=None, help="a comma list (default: toe, camber, caster, "
                    "kpi, caster_trail, scrub_radius, track, roll_centre_height)")
    to.add_argument("--samples", type=int, default=10_000, help="Monte Carlo samples (default 10000)")
    to.add_argument("--seed", type=int, default=0, help="the samples' seed (default 0)")
    _cluster_options(to, 'split the samples across local Dask workers')
    to.set_defaults(func=_tolerance)

    vw = sub.add_parser("view", help="front, side, top and isometric pictures of the linkage")
    vw.add_argument("file", help="layout (or solution) YAML file")
    vw.add_argument("--stroke", default="0", help="the wheel stroke in mm (default 0)")
    vw.add_argument("--rack", default="0", help="the rack stroke in mm (default 0)")
    vw.add_argument("--animate", action="store_true",
                    help="also animation.gif: the views over the wheel's travel, then the rack's "
                    "(the car's vehicle.rack_travel, else 80 %% of the linkage's own)")
    vw.add_argument("--travel", default=None,
                    help="the animation's wheel strokes in mm, START:STOP:STEP or a list "
                    "(default -60:60:10)")
    vw.set_defaults(func=_view)

    frames = ("dwbopt", "iso8855", "sae", "lotus")
    xp = sub.add_parser("export", help="a layout's hardpoint table for CAD (.csv, .xlsx, .yaml)")
    xp.add_argument("file", help="layout (or solution) YAML file")
    xp.add_argument("--to", required=True, help="the table, its format by suffix: .csv, .xlsx, .yaml")
    xp.add_argument("--frame", choices=frames, default="dwbopt",
                    help="the table's axes (default dwbopt: X left, Y rearward, Z up)")
    xp.add_argument("--origin", default=None,
                    help="the team's origin in dwbopt's frame, X,Y,Z in mm (default 0,0,0)")
    xp.add_argument("--decimals", type=int, default=3,
                    help="decimals of the coordinates (default 3); a solution's free coordinates "
                    "round into their packaging box")
    xp.add_argument("--force", action="store_true", help="replace an existing file")
    xp.set_defaults(func=_export)

    ip = sub.add_parser("import", help="a hardpoint table (.csv, .xlsx, .yaml) as a layout file")
    ip.add_argument("file", help="the table: dwbopt's names, Lotus' names or numbers, open-kinematics' names")
    ip.add_argument("--to", required=True, help="the layout YAML file to write")
    ip.add_argument("--frame", choices=frames, default=None, help="the table's axes (default: the "
                    "table's own 'frame' row, else dwbopt)")
    ip.add_argument("--origin", default=None, help="the table's origin in dwbopt's frame, X,Y,Z mm "
                    "(default: the table's own, else 0,0,0)")
    ip.add_argument("--force", action="store_true", help="replace an existing file")
    ip.set_defaults(func=_import)

    se = sub.add_parser("sensitivity", help="exact derivatives of every characteristic with "
                        "respect to every hardpoint coordinate")
    se.add_argument("file", help="layout (or solution) YAML file")
    se.add_argument("--stroke", default="0", help="wheel strokes in mm, a list or START:STOP:STEP "
                    "(default 0)")
    se.add_argument("--rack", default="0", help="rack strokes in mm (default 0)")
    se.add_argument("--quantities", default=None, help="a comma list (default: all)")
    se.set_defaults(func=_sensitivity)

    lo = sub.add_parser("loads", help="the force in every member and pickup under load cases, "
                        "over the stroke and rack")
    lo.add_argument("file", help="layout (or solution) YAML file")
    lo.add_argument("--cases", required=True, help="load-case YAML file (forces on the wheel, or "
                    "the car's accelerations with a vehicle block)")
    lo.add_argument("--stroke", default="-50:50:10", help="wheel strokes in mm (default -50:50:10)")
    lo.add_argument("--rack", default="0", help="rack strokes in mm (default 0)")
    lo.add_argument("--frame", choices=frames, default="dwbopt",
                    help="the frame of loads.csv's vector components (default dwbopt's)")
    lo.add_argument("--roll", default=None,
                    help="body roll angles in degrees towards this corner, START:STOP:STEP or a "
                    "list: the corner on the rolled ground, the opposite wheel at the opposite "
                    "roll, the anti-roll bar twisted between them (needs anti_roll_bar.rate)")
    lo.set_defaults(func=_loads)

    sv = sub.add_parser("serve", help="the layout in 3-D in the browser, edited live, and the "
                        "design run from the page (a local web app)")
    sv.add_argument("target", nargs="?", default=".",
                    help="a layout or problem file to open, or the folder to serve (default: .)")
    sv.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (default: a free one)")
    sv.add_argument("--no-browser", action="store_true", help="print the URL, open no browser")
    sv.add_argument("--screenshots", default=None, metavar="DIR",
                    help="with a problem file: drive the page in headless Chromium (open its "
                    "start layout, edit a hardpoint, solve it), write its pictures to DIR, stop")
    sv.set_defaults(func=_serve)

    b = sub.add_parser("bench", help="speed against the paper's method, a root solve and black-box search")
    b.add_argument("--quick", action="store_true", help="smaller sizes, under a minute")
    b.add_argument("--states", type=int, default=None, help="forward-analysis states (default 10000)")
    b.add_argument("--budget", type=float, default=None,
                   help="seconds for each black-box search (default 60, quick 5)")
    b.add_argument("--sizes", default=None, help="wheel-stroke grid sizes for the scaling run, a list")
    b.set_defaults(func=_bench)

    for p in (s, st):
        p.add_argument("--no-compile", action="store_true",
                       help="keep the NLP's point functions in CasADi's virtual machine (no C "
                       "compiler, no compile cache)")
    for p in (a, s, c, st, ex, pa, to, lo):   # dwbopt.cli.PLOTTING: a renderer starts for these
        p.add_argument("--no-plots", action="store_true", help="write no PNG figures")
    for p, default in ((a, "results/<name>/"), (s, "results/<name>/"), (c, "results/comparison/"),
                       (st, "results/<name>/"), (se, "results/<name>-sensitivity/"),
                       (ex, "results/<name>-explore/"), (pa, "results/<name>/"),
                       (to, "results/<name>-tolerance/"), (vw, "results/<name>-view/"),
                       (lo, "results/<name>-loads/"),
                       (b, "results/bench/")):
        p.add_argument("--out", default=None, help=f"output folder (default {default})")
        p.add_argument("--force", action="store_true", help=FORCE_HELP)
    return parser


VALUE_OPTIONS = ("--stroke", "--arm-angle", "--rack", "--travel")  # values that may start with '-'


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--stroke -60:60:5`` as ``--stroke=-60:60:5``: argparse takes a leading '-' for an option."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if token in VALUE_OPTIONS and len(nxt) > 1 and nxt[0] == "-" and (nxt[1].isdigit() or nxt[1] == "."):
            out.append(f"{token}={nxt}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


class _Tolerant:
    """An output stream whose failure (a closed pipe, a full disk) loses the text, never the
    run: what dwbopt prints is information, its results are the files."""

    def __init__(self, stream):
        self._stream = stream
        self.broken = False

    def _fail(self) -> None:
        self.broken = True
        with contextlib.suppress(Exception):  # later flushes at exit must not fail either
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except (OSError, ValueError):
                self._fail()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except (OSError, ValueError):
                self._fail()

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def _say(text: str) -> None:
    print(printable(text), file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns its exit code."""
    previous = {s: signal.getsignal(s) for s in interrupts.SIGNALS}
    interrupts.install()
    interrupts.reset()
    if hasattr(signal, "SIGXFSZ"):   # past `ulimit -f`: a write fails (EFBIG) instead of a kill
        previous[signal.SIGXFSZ] = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    result_folder.COMMITTED.clear()
    streams = (sys.stdout, sys.stderr)
    for stream in streams:
        with contextlib.suppress(AttributeError, ValueError):
            stream.reconfigure(errors="backslashreplace")  # an ASCII terminal still gets the text
    sys.stdout, sys.stderr = _Tolerant(sys.stdout), _Tolerant(sys.stderr)
    # Figures are drawn to files only, with Agg: a backend named in the environment (perhaps
    # one that does not exist) is no business of a command-line run.
    os.environ["MPLBACKEND"] = "agg"
    # Dask's worker processes use multiprocessing's semaphores; after a stopped run the
    # resource tracker (a process of its own, which takes the interpreter's -W options) tidies
    # what they left and says so in a warning that is not the user's to act on.
    if TRACKER_QUIET not in sys.warnoptions:
        sys.warnoptions.append(TRACKER_QUIET)
    try:
        with warnings.catch_warnings():
            if not os.environ.get("DWBOPT_DEBUG"):
                # Library warnings (missing glyphs, an unwritable matplotlib cache) are not the
                # user's to act on; dwbopt reports what matters itself.
                warnings.simplefilter("ignore")
                logging.getLogger("matplotlib").setLevel(logging.ERROR)
            return _run(argv)
    finally:
        sys.stdout.flush()
        sys.stdout, sys.stderr = streams
        with contextlib.suppress(ValueError, TypeError):
            for s, handler in previous.items():
                signal.signal(s, handler)


#: The warning filter the resource tracker is started with (see :func:`main`).
TRACKER_QUIET = "ignore:resource_tracker:UserWarning"
#: The errors of writing results that are the machine's, not dwbopt's: one line and exit 1.
WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EACCES, errno.EPERM,
                errno.EBUSY, errno.ENAMETOOLONG, errno.EIO}


def _run(argv: list[str] | None) -> int:
    interrupts.graceful()
    try:
        parser = build_parser()
        args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
        return args.func(args)
    except DwboptError as exc:
        _say(f"dwbopt: error: {exc}")
        return exc.exit_code
    except (KeyboardInterrupt, interrupts.Interrupted):
        return _interrupted()
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    except OSError as exc:
        if exc.errno not in WRITE_ERRNOS or os.environ.get("DWBOPT_DEBUG"):
            raise
        # A full disk, a file-size limit, a read-only or busy mount: the results being written
        # are discarded whole (the result folders write into a temporary folder first).
        where = f" {shorten(str(exc.filename))}" if exc.filename else ""
        _say(f"dwbopt: error: cannot write{where}: {exc.strerror}")
        return 1
    except Exception as exc:  # a bug, not bad input: still one line, unless debugging
        if interrupts.received() is not None:
            # The stop arrived inside a C extension's import or call, which turned it into its
            # own error (an import's "initialization failed"): it is still the stop.
            return _interrupted()
        if os.environ.get("DWBOPT_DEBUG"):
            raise
        _say(f"dwbopt: internal error: {type(exc).__name__}: {exc} (set DWBOPT_DEBUG=1 for the "
             "traceback and please report it)")
        return 1


def _interrupted() -> int:
    if result_folder.COMMITTED:
        _say(f"dwbopt: interrupted after writing {result_folder.COMMITTED[-1]} completely")
    else:
        _say("dwbopt: interrupted; previous results were left untouched")
    return interrupts.EXIT_CODE
