"""The statistics of record of a store, as Markdown and figures: the answer to "which method,
and how sure?", aRT tables per cell on both cost axes, ranks and tests, profiles.

Ours: the method recommended for a cell is the one with the lowest aRT (evaluations) to the
tightest distance of DISTANCES that any optimizer reached there; how sure is said by the
share of its runs that reached it (Clopper-Pearson), the spread of its restarted runtimes,
and the rank-sum test of its final scores against the runner-up's, Holm-adjusted over every
pair of the cell.
"""
from __future__ import annotations

import math

import numpy as np

from . import ert, ranking, suite_figures
from .cells import AXES, by_cell, name
from .runtimes import DISTANCES, score_of
from .tables import decades, markdown, num
from .uncertainty import LEVEL, share_text

FIGURES = (("art-evaluations", "aRT / N against N, band 10-90 % of restarted runtimes"),
           ("art-cpu", "aRT in CPU seconds against N"),
           ("ecdf-suite-evaluations", "runtime ECDF per N over targets and instances, "
                                      "evaluations / N, with the virtual best solver"),
           ("ecdf-suite-cpu", "the same against CPU seconds / N"),
           ("data-profiles", "Moré-Wild data profiles, tau = 1e-1, 1e-3, 1e-5"),
           ("data-profiles-cpu", "data profiles against CPU seconds"),
           ("performance-profiles", "Dolan-Moré performance profiles (evaluations)"),
           ("performance-profiles-cpu", "performance profiles (CPU seconds)"),
           ("critical-difference", "Friedman mean ranks with Nemenyi's critical difference"))


def cost(value: float, axis: str) -> str:
    if not math.isfinite(value):
        return "-" if math.isnan(value) else "inf"
    return f"{value:.0f}" if axis == "evaluations" else num(value)


def section(records: list[dict], traces: dict, directory, title: str,
            draw: bool = True) -> dict:
    """``top`` (the recommendation, for the head of report.md), ``body`` (the tables) and
    ``paths`` (figures written to ``directory/figures``, none unless ``draw``)."""
    arts = {axis: ert.table(records, traces, DISTANCES, axis) for axis in AXES}
    cells = by_cell(records)
    tests = {key: ranking.rank_sums({o: [score_of(r) for r in runs]
                                     for o, runs in optimizers.items()})
             for key, optimizers in cells.items()}
    body = [_intro(records)]
    for key, optimizers in cells.items():
        body.append(_cell(key, optimizers, arts, tests[key]))
    friedman_text, friedman = _friedman(cells)
    body.append(friedman_text)
    paths = []
    if draw and records:
        paths, links = _figures(records, traces, arts, friedman, directory, title)
        body.append("### Figures of record\n\n" + "\n\n".join(links))
    return {"top": _top(cells, arts["evaluations"], tests), "body": "\n\n".join(body),
            "paths": paths}


def _leaders(rows: list[dict]) -> tuple[float, list[dict]]:
    """The tightest distance some optimizer reached, and the rows there by aRT."""
    for d in sorted(DISTANCES):
        here = sorted((r for r in rows if r["distance"] == d and math.isfinite(r["art"])),
                      key=lambda r: (r["art"], r["optimizer"]))
        if here:
            return d, here
    return math.nan, []


def _pair(tests: list[dict], a: str, b: str) -> dict:
    return next(t for t in tests if {t["a"], t["b"]} == {a, b})


