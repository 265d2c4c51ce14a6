"""The `nlmanip` command: one sub-command per module of this package.

With no arguments it opens the TUI. Every sub-command reports a typed error as one line on
standard error (or in its JSON) and exits with the error's status (`CONTRACT.md`); only a bug
exits 1 with a traceback.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import traceback
from collections.abc import Sequence

from nlmanip.errors import TRACEBACK_ENV, NlmanipError, tracebacks_wanted


def build_parser() -> argparse.ArgumentParser:
    from nlmanip.cli import (
        bench,
        capmap,
        evaluate,
        grasp,
        ground,
        info,
        labels,
        parse,
        plan,
        sessions,
        setup,
        view,
    )

    parser = argparse.ArgumentParser(
        prog="nlmanip",
        description="From spoken-style manipulation instructions to grasps and robot motions.",
    )
    parser.add_argument(
        "--traceback",
        action="store_true",
        help="on a plugin's bug, print where it happened (also NLMANIP_TRACEBACK=1)",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in (
        parse,
        ground,
        grasp,
        plan,
        view,
        capmap,
        sessions,
        info,
        labels,
        evaluate,
        bench,
        setup,
    ):
        module.register(sub)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM (`kill PID`, a batch system's time limit), raised where the command is, so it
    cleans up as after Ctrl+C: worker processes, a private local Ray, half-written files."""


# Ray's blocking `ray.get` catches any KeyboardInterrupt raised by a signal handler and raises
# a plain KeyboardInterrupt of its own, so the exception's type alone cannot tell `kill` from
# Ctrl+C: the handler also leaves this mark
_sigterm_received = threading.Event()


def _terminate(signum: int, frame: object) -> None:
    _sigterm_received.set()
    raise Terminated


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.traceback:
        os.environ[TRACEBACK_ENV] = "1"  # before any worker starts: it inherits it
    try:
        if args.command is None:
            from nlmanip.tui import run_app

            return run_app()
        # a command run from Python code keeps whatever its caller set up
        _sigterm_received.clear()
        if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL and _main_thread():
            signal.signal(signal.SIGTERM, _terminate)
        status: int = args.run(args)
        return status
    except NlmanipError as exc:
        print(f"nlmanip: {type(exc).__name__}: {exc.message}", file=sys.stderr)
        if tracebacks_wanted() and getattr(exc, "traceback", None):
            print(exc.traceback, file=sys.stderr, end="")  # type: ignore[attr-defined]
        elif getattr(exc, "traceback", None):
            print("nlmanip: run with --traceback to see where", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt as exc:
        if isinstance(exc, Terminated) or _sigterm_received.is_set():
            print("nlmanip: terminated", file=sys.stderr)
            return 143
        print("nlmanip: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Exception:
        print("nlmanip: internal error (a bug; please report it):", file=sys.stderr)
        traceback.print_exc()
        return 1


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()
