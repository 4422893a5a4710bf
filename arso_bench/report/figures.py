"""The report's figures, every number from the store.

- ``convergence``: best-so-far score against evaluations, median and quartile band over the
  seeds, one panel per N.
- ``scaling``: final score and runtime to 0.1 decades of the best known against N.
- ``fig4``: the paper's Fig. 4, J of the best ARSO run per N normalised to the smallest N,
  beside the best run of any optimizer per N.
- ``ecdf``: COCO's runtime ECDF, the fraction of (run, target) pairs reached against
  evaluations, targets log-spaced distances from the best known.
- ``landscape``: the final lambdas of every N = 2 run over contours of the score.

Each takes the store's records (and traces or the problem's facts) and a title, draws into
the caller's ``fig`` (or ``ax``, one panel) or a new Figure (:mod:`arso_bench.analysis.canvas`),
returns it and, given a path, writes it there (PNG).

References
----------
Hansen, Auger, Brockhoff, Tusar, "Anytime performance assessment in blackbox optimization
benchmarking", IEEE Trans. Evol. Comput. 26 (2022) (runtime ECDFs over targets).
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib import colormaps
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from ..analysis import canvas
from .runtimes import ECDF_DISTANCES, best_known, curve, label, runtime, score_of
from .tables import best_arso

SCORE = "score [decades]"
EVALS = "evaluations (the objective's count)"
MARKERS = "osD^v<>Ph*Xp"
# Top of the score axis of the convergence plot, decades (0 is an error as large as the
# signal).
CLIP = 0.3


def styles(labels: list[str]) -> dict[str, dict]:
    """Colour, marker and line style per optimizer, the paper's ARSO in black.

    Ten colours, then the same ten dashed: a colour with its line style tells ~20 apart.
    """
    palette = colormaps["tab10"].colors
    out, i = {}, 0
    for name in sorted(labels):
        if name == "arso":
            out[name] = dict(color="black", marker="o", linestyle="-", linewidth=2.2)
            continue
        out[name] = dict(color=palette[i % len(palette)], marker=MARKERS[i % len(MARKERS)],
                         linestyle=("-", "--", "-.")[i // len(palette) % 3], linewidth=1.4)
        i += 1
    return out


def _panels(n: int, fig=None, width: float = 5.2, height: float = 3.8):
    """(fig, its first n Axes) on a grid of two columns: in ``fig``, or a new Figure."""
    cols = min(n, 2)
    rows = math.ceil(n / cols)
    fig = canvas.figure(fig, figsize=(width * cols, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()[:n]


def _legend(fig, axes):
    handles, names = {}, []
    for ax in axes:
        for h, n in zip(*ax.get_legend_handles_labels()):
            if n not in handles:
                handles[n] = h
                names.append(n)
    fig.legend([handles[n] for n in names], names, loc="outside right upper", fontsize=8,
               frameon=False)


def _log(ax, axis: str):
    """A log scale on ``axis`` if it holds finite positive data (a log axis of none fails)."""
    lim = ax.dataLim.intervalx if axis == "x" else ax.dataLim.intervaly
    if np.isfinite(lim).all() and lim[0] > 0:
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log")


def _by_label(records):
    out: dict[str, list[dict]] = {}
    for r in records:
        out.setdefault(label(r), []).append(r)
    return dict(sorted(out.items()))


def convergence(records, traces, title: str, path=None, *, fig=None):
    """Best score so far against evaluations, one panel per N in ``fig`` (or a new Figure)."""
    Ns = sorted({r["N"] for r in records})
    style = styles(list(_by_label(records)))
    grid = np.unique(np.geomspace(1, max(r["budget"] for r in records), 200).round())
    fig, axes = _panels(len(Ns), fig)
    for ax, N in zip(axes, Ns):
        for name, runs in _by_label([r for r in records if r["N"] == N]).items():
            C = np.array([curve(traces.get(r["run_id"]), grid) for r in runs])
            with np.errstate(invalid="ignore"):
                lo, mid, hi = np.nanpercentile(np.where(np.isnan(C), np.inf, C), [25, 50, 75],
                                               axis=0, method="lower")
            s = style[name]
            ax.plot(grid, mid, color=s["color"], linestyle=s["linestyle"],
                    linewidth=s["linewidth"], label=name)
            ax.fill_between(grid, lo, hi, color=s["color"], alpha=0.12, linewidth=0)
        _log(ax, "x")
        # Starts that do not integrate (a method starting at the box centre) would flatten
        # the part worth seeing.
        if ax.get_ylim()[1] > CLIP:
            ax.set_ylim(top=CLIP)
        ax.set_title(f"N = {N}")
        ax.set_xlabel(EVALS)
        ax.set_ylabel(SCORE)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: best score so far, median and quartiles over seeds "
                 f"(clipped at {CLIP:+g})")
    _legend(fig, axes)
    return canvas.finish(fig, path)


def scaling(records, traces, title: str, path=None, *, distance: float = 0.1, fig=None):
    """Final score, and evaluations to ``distance`` decades of the best known, against N:
    two panels in ``fig`` (or a new Figure)."""
    best = best_known(records)
    by = _by_label(records)
    style = styles(list(by))
    fig = canvas.figure(fig, figsize=(12, 4.6), layout="constrained")
    a, b = fig.subplots(1, 2)
    for i, (name, runs) in enumerate(by.items()):
        Ns = sorted({r["N"] for r in runs})
        s = style[name]
        # A small offset per optimizer keeps the error bars of one N apart.
        x = np.array(Ns) + 0.25 * (i / max(len(by) - 1, 1) - 0.5)
        q = np.array([np.percentile([score_of(r) for r in runs if r["N"] == N], [25, 50, 75],
                                    method="lower") for N in Ns])
        finite = np.isfinite(q).all(axis=1)
        a.errorbar(x[finite], q[finite, 1], yerr=[q[finite, 1] - q[finite, 0],
                                                  q[finite, 2] - q[finite, 1]],
                   color=s["color"], marker=s["marker"], linestyle=s["linestyle"],
                   linewidth=1.0, markersize=5, capsize=2, label=name)
        t = np.array([np.median([runtime(traces.get(r["run_id"]), score_of(best[(r["problem"], N)])
                                         + distance) for r in runs if r["N"] == N]) for N in Ns])
        b.plot(x[np.isfinite(t)], t[np.isfinite(t)], color=s["color"], marker=s["marker"],
               linestyle=s["linestyle"], linewidth=1.0, markersize=5, label=name)
    a.set_title("final score (median, quartiles over seeds)")
    a.set_ylabel(SCORE)
    b.set_title(f"median evaluations to {distance:g} decades of the best known\n"
                "(none drawn: fewer than half the runs got there)")
    _log(b, "y")
    b.set_ylabel(EVALS)
    for ax in (a, b):
        ax.set_xlabel("N, number of lambdas")
        ax.set_xticks(sorted({r["N"] for r in records}))
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: cost and accuracy against the number of parameters")
    _legend(fig, (a, b))
    return canvas.finish(fig, path)


def fig4(records, facts, title: str, path=None, *, ax=None):
    """J of the best ARSO run per N, and of the best run of any optimizer per N (dotted),
    each normalised to its smallest N, beside the paper's ARSO-N where it prints them; in
    ``ax`` (the legend on its figure) or a new Figure."""
    arso = best_arso(records, facts["problem"])
    anyone = {N: r for (p, N), r in best_known(records).items() if p == facts["problem"]}
    ax = canvas.axes(ax, figsize=(7.5, 4.5), layout="constrained")
    fig = ax.figure
    colors = colormaps["tab10" if len(facts["states"]) <= 10 else "tab20"].colors
    paper = {p["label"]: p["J"] for p in facts["published"]}
    Ns = sorted(arso or anyone)
    for best, source, line, marker in ((arso, "ARSO", "-", "o"),
                                       (anyone, "any optimizer", ":", "s")):
        if not best:
            continue
        ns = sorted(best)
        J = np.array([[math.inf if v is None else v for v in best[N]["J"] or [None] * len(
            facts["states"])] for N in ns])
        # A run without a finite J (aborted, or failed) leaves a gap in the lines, not a warning.
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = J / J[0]
        for i, s in enumerate(facts["states"]):
            ax.plot(ns, ratio[:, i], marker=marker, linestyle=line, color=colors[i % len(colors)],
                    label=f"J{i + 1} {s['name']} [{s['unit']}], {source}")
    for i, s in enumerate(facts["states"]):
        P = [paper.get(f"ARSO-{N}") for N in Ns]
        if all(p and i < len(p) and p[i] for p in P):
            ax.plot(Ns, [p[i] / P[0][i] for p in P], marker="x", linestyle="--",
                    color=colors[i % len(colors)], label=f"J{i + 1}, paper")
    _log(ax, "y")
    ax.set_xticks(sorted(set(arso) | set(anyone)))
    ax.set_xlabel("N, number of lambdas")
    ax.set_ylabel("J_i(N) / J_i(smallest N), dimensionless")
    # The title spans the figure, the legend stands outside the axes below it (at the upper
    # right the legend ran over the title).
    fig.suptitle(f"{title}: J of the best ARSO run per N (solid) and of the best run of any\n"
                 "optimizer (dotted), normalised to the smallest N (the paper's Fig. 4)")
    ax.grid(alpha=0.3, which="both")
    fig.legend(loc="outside right lower", fontsize=8, frameon=False)
    return canvas.finish(fig, path)


def ecdf(records, traces, title: str, path=None, *, fig=None):
    """Runtime ECDF over targets, one panel per N in ``fig`` (or a new Figure)."""
    best = best_known(records)
    Ns = sorted({r["N"] for r in records})
    style = styles(list(_by_label(records)))
    budget = max(r["budget"] for r in records)
    grid = np.unique(np.geomspace(1, budget, 300).round())
    fig, axes = _panels(len(Ns), fig)
    for ax, N in zip(axes, Ns):
        for name, runs in _by_label([r for r in records if r["N"] == N]).items():
            t = np.array([runtime(traces.get(r["run_id"]), score_of(best[(r["problem"], N)]) + d)
                          for r in runs for d in ECDF_DISTANCES])
            s = style[name]
            ax.step(grid, (t[:, None] <= grid).mean(axis=0), where="post", color=s["color"],
                    linestyle=s["linestyle"], linewidth=s["linewidth"], label=name)
        _log(ax, "x")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(f"N = {N}")
        ax.set_xlabel(EVALS)
        ax.set_ylabel("fraction of (run, target) pairs reached")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: runtime ECDF, {len(ECDF_DISTANCES)} targets "
                 f"{ECDF_DISTANCES[0]:g} to {ECDF_DISTANCES[-1]:g} decades above the target base")
    _legend(fig, axes)
    return canvas.finish(fig, path)


def landscape(records, facts, title: str, path=None, *, fig=None):
    """The final lambdas of the N = 2 runs over contours of the score, and a zoom on the
    best where the facts hold one: one or two panels in ``fig`` (or a new Figure)."""
    land = facts["landscape"]
    panels = [("all N = 2 finals", land["view"])] + \
        ([("zoom: the finals within 0.1 decades of the best", land["zoom"])]
         if land.get("zoom") else [])
    fig = canvas.figure(fig, figsize=(7.2 * len(panels), 6.0), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)
    runs = _by_label([r for r in records if r["N"] == 2 and r["lambdas"] is not None])
    style = styles(list(_by_label(records)))
    for ax, (name, g) in zip(axes[0], panels):
        _contours(fig, ax, g)
        for label_, rs in runs.items():
            lam = np.array([r["lambdas"] for r in rs])
            s = style[label_]
            # Filled with a white edge: readable on the dark valley and in the legend.
            ax.scatter(lam[:, 0], lam[:, 1], marker=s["marker"], color=s["color"],
                       edgecolor="white", s=46, linewidth=0.8, label=label_, zorder=3)
        for op, marker, text in LANDMARKS:
            lam = next(o["lambdas"] for o in facts["classical"] if o["operator"] == op)
            ax.scatter(*(list(lam) + [0.0])[:2], marker=marker, s=220 if marker == "*" else 90,
                       color="red", edgecolor="black", zorder=4, label=text)
        ax.xaxis.set_major_locator(MaxNLocator(5))  # a narrow zoom's labels are long
        ax.set_xlim(g["lambda0"][0], g["lambda0"][-1])
        ax.set_ylim(g["lambda1"][0], g["lambda1"][-1])
        ax.set_xlabel("lambda_0 (newest derivative), dimensionless")
        ax.set_ylabel("lambda_1, dimensionless")
        ax.set_title(name)
    if len(panels) == 2:
        z = land["zoom"]
        axes[0, 0].add_patch(Rectangle((z["lambda0"][0], z["lambda1"][0]),
                                       z["lambda0"][-1] - z["lambda0"][0],
                                       z["lambda1"][-1] - z["lambda1"][0], fill=False,
                                       edgecolor="red", linewidth=1.2, zorder=5))
    fig.suptitle(f"{title}: final lambdas of the N = 2 runs over the score")
    _legend(fig, axes[0, :1])
    return canvas.finish(fig, path)


LANDMARKS = (("ab2", "*", "Adams-Bashforth 2 (1.5, -0.5)"),
             ("fd", "s", "forward difference (1, 0)"),
             ("delayed-tustin", "^", "delayed Tustin (0.5, 0.5)"))


def _contours(fig, ax, g: dict):
    S = np.array([[np.nan if v is None else v for v in row] for row in g["score"]])
    ax.set_facecolor("0.82")  # aborted trials: no contour, grey
    finite = S[np.isfinite(S)]
    if not finite.size:
        return
    levels = MaxNLocator(24).tick_values(finite.min(), min(finite.max(), 3.0))
    cs = ax.contourf(g["lambda0"], g["lambda1"], np.clip(S, None, levels[-1]), levels=levels,
                     cmap="viridis")
    ax.contour(g["lambda0"], g["lambda1"], S, levels=levels[::4], colors="white",
               linewidths=0.4, alpha=0.6)
    fig.colorbar(cs, ax=ax, label=SCORE + " (grey: run aborted)", shrink=0.9)
