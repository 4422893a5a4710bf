"""The operator options shared by ``export`` and ``simulate``: given lambdas, a named
operator or an operator card (operator.json, as ``export`` writes it), or the best operator
stored by a sweep (of one run, or of one cell), in a family."""
from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

from ..family import consistency, order_met
from ..operators import OPERATORS, Operator, get_operator
from . import parse

# The schema an operator card names (arso_bench/export/card.py writes it).
CARD_SCHEMA = "arso-bench/operator/1"
from .family_arg import add_family_argument, family_of, in_family


def add_operator_arguments(parser) -> None:
    parser.add_argument("--problem", type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT (with --store: which "
                             "problem's runs)")
    parser.add_argument("--lambdas", type=parse.lambdas,
                        help="the operator's coefficients, newest first")
    parser.add_argument("--operator", type=parse.name("operator"),
                        help="a named lambda-operator instead (fd, ab2, ...), or an "
                             "operator.json file as `export` writes it (its problem is the "
                             "default of --problem)")
    parser.add_argument("--store", type=parse.store, metavar="DIR",
                        help="a sweep's store: take the best operator of --run, or of the "
                             "cell --optimizer/--params (default: of every run)")
    parser.add_argument("--run", dest="run_id", type=parse.name("run"),
                        metavar="RUN_ID",
                        help="with --store: that run's operator")
    parser.add_argument("--optimizer", type=parse.name("optimizer"),
                        help="with --store: runs of this optimizer only")
    parser.add_argument("--params", type=parse.one_param,
                        help="with --store: runs with this N only")
    add_family_argument(parser, "the operator's family: with --store, the runs searched in "
                                "it; else the lambdas must lie in it")


def operator_in_family(args) -> tuple[str, str, tuple[float, ...]]:
    """:func:`chosen_operator` of ``args.family``, refused in one line if given lambdas or a
    named operator are not in it: ``export`` and ``simulate`` so pick the same run."""
    problem, label, lambdas = chosen_operator(args, args.family)
    given = next(o for o in ("lambdas", "operator", "store") if getattr(args, o) is not None)
    in_family(family_of(args.family, len(lambdas)), lambdas, f"--{given}",
              f"give an operator of family {args.family}")
    return problem, label, lambdas


def chosen_operator(args, family: str | None = None) -> tuple[str, str, tuple[float, ...]]:
    """(problem name, label, lambdas) from the parsed options, or a UsageError; with
    ``family``, the runs of a store are those searched in that family (a record without
    one was searched in ``free``)."""
    given = [o for o in ("lambdas", "operator", "store") if getattr(args, o) is not None]
    if len(given) != 1:
        raise parse.UsageError("give exactly one of --lambdas, --operator and --store")
    store_only = [o for o in ("run_id", "optimizer", "params") if getattr(args, o) is not None]
    if store_only and args.store is None:
        option = store_only[0]
        raise parse.UsageError(f"--{option.removesuffix('_id')} {getattr(args, option)!r} "
                               "selects runs of a --store; add --store DIR")
    if args.store is not None:
        return _from_store(args, family)
    problem = args.problem
    if problem is None and is_card(args.operator):
        problem = card_problem(read_card(args.operator))
    if problem is None:
        raise parse.UsageError("--problem is required with --lambdas or --operator NAME")
    if args.lambdas is not None:
        return problem, "lambdas", args.lambdas
    op = lambda_operator(args.operator)
    return problem, op.name, op.lambdas


def is_card(name: str | None) -> bool:
    """Whether ``name`` (an --operator value) is to be read as an operator card: it is no
    operator's name and names a file, or looks like a path (a missing file is then refused
    as a file, not as an unknown operator)."""
    return name is not None and name not in OPERATORS and (
        Path(name).is_file() or name.endswith(".json") or "/" in name or os.sep in name)


def read_card(path: str) -> dict:
    """The operator card in ``path``, its ``lambdas`` checked (finite numbers, 1 to
    MAX_PARAMS of them), or a UsageError in one line naming the file and what is wrong.

    ``json`` reads the lambdas back to the same doubles ``export`` wrote (their shortest
    round-trip form), so that the operator passes on bit for bit.
    """
    try:
        with open(path, encoding="utf-8") as f:
            card = json.load(f)
    except OSError as exc:
        raise parse.UsageError(f"cannot read {path}: {exc.strerror}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise parse.UsageError(f"{path} is not an operator card: not JSON "
                               f"({getattr(exc, 'msg', None) or exc.reason})") from None
    schema = card.get("schema") if isinstance(card, dict) else None
    if schema != CARD_SCHEMA:
        raise parse.UsageError(f"{path} is not an operator card: schema {schema!r}, "
                               f"expected {CARD_SCHEMA!r} (as `export` writes)")
    lam = card.get("lambdas")
    if (not isinstance(lam, list) or not 1 <= len(lam) <= parse.MAX_PARAMS
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in lam)):
        raise parse.UsageError(f"{path}: 'lambdas' must be a list of 1 to {parse.MAX_PARAMS} "
                               f"finite numbers, got {one_value(lam)}")
    card["lambdas"] = [float(v) for v in lam]
    return card


