"""``--start`` and ``--family`` of the commands that tune for a user (``optimize``,
``generalize``, ``optimize --train``), and how their start is stated.

Our defaults there, for an operator that will be used rather than a benchmark run:

- the start is the best named operator of N coefficients that runs on the problem
  (:mod:`arso_bench.analysis.classical_start`), not forward difference padded with zeros;
- the family is ``consistent`` (sum(lambda) = 1 exactly) from N = 2: an inconsistent
  operator's time runs (sum(lambda) - 1) fast, an error that grows with the run's length.
  At N = 1 the consistent family is forward difference alone, with nothing to search, so
  the default there stays ``free``.

``--start paper`` of the benchmark sweep and the paper's reproduction pass ``--start 1,0
--family free`` to keep the paper's start and search space.
"""
from __future__ import annotations

import argparse
import math

from ..analysis.classical_start import Start, classical_start
from ..operators import OPERATORS
from . import parse
from .family_arg import FAMILY_HELP, family_name, in_family
from .operator_arg import is_card, lambda_operator, read_card
from .table import fmt, json_number

START_HELP = ("start lambdas (comma-separated, newest first), a lambda-operator's name "
              "(ab4) or an operator.json file as `export` writes it (default: the named "
              "operator of N coefficients in the family with the best score that runs on the "
              "problem; forward difference padded with zeros if none does)")


def add_start_arguments(parser, what: str) -> None:
    """``--start`` (:func:`start_arg`) and ``--family`` with the user's default
    (:func:`user_family`); ``what`` says what the family does in this command."""
    parser.add_argument("--start", type=start_arg, help=START_HELP)
    parser.add_argument("--family", type=family_name,
                        help=f"{what}: {FAMILY_HELP} (default: consistent from N = 2; free "
                             "at N = 1, where consistent leaves nothing to search)")


@parse.of_kind("floats", most=parse.MAX_PARAMS)
def start_arg(text: str) -> tuple[str, tuple[float, ...]]:
    """argparse type of ``--start``: (label, lambdas) of numbers (label ``given``), of a
    named lambda-operator, or of the operator card in a file (label: its path)."""
    try:
        if is_card(text):
            return text, tuple(read_card(text)["lambdas"])
        if text in OPERATORS:
            op = lambda_operator(text)
            return op.name, op.lambdas
    except parse.UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    try:
        return "given", parse.lambdas(text)
    except argparse.ArgumentTypeError:
        if "," in text:
            raise
        raise argparse.ArgumentTypeError(
            f"must be comma-separated numbers, a lambda-operator's name (fd, ab2, ...) or "
            f"an operator.json file, got {parse.one_line(text)!r}") from None


def user_family(name: str | None, N: int) -> str:
    """The family given, else ``consistent`` from N = 2 and ``free`` at N = 1."""
    return name if name is not None else "consistent" if N >= 2 else "free"


def start_for(given, family, score_of) -> Start:
    """The start of a tuning in ``family``: ``given`` (label, lambdas) checked against N and
    the family, or the classical start; ``score_of`` scores lambdas on the problem."""
    if given is None:
        return classical_start(score_of, family)
    label, lam = given
    if len(lam) != family.N:
        what = "" if label == "given" else f" ({label})"
        raise parse.UsageError(f"--start{what} has {len(lam)} values for --params {family.N}")
    in_family(family, lam, "--start",
              "give a start in the family, drop it, or pass --family free")
    return Start(label, tuple(lam), score_of(lam), kind="given")


def start_line(start: Start, N: int) -> str:
    """One line naming the start, its lambdas and its score."""
    why = {"given": "given",
           "classical": f"the best named operator of N = {N} that runs",
           "default": f"no named operator of N = {N} in the family runs: {start.name} padded "
                      "with zeros"}
    why = why[start.kind]
    shown = "aborts" if math.isinf(start.score) else fmt(start.score, 4)
    return (f"start: {start.name} = {', '.join(repr(float(v)) for v in start.lambdas)}, "
            f"score {shown} ({why})")


def start_json(start: Start) -> dict:
    """The start as the JSON of every tuning command."""
    return {"name": start.name, "lambdas": [float(v) for v in start.lambdas],
            "score": json_number(start.score), "kind": start.kind}
