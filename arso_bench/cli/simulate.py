"""``simulate``: an operator's run under any input history and horizon, beside RK4.

With ``--horizon``, Adams-Bashforth N runs beside it over the same horizon and input, so
that whoever tuned on the problem's horizon sees whether the operator's advantage over the
classical method of its N holds over the run it will do. The advantage is ours to define:
the mean over states of log10(J_i / J_i(AB-N)), in decades, negative where the operator
is better; it holds over H if it is negative there.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from ..engine.validate import check_compiled
from ..operators import OPERATORS
from ..registry import get_problem
from . import parse
from .operator_arg import add_operator_arguments, operator_in_family, warn_inconsistent
from .table import fmt, json_number, render

NAME = "simulate"
HELP = ("run an operator under the problem's input or any other, over any horizon, beside the "
        "RK4 reference; writes the trajectory (CSV) and a figure")
EXAMPLE = ("python -m arso_bench simulate --problem aircraft6 --lambdas 1.50358,-0.503 "
           "--horizon 200 --out sim")


def add_arguments(parser):
    add_operator_arguments(parser)
    parser.add_argument("--horizon", type=parse.period,
                        help="seconds (default: the problem's, or what --input covers); "
                             "Adams-Bashforth N then runs beside the operator over it")
    parser.add_argument("--input", type=parse.file_to_read,
                        metavar="FILE.csv",
                        help="input samples u(kT), one row per period, a header naming the "
                             "problem's inputs (default: the problem's own control)")
    parser.add_argument("--out", type=parse.directory_to_write, metavar="DIR",
                        help="write DIR/trajectory.csv and DIR/trajectory.png")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    from ..engine.trajectory import run as run_trajectory

    problem_name, label, lambdas = operator_in_family(args)
    problem = get_problem(problem_name)
    check_compiled(problem)
    warn_inconsistent(lambdas)
    U = read_input(args.input, problem) if args.input is not None else None
    tr = run_trajectory(problem, lambdas, U, args.horizon)
    ab = beside_ab(problem, tr, U) if args.horizon is not None else None
    err = np.abs(tr.x - tr.ref)
    summary = {
        "problem": problem.name, "variant": problem.variant, "operator": label,
        "lambdas": list(tr.lambdas), "T": problem.T, "horizon": tr.problem.horizon,
        "samples": tr.problem.M, "input": args.input or "the problem's control",
        "aborted_at": tr.aborted_at,
        "J": {s: json_number(v) for s, v in zip(problem.state_names, tr.J)},
        "max_error": {s: json_number(v) for s, v in
                      zip(problem.state_names, np.nanmax(err, axis=0))}}
    if ab is not None:
        summary["ab"] = ab
    if args.out is not None:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise parse.UsageError(f"cannot create {out}: {exc.strerror}") from None
        write_csv(tr, out / "trajectory.csv")
        from ..analysis.trajectory_plot import plot_trajectory

        plot_trajectory(tr, label, out / "trajectory.png")
        summary["files"] = [str(out / "trajectory.csv"), str(out / "trajectory.png")]
    if args.json:
        print(json.dumps(summary))
        return 0
    print(f"{problem.name} ({problem.variant}), {label} "
          f"({', '.join(repr(v) for v in tr.lambdas)}), T = {problem.T:g} s, "
          f"{summary['horizon']:g} s = {summary['samples']} samples, input: {summary['input']}")
    print(render(["state", "J (RMS error)", "max |error|"]
                 + ([f"J {ab['name'].upper()}"] if ab else []),
                 [[f"{s.name} [{s.unit}]", fmt(summary["J"][s.name], 4),
                   fmt(summary["max_error"][s.name], 4)]
                  + ([fmt(ab["J"][s.name], 4)] if ab else []) for s in problem.states]))
    if tr.aborted_at is not None:
        print(f"aborted at t = {tr.aborted_at:g} s: a state left its bounds")
    if args.horizon is not None:
        print(advantage_line(ab, len(tr.lambdas), summary["horizon"]))
    for f in summary.get("files", []):
        print(f"wrote {f}")
    return 0


def decades(J, J_ab) -> float | None:
    """Mean over states of log10(J_i / J_i(AB-N)); None where either run aborted."""
    J, J_ab = np.asarray(J, dtype=float), np.asarray(J_ab, dtype=float)
    if not (np.isfinite(J).all() and np.isfinite(J_ab).all()):
        return None
    tiny = np.finfo(float).tiny  # an exact state (J_i = 0) would make the log infinite
    return float(np.mean(np.log10(np.maximum(J, tiny) / np.maximum(J_ab, tiny))))


def beside_ab(problem, tr, U) -> dict | None:
    """AB-N over the run's horizon and input, and the operator's advantage over it there
    and over the default horizon; None where there is no AB-N (N > 6)."""
    from ..engine.trajectory import run as run_trajectory

    name = f"ab{len(tr.lambdas)}"
    if name not in OPERATORS:
        return None
    lam_ab = OPERATORS[name].lambdas
    tr_ab = run_trajectory(problem, lam_ab, U, tr.problem.horizon)
    short, short_ab = (run_trajectory(problem, lam, U, None) for lam in (tr.lambdas, lam_ab))
    here, there = decades(tr.J, tr_ab.J), decades(short.J, short_ab.J)
    return {"name": name, "lambdas": list(lam_ab),
            "J": {s: json_number(v) for s, v in zip(problem.state_names, tr_ab.J)},
            "decades": json_number(here) if here is not None else None,
            "default_horizon": short.problem.horizon,
            "decades_default_horizon": json_number(there) if there is not None else None,
            "advantage_holds": None if here is None or there is None or there >= 0
            else here < 0}


def advantage_line(ab: dict | None, N: int, horizon: float) -> str:
    """One line: the operator against AB-N over the default horizon and over ``horizon``, and
    whether its advantage holds."""
    if ab is None:
        return f"no Adams-Bashforth method of N = {N} to compare with (AB1 to AB6)"
    AB, h0 = ab["name"].upper(), ab["default_horizon"]
    here, there = ab["decades"], ab["decades_default_horizon"]
    if here is None or there is None:
        return (f"against {AB}: a run aborted over {h0:g} s or {horizon:g} s, "
                "no comparison of errors")
    head = (f"against {AB}: {there:+.3g} decades over {h0:g} s, {here:+.3g} over "
            f"{horizon:g} s (mean log10 J_i / J_i({AB}))")
    if there >= 0:
        return f"{head}: no advantage over {AB} to hold"
    return f"{head}: the advantage " + ("holds" if here < 0 else "does not hold") + \
        f" over {horizon:g} s"


def read_input(path: str, problem) -> np.ndarray:
    """Rows u(kT) from a CSV whose header names the problem's inputs (a ``t`` column, if
    present, must be 0, T, 2T, ...)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as exc:
        raise parse.UsageError(f"cannot read {path}: {exc.strerror}") from None
    if not rows:
        raise parse.UsageError(f"{path} is empty")
    header = [h.strip() for h in rows[0]]
    want = list(problem.inputs)
    names = header[1:] if header[:1] == ["t"] else header
    if names != want:
        raise parse.UsageError(f"{path}: header {','.join(header)!r}; expected "
                               f"{','.join(want)!r}, optionally after a t column")
    try:
        data = np.array([[float(v) for v in row] for row in rows[1:] if row], dtype=float)
    except ValueError as exc:
        raise parse.UsageError(f"{path}: {exc}") from None
    if data.size == 0 or data.shape[1] != len(header):
        raise parse.UsageError(f"{path}: rows must have {len(header)} numbers each")
    if header[0] == "t":
        expected = np.arange(len(data)) * problem.T
        if not np.allclose(data[:, 0], expected, rtol=0, atol=1e-9 * max(1.0, expected[-1])):
            raise parse.UsageError(f"{path}: column t must be 0, T, 2T, ... with T = "
                                   f"{problem.T:g} s")
        data = data[:, 1:]
    return data


def write_csv(tr, path: Path) -> None:
    """t, the inputs, and per state the run, the reference and their difference."""
    p = tr.problem
    U = np.vstack([tr.U, np.full((1, p.r), np.nan)])  # no input is applied at the last sample
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", *p.inputs, *(f"x_{s}" for s in p.state_names),
                    *(f"ref_{s}" for s in p.state_names), *(f"err_{s}" for s in p.state_names)])
        for k in range(len(tr.t)):
            w.writerow([repr(float(v)) for v in
                        (tr.t[k], *U[k], *tr.x[k], *tr.ref[k], *(tr.x[k] - tr.ref[k]))])
