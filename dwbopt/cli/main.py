"""The ``dwbopt`` command line: arguments, signals, exit codes; the commands are in
:mod:`dwbopt.cli.commands`."""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from pathlib import Path

from ..errors import DwboptError, InputError, Interrupted
from . import commands
from .commands import parse_range


def _raise_interrupted(signum, frame):  # noqa: ARG001 - signal handler signature
    raise Interrupted()


def interrupt_on_sigterm() -> None:
    """Turn SIGTERM into an exception, so that it unwinds (and cleans up) like Ctrl-C."""
    with contextlib.suppress(ValueError):  # not in the main thread: keep the default
        signal.signal(signal.SIGTERM, _raise_interrupted)


def _analyze(args: argparse.Namespace) -> int:
    strokes = parse_range(args.stroke, "--stroke") if args.arm_angle is None else None
    arm = parse_range(args.arm_angle, "--arm-angle") if args.arm_angle is not None else None
    racks = parse_range(args.rack, "--rack")
    if not racks:
        raise InputError("command line", "--rack", "needs at least one rack stroke")
    return commands.run_analyze(Path(args.file), strokes, arm, racks, args.out)


def _solve(args: argparse.Namespace) -> int:
    return commands.run_solve(Path(args.file), args.out)


def _compare(args: argparse.Namespace) -> int:
    return commands.run_compare([Path(f) for f in args.files], args.out)


def _study(args: argparse.Namespace) -> int:
    return commands.run_study(Path(args.file), args.out)


def _bench(args: argparse.Namespace) -> int:
    sizes = [int(v) for v in parse_range(args.sizes, "--sizes")] if args.sizes else None
    return commands.run_bench(args.quick, args.out, args.states, args.budget, sizes)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dwbopt", description="Double-wishbone suspension kinematics and hardpoint design.")
    sub = parser.add_subparsers(dest="command", required=True)

    a = sub.add_parser("analyze", help="all kinematic characteristics of a fixed layout")
    a.add_argument("file", help="layout (or solution) YAML file")
    group = a.add_mutually_exclusive_group()
    group.add_argument("--stroke", default="-60:60:5",
                       help="wheel strokes in mm, START:STOP:STEP or a list (default -60:60:5)")
    group.add_argument("--arm-angle", default=None,
                       help="sweep the lower-arm angle θ_L in degrees instead (paper's parameter)")
    a.add_argument("--rack", default="0", help="rack strokes in mm, a list (default 0)")
    a.add_argument("--out", default=None, help="output folder (default results/<name>/)")
    a.set_defaults(func=_analyze)

    s = sub.add_parser("solve", help="find the hardpoints that meet a design problem's targets")
    s.add_argument("file", help="problem YAML file")
    s.add_argument("--out", default=None, help="output folder (default results/<name>/)")
    s.set_defaults(func=_solve)

    c = sub.add_parser("compare", help="layouts side by side in the paper's figures and a table")
    c.add_argument("files", nargs="+", help="layout or solution YAML files; the first is the reference")
    c.add_argument("--out", default=None, help="output folder (default results/comparison/)")
    c.set_defaults(func=_compare)

    st = sub.add_parser("study", help="solve a design problem and compare it with reference layouts")
    st.add_argument("file", help="study YAML file (problems/mori2014_study.yaml)")
    st.add_argument("--out", default=None, help="output folder (default results/<name>/)")
    st.set_defaults(func=_study)

    b = sub.add_parser("bench", help="speed against the paper's method, a root solve and black-box search")
    b.add_argument("--quick", action="store_true", help="smaller sizes, under a minute")
    b.add_argument("--states", type=int, default=None, help="forward-analysis states (default 10000)")
    b.add_argument("--budget", type=float, default=None,
                   help="seconds for each black-box search (default 60, quick 5)")
    b.add_argument("--sizes", default=None, help="wheel-stroke grid sizes for the scaling run, a list")
    b.add_argument("--out", default=None, help="output folder (default results/bench/)")
    b.set_defaults(func=_bench)
    return parser


VALUE_OPTIONS = ("--stroke", "--arm-angle", "--rack")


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


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    interrupt_on_sigterm()
    try:
        return args.func(args)
    except DwboptError as exc:
        print(f"dwbopt: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except (KeyboardInterrupt, Interrupted):
        print("dwbopt: interrupted; previous results were left untouched", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug, not bad input: still one line, unless debugging
        if os.environ.get("DWBOPT_DEBUG"):
            raise
        print(f"dwbopt: internal error: {type(exc).__name__}: {exc} (set DWBOPT_DEBUG=1 for the "
              "traceback and please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