def one_value(value, width: int = 60) -> str:
    """``repr(value)``, cut to ``width`` characters for one line of an error."""
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


def card_problem(card: dict) -> str:
    """The instance an operator card was made on, ``NAME:VARIANT@T``."""
    try:
        return f"{card['problem']}:{card['variant']}@{float(card['T'])!r}"
    except (KeyError, TypeError, ValueError):
        raise parse.UsageError("the operator card names no problem, variant and T; "
                               "give --problem") from None


def lambda_operator(name: str):
    """The named operator ``name``, or the operator of the card in the file ``name``,
    refused in one line unless it is a lambda-operator."""
    if is_card(name):
        return Operator(name, tuple(read_card(name)["lambdas"]))
    try:
        op = get_operator(name)
    except ValueError as exc:
        raise parse.UsageError(f"{exc}; or an operator.json file") from None
    if op.lambdas is None:
        raise parse.UsageError(f"{op.name} is not a lambda-operator x(k+1) = x(k) + "
                               "T sum_j lambda_j xdot(k-j)")
    return op


def _from_store(args, family) -> tuple[str, str, tuple[float, ...]]:
    from ..harness.store import Store

    records = [r for r in Store(args.store).records
               if r.get("lambdas") and r.get("score") is not None
               and (args.run_id is None or r["run_id"] == args.run_id)
               and (args.optimizer is None or r["optimizer"] == args.optimizer)
               and (args.params is None or r["N"] == args.params)
               and (args.problem is None or r["problem"] == args.problem)
               and (family is None or r.get("family", "free") == family)]
    if not records:
        raise parse.UsageError(f"{args.store}: no finished run with a finite score matches"
                               + ("" if family is None else f" in family {family}"))
    problems = sorted({r["problem"] for r in records})
    if len(problems) > 1:
        raise parse.UsageError(f"{args.store} holds runs of {', '.join(problems)}: "
                               "choose one with --problem")
    best = min(records, key=lambda r: r["score"])
    label = f"{best['optimizer']} N={best['N']} seed {best['seed']} (run {best['run_id']})"
    return best["problem"], label, tuple(float(v) for v in best["lambdas"])


def warn_inconsistent(lambdas) -> None:
    """One warning line on stderr for an operator of order 0 (sum(lambda) != 1 beyond the
    order rule's tolerance, :data:`arso_bench.family.ORDER_RTOL`, ours): under a constant
    derivative xdot the state moves by T sum(lambda) xdot per step instead of T xdot, so
    the simulation's time runs (sum(lambda) - 1) fast (slow if negative)."""
    if order_met(lambdas).order > 0:
        return
    drift = consistency(lambdas)
    print(f"arso-bench: warning: the operator has order 0 (sum(lambda) - 1 = {drift:.3g}): "
          "under a constant derivative the state moves sum(lambda) times as far as it "
          f"should, time runs {abs(drift) * 100:.3g} % {'fast' if drift > 0 else 'slow'}",
          file=sys.stderr)
