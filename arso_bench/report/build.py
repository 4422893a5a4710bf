"""``build``: every table and figure of a store, from its files alone.

Reads ``runs.jsonl``, ``traces.jsonl``, ``sweep.json`` and ``problems.json``; writes
``summary.csv``, ``report.md`` and ``figures/*.png`` beside them. A problem missing from
``problems.json`` (a sweep interrupted before it was written) has its facts computed here,
which needs the problem's plugin, and stored.
"""
from __future__ import annotations

from collections import Counter

from ..harness.store import Store
from ..harness.sweep import store_facts
from ..scoring import MEANING
from . import card, dominance, easel, figures, held_out, protocol, statistics, tables, units
from .cells import best_scores
from .families import families_table
from .runtimes import DISTANCES, ECDF_DISTANCES, as_arrays, label, summary

FIGURES = (("convergence", "best score so far against evaluations"),
           ("scaling", "final score and runtime against N"),
           ("fig4", "J of the best ARSO run and of the best run of any optimizer per N, "
                    "normalised (the paper's Fig. 4)"),
           ("ecdf", "runtime ECDF over targets"),
           ("landscape-N2", "final lambdas of the N = 2 runs over the score"))


def slug(problem: str) -> str:
    """The problem's name as part of a file name: an FMU problem names a path."""
    return problem.replace(":", "-").replace("/", "-").replace("\\", "-")


def build(directory, jobs: int | None = None) -> dict:
    """Write the report of the store in ``directory``, its figures drawn by ``jobs``
    processes (:func:`arso_bench.report.easel.draw`; default: one per core).

    Returns
    -------
    dict
        ``rows`` (the summary, one dict per problem, optimizer and N), ``markdown`` (the
        text of report.md) and ``paths`` (every file written).
    """
    store = Store(directory)
    records, directory = store.records, store.directory
    traces = {k: as_arrays(t) for k, t in store.traces.items()}
    problems = sorted({r["problem"] for r in records})
    facts = store.read_json("problems.json") or {}
    missing = [p for p in problems if p not in facts]
    if missing:
        facts = store_facts(store, missing)
    base: dict = {}
    for (p, _, N), v in best_scores(records).items():
        base[(p, N)] = min(base.get((p, N), v), v)
    rows = summary(records, traces, base)
    paths = [directory / "summary.csv", directory / "report.md"]
    store.write_text("summary.csv", tables.summary_csv(rows))
    (directory / "figures").mkdir(exist_ok=True)
    record = statistics.section(records, traces, directory, suite_title(problems))
    pending = record["pending"]
    parts = [_header(store, records, units.old_units(records, facts)), record["top"],
             protocol.section(records)]
    for problem in problems:
        runs = [r for r in records if r["problem"] == problem]
        f = facts.get(problem)
        parts.append(_section(problem, runs, [r for r in rows if r["problem"] == problem], f))
        title = problem if f is None else f"{f['name']} ({f['variant']})"
        drawn = _figures(runs, traces, f, title)
        links = []
        for name, caption in FIGURES:
            if name in drawn:
                path = directory / "figures" / f"{slug(problem)}-{name}.png"
                pending.append((drawn[name], path))
                links.append(f"![{caption}](figures/{path.name})\n\n*{caption} "
                             f"({len(runs)} runs)*")
        parts.append("### Figures\n\n" + "\n\n".join(links))
    parts += [record["body"], dominance.section(records), held_out.section(records),
              card.section(records),
              _endings(records), _errors(records)]
    text = "\n\n".join(p for p in parts if p) + "\n"
    paths += easel.draw(pending, jobs)
    store.write_text("report.md", text)
    return {"rows": rows, "markdown": text, "paths": paths}


def _figures(runs: list[dict], traces: dict, f: dict | None, title: str) -> dict:
    """The figures of one problem, by name: each a function of the path to draw to (drawn
    later, see :mod:`.easel`)."""
    drawn = {"convergence": lambda p: figures.convergence(runs, traces, title, p),
             "scaling": lambda p: figures.scaling(runs, traces, title, p),
             "ecdf": lambda p: figures.ecdf(runs, traces, title, p)}
    if f is not None:
        drawn["fig4"] = lambda p: figures.fig4(runs, f, title, p)
        if any(r["N"] == 2 for r in runs):
            drawn["landscape-N2"] = lambda p: figures.landscape(runs, f, title, p)
    return drawn


def suite_title(problems: list[str]) -> str:
    return ", ".join(problems) if len(problems) <= 3 else f"{len(problems)} problems"


