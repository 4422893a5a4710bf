"""``simulate``: an operator's run under any input history and horizon, beside RK4."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from ..engine.validate import check_compiled
from ..registry import get_problem
from . import parse
from .operator_arg import add_operator_arguments, operator_in_family
from .table import fmt, json_number, render

NAME = "simulate"
HELP = ("run an operator under the problem's input or any other, over any horizon, beside the "
        "RK4 reference; writes the trajectory (CSV) and a figure")
EXAMPLE = ("python -m arso_bench simulate --problem aircraft6 --lambdas 1.50358,-0.503 "
           "--horizon 200 --out sim")


def add_arguments(parser):
    add_operator_arguments(parser)
    parser.add_argument("--horizon", type=parse.period,
                        help="seconds (default: the problem's, or what --input covers)")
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
    U = read_input(args.input, problem) if args.input is not None else None
    tr = run_trajectory(problem, lambdas, U, args.horizon)
    err = np.abs(tr.x - tr.ref)
    summary = {
        "problem": problem.name, "variant": problem.variant, "operator": label,
        "lambdas": list(tr.lambdas), "T": problem.T, "horizon": tr.problem.horizon,
        "samples": tr.problem.M, "input": args.input or "the problem's control",
        "aborted_at": tr.aborted_at,
        "J": {s: json_number(v) for s, v in zip(problem.state_names, tr.J)},
        "max_error": {s: json_number(v) for s, v in
                      zip(problem.state_names, np.nanmax(err, axis=0))}}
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
    print(render(["state", "J (RMS error)", "max |error|"],
                 [[f"{s.name} [{s.unit}]", fmt(summary["J"][s.name], 4),
                   fmt(summary["max_error"][s.name], 4)] for s in problem.states]))
    if tr.aborted_at is not None:
        print(f"aborted at t = {tr.aborted_at:g} s: a state left its bounds")
    for f in summary.get("files", []):
        print(f"wrote {f}")
    return 0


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
