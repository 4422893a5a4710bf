"""``pareto``: the N = 2 Pareto set of J, its figures, and the share of it optimizers reach."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from ..analysis import pareto_figures
from ..analysis.final_points import final_points
from ..analysis.hypervolume import hypervolume
from ..analysis.improvement import dominance_margin, uniform_improvement
from ..analysis.nondominated import dominated_by
from ..analysis.normalised_objectives import log_J_function, normalised
from ..analysis.pareto import ADAMS_BASHFORTH_2, pareto_set
from ..engine.simulation import performance_index
from ..registry import get_problem
from . import parse
from .table import fmt, json_number, render

NAME = "pareto"
HELP = ("the non-dominated set of J over N = 2 operators, its figures, and the hypervolume "
        "share of it each optimizer's runs reach")
EXAMPLE = "python -m arso_bench pareto --problem aircraft6 --runs results/runs.jsonl --out results"
# A grid of MAX_GRID^2 points is 10^8 evaluations, minutes; beyond it, nonsense.
MAX_GRID = 10**4
MAX_WEIGHTS = 10**6
FIGURES = (("pareto_lambda.png", pareto_figures.lambda_figure),
           ("pareto_pairs.png", pareto_figures.pairs_figure),
           ("pareto_parallel.png", pareto_figures.parallel_figure))


def add_arguments(parser):
    parser.add_argument("--problem", required=True, type=parse.name("problem"),
                        help="problem name, optionally NAME:INPUT")
    parser.add_argument("--runs", type=parse.runs,
                        help="a store's runs.jsonl: judge its N = 2 final points")
    parser.add_argument("--out", type=parse.directory_to_write,
                        help="write the figures and pareto.json into this directory")
    parser.add_argument("--grid", default="300", type=parse.integer(2, MAX_GRID),
                        help="dense grid points per axis (default: %(default)s)")
    parser.add_argument("--weights", default="100", type=parse.integer(1, MAX_WEIGHTS),
                        help="at most this many scalarisation weights (default: %(default)s)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    problem = get_problem(args.problem)
    from ..harness.store import read_records
    from .report import warnings_as_lines

    grid, weights = args.grid, args.weights
    with warnings_as_lines():
        records = read_records(args.runs) if args.runs else None
    out = Path(args.out) if args.out else None

    pset = pareto_set(problem, grid=grid, weights=weights)
    runs = final_points(records, problem, 2) if records is not None else []
    stale = sum(int(r.stale.sum()) for r in runs)
    if stale:
        print(f"arso-bench: warning: {stale} runs' recorded J differ from J of their lambdas "
              f"on {problem.name} as it is now (another version of the problem); they are "
              "left out of the hypervolumes", file=sys.stderr)
    doc = _document(problem, pset, runs)
    if out is not None:
        try:
            out.mkdir(parents=True, exist_ok=True)
            for name, draw in FIGURES:
                draw(pset, problem, runs, path=out / name)
            doc["figures"] = [str(out / name) for name, _ in FIGURES]
            (out / "pareto.json").write_text(json.dumps(doc) + "\n")
        except OSError as exc:
            raise parse.UsageError(f"--out {out}: {exc.strerror or exc}") from None
    if args.json:
        print(json.dumps(doc))
    else:
        _print(problem, doc)
    return 0


def _document(problem, pset, runs) -> dict:
    f = pset.f
    hv_ref = hypervolume(f)
    ab2_J = performance_index(problem, ADAMS_BASHFORTH_2)
    ab2_f = normalised(ab2_J, pset.J_scale)
    improvement, improved = uniform_improvement(
        problem, log_J_function(problem, pset.J_scale), ADAMS_BASHFORTH_2, pset.J_scale)
    hv_ab2 = hypervolume(ab2_f)
    share = lambda hv: hv / hv_ref if hv_ref > 0 and np.isfinite(hv) else None
    return {
        "problem": problem.name, "variant": problem.variant, "N": 2,
        "states": [{"name": s.name, "unit": s.unit} for s in problem.states],
        "J_scale": [float(v) for v in pset.J_scale],
        "set": {
            "count": len(f), "grid": pset.grid, "box": pset.box.tolist(),
            "on_box_edge": pset.on_box_edge, "evaluations": pset.evaluations,
            "seconds": pset.seconds, "lambdas": pset.lambdas.tolist(),
            "J": [[json_number(v) for v in row] for row in pset.J],
            "source": [str(s) for s in pset.source]},
        "minimisers": [{
            "state": s.name, "unit": s.unit, "lambdas": pset.minimisers[i].tolist(),
            "J": float(pset.J[np.argmin(f[:, i]), i]), "f": float(f[:, i].min())}
            for i, s in enumerate(problem.states)],
        "adams_bashforth_2": {
            "lambdas": ADAMS_BASHFORTH_2.tolist(), "J": [json_number(v) for v in ab2_J],
            "dominated_by": int(dominated_by(f, ab2_f[None, :]).sum()),
            "margin": dominance_margin(ab2_f, f),
            "nearest": float(np.min(np.linalg.norm(pset.lambdas - ADAMS_BASHFORTH_2, axis=1))),
            "uniform_improvement": improvement, "improved_lambdas": improved.tolist(),
            "hypervolume": hv_ab2, "share": share(hv_ab2)},
        "hypervolume": {
            "space": "f_i = log10(J_i / s_i), s_i each state's signal; reference point f = 0",
            "reference_set": hv_ref,
            "optimizers": [{
                "optimizer": r.optimizer, "runs": len(r.seeds), "stale": int(r.stale.sum()),
                "without_point": int((~np.isfinite(r.f).all(axis=1)).sum()),
                "median": json_number(r.hypervolume_median),
                "share_median": share(r.hypervolume_median),
                "union": r.hypervolume_union, "share_union": share(r.hypervolume_union),
                "per_seed": [{"seed": int(s), "status": str(st), "stale": bool(old),
                              "hypervolume": json_number(hv),
                              "lambdas": [json_number(v) for v in lam]}
                             for s, st, old, hv, lam in zip(r.seeds, r.status, r.stale,
                                                            r.hypervolume_runs, r.lambdas)]}
                for r in runs]}}


def _print(problem, doc):
    s, box = doc["set"], np.array(doc["set"]["box"])
    sources = dict(zip(*np.unique(s["source"], return_counts=True)))
    print(f"{problem.name} ({problem.variant}), N = 2: {s['count']} non-dominated operators "
          f"among {s['evaluations']} evaluated in {s['seconds']:.1f} s")
    print(f"  dense grid {s['grid']} x {s['grid']} over lambda_0 in [{box[0, 0]:.3f}, "
          f"{box[0, 1]:.3f}], lambda_1 in [{box[1, 0]:.3f}, {box[1, 1]:.3f}]; found by "
          + ", ".join(f"{k} {v}" for k, v in sorted(sources.items()))
          + ("" if s["on_box_edge"] == 0 else
             f"; {s['on_box_edge']} points on the box edge: the set may extend beyond it"))
    print("\nleast J_i over the set (f = log10(J_i / s_i), s_i the state's signal)")
    print(render(["state", "lambda_0", "lambda_1", "J_i", "f [decades]"], [
        [f"J{i + 1} {m['state']} [{m['unit']}]", f"{m['lambdas'][0]:.5f}",
         f"{m['lambdas'][1]:.5f}", fmt(m["J"]), f"{m['f']:.3f}"]
        for i, m in enumerate(doc["minimisers"])]))
    a = doc["adams_bashforth_2"]
    member = a["dominated_by"] == 0
    print("\nAdams-Bashforth 2 (1.5, -0.5): "
          + ("a member of the set" if member else
             f"dominated by {a['dominated_by']} set point{'s' * (a['dominated_by'] > 1)}")
          + f"; the most uniform improvement on it makes every J_i better by "
          f"{max(a['uniform_improvement'], 0.0):.2g} decades, at lambda = "
          + ", ".join(f"{v:.5f}" for v in a["improved_lambdas"])
          + f"; the nearest set point is {a['nearest']:.2g} away in lambda")
    h = doc["hypervolume"]
    print(f"\nhypervolume in {h['space']} [decades^{len(doc['states'])}]")
    rows = [["reference set", str(s["count"]), "", "", fmt(h["reference_set"], 4), "1"],
            ["Adams-Bashforth 2", "", "", "", fmt(a["hypervolume"], 4), fmt(a["share"])]]
    for o in h["optimizers"]:
        notes = [f"{o[k]} {label}" for k, label in (("without_point", "no point"),
                                                     ("stale", "stale")) if o[k]]
        rows.append([o["optimizer"], f"{o['runs']} runs" + (
            f" ({', '.join(notes)})" if notes else ""),
            fmt(o["median"], 4), fmt(o["share_median"]), fmt(o["union"], 4),
            fmt(o["share_union"])])
    print(render(["", "points", "median per run", "share", "all together", "share"], rows))
    if "figures" in doc:
        print("\nwrote " + ", ".join(doc["figures"]))