def _top(cells: dict, rows: list[dict], tests: dict) -> str:
    lines = ["## Which method, and how sure", "",
             "Per problem and N: the optimizer with the lowest aRT (expected evaluations with "
             "restarts) to the tightest target any optimizer reached; 'reached' with its "
             f"{LEVEL:.0%} Clopper-Pearson interval; spread: 10-90 % of simulated restarted "
             "runtimes; p: two-sided rank-sum test of final scores against the runner-up, "
             "Holm-adjusted over every pair of optimizers of that problem and N.", ""]
    table = []
    for key, optimizers in cells.items():
        d, ranked = _leaders([r for r in rows if r["cell"] == key])
        if not ranked:
            table.append([name(key), "(no optimizer reached any target)"] + [""] * 6)
            continue
        a = ranked[0]
        nxt = ranked[1] if len(ranked) > 1 else None
        runs = optimizers[a["optimizer"]]
        p = _pair(tests[key], a["optimizer"], nxt["optimizer"])["p_holm"] if nxt else math.nan
        table.append([name(key), f"**{a['optimizer']}**", f"{d:g}",
                      f"{cost(a['art'], 'evaluations')} ({cost(a['p10'], 'evaluations')}-"
                      f"{cost(a['p90'], 'evaluations')})",
                      share_text(a["successes"], a["runs"]), distinct(runs),
                      "-" if nxt is None else f"{nxt['optimizer']}: "
                      f"{cost(nxt['art'], 'evaluations')}, "
                      f"{nxt['successes']}/{nxt['runs']}",
                      "-" if nxt is None else f"{p:.2g}" + (" *" if p <= ranking.ALPHA else "")])
    lines.append(markdown(["problem, N", "use", "target [decades]", "aRT (10-90 %)",
                           "reached (95 % CI)", "distinct runs", "runner-up: aRT, reached",
                           "p (Holm)"], table))
    Ns = sorted({k[2] for k in cells})
    lines += ["", "'*': the final scores differ at 5 % after Holm's correction; without it the "
              "two are not told apart by their final scores, only by their cost. 'distinct "
              "runs': runs that differ in evaluations, final score or lambdas; from a fixed "
              "start a deterministic method repeats one run for every seed, and the interval "
              "then speaks of seeds that changed nothing. This store has runs for N = "
              f"{', '.join(map(str, Ns))} only; for another N, run it."]
    return "\n".join(lines)


def distinct(runs: list[dict]) -> str:
    """``1 of 5``: how many of the runs differ in evaluations, final score or lambdas."""
    keys = {(r.get("evaluations"), r.get("score"), tuple(r.get("lambdas") or ())) for r in runs}
    return f"{len(keys)} of {len(runs)}"


def _intro(records: list[dict]) -> str:
    return "\n".join([
        "## Statistics of record", "",
        f"From {len(records)} runs. aRT (Hansen et al. 2012; COCO): the evaluations of all "
        "runs until they reached the target or ended, over the number that reached it: the "
        "expected cost with restarts, finite for a method that stops early if any of its runs "
        "got there. In brackets: 10 and 90 % percentiles of "
        f"{ert.SAMPLES} restarted runtimes simulated by drawing runs with replacement until "
        "one reaches the target (seed fixed). Targets: best known score of the problem and N "
        f"+ {', '.join(f'{d:g}' for d in DISTANCES)} decades. 'reached': runs that got there, "
        f"with the {LEVEL:.0%} Clopper-Pearson interval. Rank-sum: two-sided Mann-Whitney "
        "test of final scores against the best median, Holm-adjusted over every pair of the "
        "cell; '*' marks p <= 0.05. CPU seconds: each run's evaluations at its own CPU "
        "seconds per evaluation."])


def _cell(key: tuple, optimizers: dict, arts: dict, tests: list[dict]) -> str:
    rows = {axis: {(r["optimizer"], r["distance"]): r for r in arts[axis] if r["cell"] == key}
            for axis in AXES}
    medians = {o: float(np.median([score_of(r) for r in runs])) for o, runs in optimizers.items()}
    leader = min(medians, key=lambda o: (medians[o], o))
    tight = min(DISTANCES)
    order = sorted(optimizers, key=lambda o: (rows["evaluations"][(o, tight)]["art"],
                                              medians[o], o))
    header = ["optimizer", "runs", "median final"] + \
             [f"aRT to {d:g} (10-90 %)" for d in DISTANCES] + \
             [f"reached {d:g}" for d in DISTANCES] + ["rank-sum p vs best median (Holm)"]
    body = []
    for o in order:
        r = rows["evaluations"]
        p = "best median" if o == leader else _pair(tests, o, leader)["p_holm"]
        body.append([o, len(optimizers[o]), decades(medians[o])]
                    + [_art(r[(o, d)], "evaluations") for d in DISTANCES]
                    + [share_text(r[(o, d)]["successes"], r[(o, d)]["runs"]) for d in DISTANCES]
                    + [p if isinstance(p, str) else f"{p:.2g}" + (" *" if p <= 0.05 else "")])
    cpu = [[o] + [_art(rows["cpu_seconds"][(o, d)], "cpu_seconds") for d in DISTANCES]
           for o in order]
    significant = sum(t["p_holm"] <= ranking.ALPHA for t in tests)
    return "\n\n".join([
        f"### {name(key)}: aRT in evaluations", markdown(header, body),
        f"{significant} of {len(tests)} pairs of optimizers differ in final score at 5 % "
        "after Holm's correction.",
        f"### {name(key)}: aRT in CPU seconds",
        markdown(["optimizer"] + [f"aRT to {d:g} (10-90 %)" for d in DISTANCES], cpu)])


