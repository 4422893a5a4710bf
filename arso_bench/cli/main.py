"""Entry point: builds the parser from the command modules and turns bad input into one line.

Every command module has ``NAME``, ``HELP``, ``EXAMPLE``, ``add_arguments(parser)`` and
``run(args) -> int``.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from ..harness.store import StoreError
from ..optimizer import OptionError
from ..plugins import PluginError
from ..problem import ProblemError
from .parse import UsageError, one_line

COMMANDS = ["list_cmd", "evaluate", "bench", "optimize", "generalize", "run", "report", "stability",
            "export", "simulate", "pareto", "work_precision", "dynamic_errors",
            "export_data", "references", "operator_card"]

# Errors in what the program was given (arguments, plugins, the store's directory), not in
# the program: one line, exit status 2.
BAD_INPUT = (UsageError, ProblemError, PluginError, OptionError, StoreError)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        # "optimize: argument --budget: must be ...": the command, then argparse's words.
        command = self.prog.partition(" ")[2]
        raise UsageError(f"{command}: {message}" if command else message)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="arso-bench", description=(
        "Tune explicit integration operators x(k+1) = x(k) + T sum_j lambda_j xdot(k-j) for "
        "real-time simulation, and benchmark the search methods that tune them."))
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMANDS:
        module = importlib.import_module(f".{name}", __package__)
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP,
                           epilog=f"example: {module.EXAMPLE}",
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(p)
        p.set_defaults(run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    # The command line only writes figures to files: a plugin that imports pyplot must not
    # open windows, nor load a GUI toolkit into a worker process. A backend the user chose
    # (MPLBACKEND) wins, and so does that of a caller (a notebook) that imported matplotlib.
    if "matplotlib" not in sys.modules:
        os.environ.setdefault("MPLBACKEND", "agg")
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except BAD_INPUT as exc:
        print(f"arso-bench: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader (head, less) went away: stop quietly, and keep Python's exit-time
        # flush of stdout from raising again (as the signal module's documentation advises).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("arso-bench: interrupted", file=sys.stderr)
        return 130
