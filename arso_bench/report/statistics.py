"""The statistics of record of a store, as Markdown and figures: the answer to "which method,
and how sure?", aRT tables per cell on both cost axes, ranks and tests, profiles.

Ours: the method recommended for a cell is the one with the lowest aRT (evaluations) to the
tightest distance of DISTANCES that any optimizer reached there; how sure is said by the
share of its runs that reached it (Clopper-Pearson), the spread of its restarted runtimes,
and rank-sum tests of runtimes to that target, the leader against each other optimizer of
the cell (COCO's practice; :func:`ranking.leader_tests`), Holm-adjusted over those k - 1.

Ours: Friedman's blocks are the independent problem instances (problem or variant, and
instance); the cells of one instance at different N or budgets are one block, the
optimizers' ranks by median final score averaged over those cells.
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from . import ert, ranking, suite_figures
from .cells import AXES, best_scores, by_cell, cost_to, instance, name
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
    """``top`` (the recommendation, for the head of report.md), ``body`` (the tables),
    ``paths`` (the figures' files in ``directory/figures``) and ``pending`` (the figures
    still to draw, as :func:`arso_bench.report.easel.draw` takes them); none unless ``draw``."""
    arts = {axis: ert.table(records, traces, DISTANCES, axis) for axis in AXES}
    cells = by_cell(records)
    best = best_scores(records)
    leaders = {key: _leaders([r for r in arts["evaluations"] if r["cell"] == key])
               for key in cells}
    tests = {key: _tests(optimizers, traces, best, *leaders[key])
             for key, optimizers in cells.items()}
    body = [_intro(records)]
    for key, optimizers in cells.items():
        body.append(_cell(key, optimizers, arts, leaders[key], tests[key]))
    friedman_text, friedman = _friedman(cells)
    body.append(friedman_text)
    pending, links = [], []
    if draw and records:
        pending, links = _figures(records, traces, arts, friedman, directory, title)
        body.append("### Figures of record\n\n" + "\n\n".join(links))
    measured = {key: _leaders([r for r in arts["measured"] if r["cell"] == key])
                for key in cells}
    return {"top": _top(cells, leaders, tests, measured), "body": "\n\n".join(body),
            "paths": [path for _, path in pending], "pending": pending}


def _leaders(rows: list[dict]) -> tuple[float, list[dict]]:
    """The tightest distance some optimizer reached, and the rows there by aRT."""
    for d in sorted(DISTANCES):
        here = sorted((r for r in rows if r["distance"] == d and math.isfinite(r["art"])),
                      key=lambda r: (r["art"], r["optimizer"]))
        if here:
            return d, here
    return math.nan, []


def _tests(optimizers: dict, traces: dict, best: dict, d: float,
           ranked: list[dict]) -> list[dict]:
    """The leader's runtimes to the cell's target against each other optimizer's; none if no
    optimizer reached a target."""
    if not ranked:
        return []
    runs = next(iter(optimizers.values()))
    target = best[instance(runs[0])] + d
    samples = {o: ([cost_to(r, traces.get(r["run_id"]), target, "evaluations")[0]
                    for r in rs], [score_of(r) for r in rs]) for o, rs in optimizers.items()}
    return ranking.leader_tests(samples, ranked[0]["optimizer"])


def p_text(test: dict | None) -> str:
    """A Holm-adjusted p, '*' at 5 %, or why there is none."""
    if test is None:
        return "-"
    if not test["testable"]:
        return ranking.not_testable(test["n"])
    p = test["p_holm"]
    return f"{p:.2g}" + (" *" if p <= ranking.ALPHA else "")


def _against(tests: list[dict], other: str) -> dict | None:
    return next((t for t in tests if t["other"] == other), None)


def _top(cells: dict, leaders: dict, tests: dict, measured: dict) -> str:
    lines = ["## Which method, and how sure", "",
             "Per problem and N: the optimizer with the lowest aRT (expected evaluations with "
             "restarts) to the tightest target any optimizer reached; 'reached' with its "
             f"{LEVEL:.0%} Clopper-Pearson interval; spread: 10-90 % of simulated restarted "
             "runtimes; p: two-sided rank-sum test of runtimes to that target (runs that "
             "missed it ranked after, by final score) against the runner-up, Holm-adjusted "
             "over the comparisons of the leader with each other optimizer of that problem "
             "and N; 'measured': the leader when every derivative call is charged its "
             "measured time in values instead of the counted 2 and 2 + N.", ""]
    table = []
    for key, optimizers in cells.items():
        d, ranked = leaders[key]
        if not ranked:
            table.append([name(key), "(no optimizer reached any target)"] + [""] * 7)
            continue
        a = ranked[0]
        nxt = ranked[1] if len(ranked) > 1 else None
        runs = optimizers[a["optimizer"]]
        test = _against(tests[key], nxt["optimizer"]) if nxt else None
        table.append([name(key), f"**{a['optimizer']}**", f"{d:g}",
                      f"{cost(a['art'], 'evaluations')} ({cost(a['p10'], 'evaluations')}-"
                      f"{cost(a['p90'], 'evaluations')})",
                      share_text(a["successes"], a["runs"]), distinct(runs),
                      "-" if nxt is None else f"{nxt['optimizer']}: "
                      f"{cost(nxt['art'], 'evaluations')}, "
                      f"{nxt['successes']}/{nxt['runs']}",
                      p_text(test), _measured_leader(*measured[key])])
    lines.append(markdown(["problem, N", "use", "target [decades]", "aRT (10-90 %)",
                           "reached (95 % CI)", "distinct runs", "runner-up: aRT, reached",
                           "p (Holm)", "measured: use, aRT"], table))
    Ns = sorted({k[2] for k in cells})
    lines += ["", "'*': the runtimes differ at 5 % after Holm's correction; without it the "
              "two are not told apart. 'not testable with n runs': with n runs a side the "
              "smallest p the exact test can give, 2 / C(2n, n), is above the 5 % / (k - 1) "
              "that Holm's correction asks of the first rejection, whatever the data. 'distinct "
              "runs': runs that differ in evaluations, final score or lambdas; from a fixed "
              "start a deterministic method repeats one run for every seed, and the interval "
              "then speaks of seeds that changed nothing. This store has runs for N = "
              f"{', '.join(map(str, Ns))} only; for another N, run it."]
    return "\n".join(lines)


def _measured_leader(d: float, ranked: list[dict]) -> str:
    if not ranked:
        return "-"
    return f"{ranked[0]['optimizer']}, {cost(ranked[0]['art'], 'evaluations')} (to {d:g})"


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
        "one reaches the target (seed fixed). Targets: the target base of the problem and N "
        f"(its reference, see Protocol) + {', '.join(f'{d:g}' for d in DISTANCES)} decades, "
        "those a start already meets left out. 'reached': runs that got there, "
        f"with the {LEVEL:.0%} Clopper-Pearson interval. Rank-sum: two-sided Mann-Whitney "
        "test of runtimes (evaluations) to the cell's tightest reached target, runs that "
        "missed it ranked after every run that reached it and among themselves by final "
        "score (COCO's practice), the leader (lowest aRT there) against each other "
        "optimizer, Holm-adjusted over those comparisons; '*' marks p <= 0.05; 'not "
        "testable with n runs' where n runs a side cannot reach Holm's first threshold; "
        "'start': a target the cell's starts already meet, not set. "
        "CPU seconds: each run's evaluations at its own CPU seconds per evaluation, the "
        "setup (a worker's first call of the kernels, the building of derivative "
        "functions) left out."])


def _cell(key: tuple, optimizers: dict, arts: dict, leader: tuple, tests: list[dict]) -> str:
    # A target that a start meets is not set (ert.table): its cells read "start".
    rows = {axis: defaultdict(lambda: UNSET, {(r["optimizer"], r["distance"]): r
                                              for r in arts[axis] if r["cell"] == key})
            for axis in AXES}
    medians = {o: float(np.median([score_of(r) for r in runs])) for o, runs in optimizers.items()}
    d, ranked = leader
    best = ranked[0]["optimizer"] if ranked else None
    tight = min(DISTANCES)
    order = sorted(optimizers, key=lambda o: (rows["evaluations"][(o, tight)]["art"],
                                              medians[o], o))
    header = ["optimizer", "runs", "median final"] + \
             [f"aRT to {d:g} (10-90 %)" for d in DISTANCES] + \
             [f"reached {d:g}" for d in DISTANCES] + ["rank-sum p vs leader (Holm)"]
    body = []
    for o in order:
        r = rows["evaluations"]
        body.append([o, len(optimizers[o]), decades(medians[o])]
                    + [_art(r[(o, d)], "evaluations") for d in DISTANCES]
                    + ["start" if r[(o, d)] is UNSET else
                       share_text(r[(o, d)]["successes"], r[(o, d)]["runs"]) for d in DISTANCES]
                    + ["leader" if o == best else p_text(_against(tests, o))])
    cpu = [[o] + [_art(rows["cpu_seconds"][(o, d)], "cpu_seconds") for d in DISTANCES]
           for o in order]
    parts = [f"### {name(key)}: aRT in evaluations", markdown(header, body),
             _verdict(best, d, tests)]
    derivative = [o for o in order if any(any((r.get("calls") or [0, 0])[1:])
                                          for r in optimizers[o])]
    if derivative:
        both = [[o] + [f"{_art(rows['evaluations'][(o, d)], 'evaluations')} / "
                       f"{_art(rows['measured'][(o, d)], 'evaluations')}" for d in DISTANCES]
                + [_rates(optimizers[o])] for o in derivative]
        parts += [f"### {name(key)}: both cost models, the methods that use derivatives",
                  "aRT counted (value 1, gradient 2, Hessian 2 + N) / measured (each call at "
                  "its time in values on the machine that ran it); the methods that use no "
                  "derivative cost the same under both.",
                  markdown(["optimizer"] + [f"aRT to {d:g}" for d in DISTANCES]
                           + ["measured rates (value, gradient, Hessian)"], both)]
    parts += [f"### {name(key)}: aRT in CPU seconds",
              markdown(["optimizer"] + [f"aRT to {d:g} (10-90 %)" for d in DISTANCES], cpu)]
    return "\n\n".join(parts)


def _rates(runs: list[dict]) -> str:
    """The measured rates the runs recorded: ``1, 7, 16`` (several: their range)."""
    rates = sorted({tuple(r["measured_costs"]) for r in runs if r.get("measured_costs")})
    if not rates:
        return "not recorded"
    return " to ".join(", ".join(map(str, rate)) for rate in (rates[0], rates[-1])[:len(rates)])


def _verdict(leader: str | None, d: float, tests: list[dict]) -> str:
    """One sentence on the leader's comparisons."""
    if leader is None:
        return "No optimizer reached a target: no leader to test."
    if not tests:
        return f"{leader} is the only optimizer of this cell: nothing to test."
    if not any(t["testable"] for t in tests):
        n = tests[0]["n"]
        return (f"{ranking.not_testable(n).capitalize()}: the smallest p of the exact "
                f"rank-sum test, {ranking.smallest_p(*n):.2g}, is above 5 % / {len(tests)} "
                "that Holm's correction asks of the first rejection.")
    significant = sum(t["testable"] and t["p_holm"] <= ranking.ALPHA for t in tests)
    return (f"{significant} of the {len(tests)} other optimizers differ from the leader, "
            f"{leader}, in runtime to {d:g} decades at 5 % after Holm's correction.")