def _header(store: Store, records: list[dict], old: list[str]) -> str:
    status = Counter(r["status"] for r in records)
    budgets = sorted({r["budget"] for r in records})
    seeds = Counter((r["problem"], label(r), r["N"]) for r in records)
    lines = [f"# arso-bench report: {store.directory.name}", "",
             f"{len(records)} runs ({', '.join(f'{n} {s}' for s, n in sorted(status.items()))}); "
             f"{len({label(r) for r in records})} optimizers; "
             f"N = {', '.join(map(str, sorted({r['N'] for r in records})))}; "
             f"{_span(seeds.values())} seeds per (optimizer, N); "
             f"budget {', '.join(map(str, budgets))} evaluations.", ""]
    sessions = (store.read_json("sweep.json") or {}).get("sessions", [])
    for s in sessions:
        lines.append(f"- sweep started {s['started']} on {s['host']} ({s['cpu_count']} cores), "
                     f"{s.get('executor', '?')} executor, {s.get('jobs', '?')} jobs: "
                     f"{s['runs_done']} runs in {s.get('elapsed_seconds', 0):.0f} s"
                     + ("" if s.get("complete") else " (did not complete)")
                     + (f"; `{' '.join(s['argv'])}`" if s.get("argv") else ""))
    meaning = MEANING if not old else (
        f"mean over states of log10(J_i / J_i(forward difference)) on {', '.join(old)}, the "
        "unit of the score when this store was made (today's is each state's signal, "
        "docs/problems.md, 'The score'), 0 is forward difference")
    lines += ["", f"Score: {meaning}; lower is better. 'within d': share of runs whose final "
              "score is within d decades of the target base for that problem and N (its "
              "reference, see Protocol). 'evals to d': median evaluations until "
              "the best so far got there, counting runs that never did as infinite (so '-' "
              "means fewer than half did). 'on front': share of runs whose final J no other "
              "run at that N dominates (every J_i <= and one <). Shares are followed by their "
              "95 % Clopper-Pearson interval in percent. Runtime ECDF targets: "
              f"{len(ECDF_DISTANCES)} distances from {ECDF_DISTANCES[0]:g} to "
              f"{ECDF_DISTANCES[-1]:g} decades. Distances of the shares: "
              f"{', '.join(f'{d:g}' for d in DISTANCES)}. Evaluations are the objective's "
              "count: a value 1, a value with its gradient 2, with gradient and Hessian 2 + N."]
    return "\n".join(lines)


def _span(values) -> str:
    lo, hi = min(values, default=0), max(values, default=0)
    return f"{lo}" if lo == hi else f"{lo} to {hi}"


def _section(problem: str, runs: list[dict], rows: list[dict], facts: dict | None) -> str:
    head = f"## {problem}"
    if facts is not None:
        head += (f"\n\n{facts['summary']} ({facts['citation']}); T = {facts['T']:g} s, "
                 f"horizon {facts['horizon']:g} s.")
    parts = [head, "### Best known per N", tables.best_table(runs, problem),
             "### Final score per optimizer and N", tables.summary_table(rows)]
    by_family = families_table(runs, rows)
    if by_family:
        parts += ["### Families side by side", by_family]
    if facts is None:
        parts.append("(problems.json has no entry for this problem: Tables 1a, 1b omitted.)")
        return "\n\n".join(parts)
    paper = [p for p in facts["published"] if p["label"].startswith("ARSO")]
    parts += ["### Table 1a analog: the best ARSO run per N, beside the best of any optimizer" +
              ("" if paper else " (the problem publishes no ARSO-N columns: ours only)"),
              tables.table_1a(runs, problem, facts),
              "### Table 1b analog: classical operators",
              tables.table_1b(facts, max((r["N"] for r in runs), default=None))]
    return "\n\n".join(parts)


def _endings(records: list[dict]) -> str:
    """Why the runs that stopped by themselves stopped, in the methods' own words: a method
    that converged and one that gave up both end "done"."""
    ends = Counter((label(r), r["message"]) for r in records
                   if r["status"] == "done" and r.get("message"))
    if not ends:
        return ""
    rows = [[name, n, message.replace("|", "/")[:200]] for (name, message), n in
            sorted(ends.items())]
    return ("## How the runs that stopped by themselves ended\n\n"
            + tables.markdown(["optimizer", "runs", "the method's reason"], rows))


def _errors(records: list[dict]) -> str:
    errors = Counter((label(r), r["message"]) for r in records if r["status"] == "error")
    if not errors:
        return ""
    rows = [[name, n, message.replace("|", "/")[:200]] for (name, message), n in
            sorted(errors.items())]
    return "## Errors\n\n" + tables.markdown(["optimizer", "runs", "message"], rows)