def _art(row: dict, axis: str) -> str:
    if not math.isfinite(row["art"]):
        return cost(row["art"], axis)
    return f"{cost(row['art'], axis)} ({cost(row['p10'], axis)}-{cost(row['p90'], axis)})"


def _friedman(cells: dict) -> tuple[str, dict | None]:
    """Friedman's test over the cells (blocks), on each optimizer's median final score."""
    common = sorted(set.intersection(*(set(o) for o in cells.values()))) if cells else []
    head = "### Ranks across the cells (Friedman, Nemenyi)"
    if len(cells) < 2 or len(common) < 3:
        return (f"{head}\n\nNot computed: it needs at least 2 cells (problem, N, budget) and "
                f"3 optimizers run on all of them; this store has {len(cells)} cells and "
                f"{len(common)} such optimizers."), None
    table = np.array([[np.median([score_of(r) for r in optimizers[o]]) for o in common]
                      for optimizers in cells.values()])
    res = ranking.friedman(table)
    order = np.argsort(res["ranks"])
    rows = [[common[j], f"{res['ranks'][j]:.2f}"] for j in order]
    text = (f"{head}\n\nBlocks: {len(cells)} cells ({', '.join(name(k) for k in cells)}), each "
            f"optimizer's median final score. Friedman chi2 = {num(res['statistic'])}, "
            f"p = {num(res['p'], 2)}; Nemenyi critical difference of mean ranks at 5 %: "
            f"{res['cd']:.2f} ({len(common)} optimizers, {len(cells)} blocks): two optimizers "
            "whose mean ranks differ by less are not told apart.\n\n"
            + markdown(["optimizer", "mean rank"], rows))
    return text, {**res, "names": common, "blocks": len(cells)}


def _figures(records, traces, arts, friedman, directory, title) -> tuple[list, list]:
    drawn = {
        "art-evaluations": lambda p: suite_figures.art_scaling(arts["evaluations"], DISTANCES,
                                                               title, p),
        "art-cpu": lambda p: suite_figures.art_scaling(arts["cpu_seconds"], DISTANCES, title, p),
        "ecdf-suite-evaluations": lambda p: suite_figures.ecdf_suite(records, traces,
                                                                     "evaluations", title, p),
        "ecdf-suite-cpu": lambda p: suite_figures.ecdf_suite(records, traces, "cpu_seconds",
                                                             title, p)}
    for kind in ("data", "performance"):
        for axis, tail in (("evaluations", ""), ("cpu_seconds", "-cpu")):
            drawn[f"{kind}-profiles{tail}"] = (
                lambda p, kind=kind, axis=axis: suite_figures.profiles(records, traces, kind,
                                                                       axis, title, p))
    if friedman is not None:
        drawn["critical-difference"] = lambda p: suite_figures.critical_difference(
            friedman["names"], friedman["ranks"], friedman["cd"], friedman["blocks"], title, p)
    paths, links = [], []
    for key, caption in FIGURES:
        if key in drawn:
            path = directory / "figures" / f"record-{key}.png"
            drawn[key](path)
            paths.append(path)
            links.append(f"![{caption}](figures/{path.name})\n\n*{caption} ({len(records)} "
                         "runs)*")
    return paths, links