# The row of a target that is not set.
UNSET = {"art": math.inf, "p10": math.inf, "p90": math.inf, "successes": None, "runs": None}


def _art(row: dict, axis: str) -> str:
    if row is UNSET:
        return "start"
    if not math.isfinite(row["art"]):
        return cost(row["art"], axis)
    return f"{cost(row['art'], axis)} ({cost(row['p10'], axis)}-{cost(row['p90'], axis)})"


def blocks(cells: dict, common: list[str]) -> dict[tuple, np.ndarray]:
    """The optimizers' ranks per independent instance: by final score in each of its cells,
    averaged over the cells (its N and budgets). Under the protocol of record an instance is
    a (problem, instance, seed), each seed its own start, the same for every optimizer; for a
    store made from one common start it is a (problem, instance), ranked by median score."""
    out: dict = {}
    for key, optimizers in cells.items():
        runs = [r for o in common for r in optimizers[o]]
        if runs and all(r.get("instance") is True for r in runs):
            seeds = set.intersection(*({r["seed"] for r in optimizers[o]} for o in common))
            final = {(o, r["seed"]): score_of(r) for o in common for r in optimizers[o]}
            for seed in sorted(seeds):
                ranks = ranking.block_ranks([[final[(o, seed)] for o in common]])[0]
                out.setdefault(key[:2] + (seed,), []).append(ranks)
            continue
        medians = [np.median([score_of(r) for r in optimizers[o]]) for o in common]
        out.setdefault(key[:2], []).append(ranking.block_ranks([medians])[0])
    return {k: np.mean(v, axis=0) for k, v in out.items()}


