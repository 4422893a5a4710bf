"""The report's tables, as Markdown and CSV, from the store's records and problems' facts.

- ``summary_table``: per optimizer and N, the final score, shares and runtimes to the best
  known, evaluations, wall time, share on the dominance front.
- ``best_table``: the best known run per N.
- ``table_1a``: the best ARSO run per N, lambdas and J, beside the paper's ARSO-N columns
  and the best run of any optimizer at that N.
- ``table_1b``: the classical operators' J beside the paper's Table 1b columns; for a
  problem without them, Adams-Bashforth 1 to N + 1, Milne-Reynolds and RK4 at its own T.
"""
from __future__ import annotations

import csv
import io
import math

from .runtimes import DISTANCES, best_known, label, score_of
from .uncertainty import interval_text


def num(value, digits: int = 3) -> str:
    if value is None:
        return "-"
    if isinstance(value, float) and math.isnan(value):
        return "-"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return f"{value:.{digits}g}"


def decades(value) -> str:
    """A score or a distance in decades, three decimals."""
    return num(value) if value is None or not math.isfinite(value) else f"{value:+.3f}"


def evals(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{value:.0f}"


def markdown(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(
        " --- " if i == 0 else " ---: " for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(map(str, r)) + " |" for r in rows]
    return "\n".join(lines)


def summary_csv(rows: list[dict]) -> str:
    out = io.StringIO()
    if rows:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()}
                         for r in rows)
    return out.getvalue()


def summary_table(rows: list[dict]) -> str:
    header = ["optimizer", "N", "runs", "errors", "median score", "IQR"] + \
             [f"within {d:g}" for d in DISTANCES] + [f"evals to {d:g}" for d in DISTANCES] + \
             ["median evals", "median wall s", "on front"]
    body = []
    for r in sorted(rows, key=lambda r: (r["N"], r["score_median"], r["optimizer"])):
        body.append([r["optimizer"], r["N"], r["runs"], r["errors"] or "",
                     decades(r["score_median"]),
                     f"{decades(r['score_q25'])} .. {decades(r['score_q75'])}"]
                    + [interval_text(r[f"share_within_{d:g}"], r["runs"]) for d in DISTANCES]
                    + [evals(r[f"evals_to_{d:g}"]) for d in DISTANCES]
                    + [evals(r["evaluations_median"]), f"{r['wall_seconds_median']:.2f}",
                       interval_text(r["share_on_front"], r["runs"])])
    return markdown(header, body)


def lambdas_text(lambdas) -> str:
    return "-" if lambdas is None else ", ".join(f"{v:.6g}" for v in lambdas)


def best_table(records: list[dict], problem: str) -> str:
    rows = []
    for (p, N), r in sorted(best_known(records).items()):
        if p == problem:
            rows.append([N, decades(score_of(r)), label(r), r["seed"], lambdas_text(r["lambdas"])])
    return markdown(["N", "best score", "optimizer", "seed", "lambda (newest first)"], rows)


def state_labels(facts: dict) -> list[str]:
    return [f"J{i + 1} {s['name']} [{s['unit']}]" for i, s in enumerate(facts["states"])]


def best_arso(records: list[dict], problem: str) -> dict[int, dict]:
    """The lowest-score run of the optimizer ``arso`` (any options) per N."""
    arso = [r for r in records if r["problem"] == problem and r["optimizer"] == "arso"]
    return {N: r for (_, N), r in best_known(arso).items()}


def table_1a(records: list[dict], problem: str, facts: dict) -> str:
    best = best_arso(records, problem)
    anyone = {N: r for (p, N), r in best_known(records).items() if p == problem}
    paper = {p["label"]: p for p in facts["published"]}
    header, columns = ["row"], []
    for N in sorted(set(best) | set(anyone)):
        if N in best:
            header.append(f"ARSO-{N} ours")
            columns.append((best[N]["lambdas"], best[N]["J"], score_of(best[N])))
        if N in anyone and anyone[N] is not best.get(N):
            header.append(f"best N={N}: {label(anyone[N])}")
            columns.append((anyone[N]["lambdas"], anyone[N]["J"], score_of(anyone[N])))
        if f"ARSO-{N}" in paper:
            p = paper[f"ARSO-{N}"]
            header.append(f"ARSO-{N} paper")
            columns.append((p["lambdas"], p["J"], None))
    rows = [[name] + [num(J[i]) if J and i < len(J) else "-" for _, J, _ in columns]
            for i, name in enumerate(state_labels(facts))]
    rows.append(["score [decades]"] + [decades(s) for _, _, s in columns])
    rows.append(["lambda"] + [lambdas_text(lam) for lam, _, _ in columns])
    return markdown(header, rows)


def table_1b(facts: dict, N_max: int | None = None) -> str:
    """Each classical operator beside the paper's column for the same operator and T, if
    any; the paper's other columns after them. Adams-Bashforth k is shown for k <= N_max + 1
    (all stored ones if N_max is None); each column names its cost, derivative evaluations
    per simulated second, and RK4 the input it holds."""
    paper = [p for p in facts["published"] if not p["label"].startswith("ARSO")]
    columns, used = [], set()
    for o in facts["classical"]:
        k = o["operator"][2:]
        if o["operator"].startswith("ab") and k.isdigit() and N_max is not None \
                and int(k) > N_max + 1:
            continue
        rate = o["evals_per_step"] / o["T"]
        hold = ", u held at u(kT)" if o["operator"] == "rk4" else ""
        columns.append(dict(name=f"{o['operator']} T={o['T']:g} s ({rate:g} evals/s{hold})",
                            J=o["J"], ours=True, score=o["score"], rate=rate))
        for k, p in enumerate(paper):
            if k not in used and p["operator"] == o["operator"] and \
                    (p["T"] or facts["T"]) == o["T"]:
                used.add(k)
                columns.append(dict(name=f"paper {p['label']}", J=p["J"], ours=False))
    columns += [dict(name=f"paper {p['label']}" + (f" T={p['T']:g} s" if p["T"] else ""),
                     J=p["J"], ours=False) for k, p in enumerate(paper) if k not in used]
    rows = [[name] + [_J(c, i) for c in columns] for i, name in enumerate(state_labels(facts))]
    rows.append(["score [decades]"] + [decades(c["score"]) if c["ours"] else "-"
                                             for c in columns])
    rows.append(["derivative evals / s"] + [num(c["rate"]) if c["ours"] else "-"
                                            for c in columns])
    return markdown(["row"] + [c["name"] for c in columns], rows)


def _J(column: dict, i: int) -> str:
    J = column["J"]
    if i >= len(J) or J[i] is None:
        return "aborted" if column["ours"] else "-"
    return num(J[i])