def block_name(key: tuple) -> str:
    """``aircraft6``, ``aircraft6 #3`` (an instance), ``aircraft6 seed 123`` (a start)."""
    text = key[0] + ("" if key[1] is None else f" #{key[1]}")
    return text + (f" seed {key[2]}" if len(key) > 2 else "")


def _friedman(cells: dict) -> tuple[str, dict | None]:
    """Friedman's test over the independent instances (blocks), Iman and Davenport's F, and
    Nemenyi's critical difference; a verdict only where F rejects and the difference
    separates a pair (Demsar 2006, section 3.2.2)."""
    common = sorted(set.intersection(*(set(o) for o in cells.values()))) if cells else []
    head = "### Ranks across the instances (Friedman, Nemenyi)"
    ranks = blocks(cells, common)
    if len(ranks) < 2 or len(common) < 3:
        return (f"{head}\n\nNot computed: it needs at least 2 independent problem instances "
                "(the N and budgets of one instance are one block) and 3 optimizers run on "
                f"all of them; this store has {len(ranks)} such instance(s) in {len(cells)} "
                f"cells and {len(common)} such optimizers."), None
    res = ranking.friedman(np.array(list(ranks.values())))
    B, cd = len(ranks), res["cd"]
    pairs = ranking.separated(res["ranks"], cd)
    shown = [block_name(k) for k in ranks]
    where = ", ".join(shown[:4]) + (f", ... ({len(shown) - 4} more)" if len(shown) > 4 else "")
    text = (f"{head}\n\nBlocks: {B} instances ({where}), "
            "each optimizer's rank by its final score there (by the median over seeds for a "
            "store from one common start, whose seeds are not instances), averaged over the "
            "instance's cells; equal scores share a rank. "
            f"Friedman chi2 = {num(res['statistic'])}; Iman-Davenport F = {num(res['F'])}, "
            f"p = {num(res['p_F'], 2)}; Nemenyi critical difference of mean ranks at 5 %: "
            f"{cd:.2f} ({len(common)} optimizers, {B} blocks).")
    gaps = np.ptp(res["ranks"])
    if not res["p_F"] <= ranking.ALPHA:
        text += (f"\n\nIman-Davenport's test does not reject equal ranks at 5 % over these {B} "
                 "instances: no ranking of the optimizers is claimed.")
    elif not pairs:
        text += (f"\n\nThe critical difference ({cd:.2f}) exceeds every gap in mean ranks "
                 f"(largest {gaps:.2f}): no pair of optimizers is told apart over these {B} "
                 "instances.")
    else:
        order = np.argsort(res["ranks"])
        text += ("\n\nTold apart (mean ranks differ by at least the critical difference): "
                 + ", ".join(f"{common[i]} / {common[j]}" for i, j in pairs) + ".\n\n"
                 + markdown(["optimizer", "mean rank"],
                            [[common[j], f"{res['ranks'][j]:.2f}"] for j in order]))
    return text, {**res, "names": common, "blocks": B}


def _figures(records, traces, arts, friedman, directory, title) -> tuple[list, list]:
    """The figures of record, to draw, and their links in report.md."""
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
    pending, links = [], []
    if not arts["evaluations"]:  # no target set (every start meets them): no aRT figures
        del drawn["art-evaluations"], drawn["art-cpu"]
    for key, caption in FIGURES:
        if key in drawn:
            path = directory / "figures" / f"record-{key}.png"
            pending.append((drawn[key], path))
            links.append(f"![{caption}](figures/{path.name})\n\n*{caption} ({len(records)} "
                         "runs)*")
    return pending, links
