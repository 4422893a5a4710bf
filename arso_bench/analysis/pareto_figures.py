"""Figures of the N = 2 Pareto set: in lambda space, in pairs of objectives, over all objectives.

Each function draws one figure, into the caller's ``fig`` or ``ax`` or a new Figure
(:mod:`.canvas`), returns it and, given a path, writes it there (PNG).

Objectives are f_i = log10(J_i / s_i) in decades of each state's signal s_i; points are
coloured by the shared score mean_i f_i. The optimizers' final points, when given, are drawn
over the set, one marker and colour per optimizer; stale runs (recorded with another version
of the problem) are left out.
"""
from __future__ import annotations

import numpy as np

from ..engine.simulation import performance_index
from ..problem import Problem
from . import canvas
from .final_points import FinalPoints
from .normalised_objectives import normalised
from .pareto import ADAMS_BASHFORTH_2, FORWARD_DIFFERENCE, ParetoSet

# Forward difference and Adams-Bashforth 2 own the triangle and the star.
MARKERS = "osDvPX<>phdH8"
SCORE_LABEL = r"score: mean over i of $\log_{10}(J_i/s_i)$ [decades of signal]"
LAMBDA_LABELS = (r"$\lambda_0$, weight of $\dot x(k)$ [-]",
                 r"$\lambda_1$, weight of $\dot x(k-1)$ [-]")


def lambda_figure(pset: ParetoSet, problem: Problem, runs: list[FinalPoints] = (), path=None,
                  *, fig=None):
    """The set over (lambda_0, lambda_1): the dense grid's box, and a zoom on the set.

    Parameters
    ----------
    pset : ParetoSet
    problem : Problem
    runs : list of FinalPoints, optional
        Optimizers' final points to draw over the set.
    path : str or path-like, optional
        Also write the figure there (PNG).
    fig : matplotlib Figure or SubFigure, optional
        Draw the two panels, colour bar, legends and title into it; by default into a new
        Figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = canvas.figure(fig, figsize=(13, 6), layout="constrained")
    axes = fig.subplots(1, 2)
    score = pset.f.mean(axis=1)
    zoom = _zoom(pset)
    for ax, box, title in ((axes[0], pset.box, "dense-grid box"),
                           (axes[1], zoom, "zoom on the set")):
        ax.set_xlim(*box[0])
        ax.set_ylim(*box[1])
        s = np.linspace(box[0, 0], box[0, 1], 2)
        ax.plot(s, 1.0 - s, color="0.5", lw=1, ls="--",
                label=r"$\lambda_0+\lambda_1=1$ (consistent)")
        sc = ax.scatter(*pset.lambdas.T, c=score, cmap="viridis", s=14 if ax is axes[1] else 6,
                        lw=0, zorder=2, label=f"Pareto set ({len(score)} points)")
        ax.plot(*FORWARD_DIFFERENCE, "k^", ms=9, zorder=4, label="forward difference (1, 0)")
        ax.plot(*ADAMS_BASHFORTH_2, "k*", ms=13, mfc="w", zorder=4,
                label="Adams-Bashforth 2 (1.5, -0.5)")
        _draw_runs(ax, [r.lambdas[~r.stale] for r in runs])
        ax.set_xlabel(LAMBDA_LABELS[0])
        ax.set_ylabel(LAMBDA_LABELS[1])
        ax.set_title(title)
        ax.grid(alpha=0.3)
    minimisers = _label_minimisers(axes[1], pset, 0.02 * (zoom[0, 1] - zoom[0, 0]))
    axes[0].legend(loc="lower left", fontsize=8)
    axes[1].legend(handles=[minimisers], loc="best", fontsize=8)
    _runs_legend(fig, runs)
    fig.colorbar(sc, ax=axes, label=SCORE_LABEL, shrink=0.8)
    fig.suptitle(f"{problem.name} ({problem.variant}): non-dominated J over N = 2 operators")
    return canvas.finish(fig, path)


def pairs_figure(pset: ParetoSet, problem: Problem, runs: list[FinalPoints] = (),
                 count: int = 3, path=None, *, fig=None):
    """Up to ``count`` pairs of objectives, the most conflicting on the set first.

    Parameters as :func:`lambda_figure`'s; ``fig`` receives one panel per pair.
    """
    f = pset.f
    pairs = conflicting_pairs(f, count)
    fig = canvas.figure(fig, figsize=(max(5.2 * len(pairs), 8.0), 5), layout="constrained")
    axes = fig.subplots(1, len(pairs), squeeze=False)
    score = f.mean(axis=1)
    ab2 = normalised(performance_index(problem, ADAMS_BASHFORTH_2), pset.J_scale)
    fd = normalised(performance_index(problem, FORWARD_DIFFERENCE), pset.J_scale)
    for ax, (i, j) in zip(axes[0], pairs):
        sc = ax.scatter(f[:, i], f[:, j], c=score, cmap="viridis", s=10, lw=0,
                        label="Pareto set")
        ax.axhline(0, color="0.5", lw=1, ls="--")
        ax.axvline(0, color="0.5", lw=1, ls="--")
        ax.plot(fd[i], fd[j], "k^", ms=9, label="forward difference")
        ax.plot(ab2[i], ab2[j], "k*", ms=13, mfc="w", label="Adams-Bashforth 2")
        _draw_runs(ax, [r.f[~r.stale][:, [i, j]] for r in runs])
        ax.set_xlabel(_objective_label(problem, i))
        ax.set_ylabel(_objective_label(problem, j))
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize=8)
    _runs_legend(fig, runs)
    fig.colorbar(sc, ax=axes, label=SCORE_LABEL, shrink=0.8)
    fig.suptitle(f"{problem.name} ({problem.variant}), N = 2: pairs of objectives\n"
                 "0 = an error as large as the signal, negative = better")
    return canvas.finish(fig, path)


def parallel_figure(pset: ParetoSet, problem: Problem, runs: list[FinalPoints] = (),
                    path=None, *, ax=None):
    """Every objective on one axis: one line per point of the set.

    Parameters as :func:`lambda_figure`'s, but ``ax``: a matplotlib Axes to draw into (the
    colour bar beside it, the optimizers' legend and the title on its figure).
    """
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    f = pset.f
    n = f.shape[1]
    score = f.mean(axis=1)
    ax = canvas.axes(ax, figsize=(max(7, 1.1 * n + 3), 5.5), layout="constrained")
    fig = ax.figure
    cmap = colormaps["viridis"]
    norm = Normalize(score.min(), score.max())
    x = np.arange(n)
    for row, s in sorted(zip(f, score), key=lambda t: -t[1]):
        ax.plot(x, row, color=cmap(norm(s)), lw=0.6, alpha=0.5)
    ab2 = normalised(performance_index(problem, ADAMS_BASHFORTH_2), pset.J_scale)
    ax.plot(x, ab2, "k-*", ms=10, mfc="w", lw=1.5, label="Adams-Bashforth 2")
    fd = normalised(performance_index(problem, FORWARD_DIFFERENCE), pset.J_scale)
    ax.plot(x, fd, "k-^", ms=8, lw=1, label="forward difference")
    ax.plot(x, f.min(axis=0), "r_", ms=18, mew=2, label="per-state minimum on the set")
    for k, r in enumerate(runs):
        f_run = r.f[~r.stale]
        for row in f_run[np.isfinite(f_run).all(axis=1)]:
            ax.plot(x, row, lw=0.8, ms=5, **_style(k))
    ax.axhline(0, color="0.5", lw=1, ls="--", label="error = signal")
    ax.set_xticks(x, [f"J{i + 1}\n{s.name} [{s.unit}]" for i, s in enumerate(problem.states)])
    ax.set_ylabel(r"$\log_{10}(J_i/s_i)$ [decades of signal]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _runs_legend(fig, runs)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, label=SCORE_LABEL)
    fig.suptitle(f"{problem.name} ({problem.variant}), N = 2: the set over all objectives")
    return canvas.finish(fig, path)


def conflicting_pairs(f: np.ndarray, count: int) -> list[tuple[int, int]]:
    """Up to ``count`` pairs (i, j) of columns of f (K, n), most negatively rank-correlated
    first; pairs that share no column with an earlier one come first, so that the panels
    show as many different states as they can."""
    n = f.shape[1]
    ranks = np.argsort(np.argsort(f, axis=0), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.corrcoef(ranks.T) if len(f) > 2 else np.zeros((n, n))
    rho = np.nan_to_num(np.atleast_2d(rho))
    order = [(i, j) for _, i, j in sorted((rho[i, j], i, j)
                                          for i in range(n) for j in range(i + 1, n))]
    taken, shown = [], set()
    for i, j in order:
        if not {i, j} & shown:
            taken.append((i, j))
            shown |= {i, j}
    return (taken + [pair for pair in order if pair not in taken])[:count]


def _zoom(pset: ParetoSet) -> np.ndarray:
    """A square-ish window around the set and Adams-Bashforth 2."""
    pts = np.vstack([pset.lambdas, ADAMS_BASHFORTH_2])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre, half = (lo + hi) / 2, max(0.6 * (hi - lo).max(), 1e-3)
    return np.column_stack([centre - half, centre + half])


def _label_minimisers(ax, pset: ParetoSet, close: float):
    # Minimisers nearer than ``close`` share one label, so that labels do not overprint.
    groups: list[tuple[np.ndarray, list[str]]] = []
    for i, lam in enumerate(pset.minimisers):
        near = [g for g in groups if np.abs(g[0] - lam).max() < close]
        if near:
            near[0][1].append(f"J{i + 1}")
        else:
            groups.append((lam, [f"J{i + 1}"]))
    for lam, names in groups:
        ax.annotate(",".join(names), lam, xytext=(6, 6), textcoords="offset points",
                    color="crimson", fontsize=10, weight="bold", zorder=6)
    (handle,) = ax.plot(*pset.minimisers.T, "o", ms=9, mfc="none", mec="crimson", mew=1.8,
                        ls="none", zorder=5, label=r"least $J_i$ (labelled Ji)")
    return handle


def _style(k: int) -> dict:
    """Marker and colour of the k-th optimizer: distinct for up to 20 optimizers."""
    from matplotlib import colormaps

    return {"marker": MARKERS[k % len(MARKERS)], "color": colormaps["tab20"](k % 20)}


def _draw_runs(ax, points):
    for k, xy in enumerate(points):
        ok = np.isfinite(xy).all(axis=1)
        ax.scatter(*xy[ok].T, s=50, edgecolor="k", lw=0.6, zorder=7, **_style(k))


def _runs_legend(fig, runs):
    """One legend for the optimizers, below the panels."""
    from matplotlib.lines import Line2D

    if not runs:
        return
    handles = [Line2D([], [], ls="none", ms=8, mec="k", mew=0.6, **_style(k))
               for k in range(len(runs))]
    width = fig.bbox.width / fig.dpi  # inches, of a Figure or a SubFigure
    columns = max(1, min(len(runs), int(width / 1.7)))
    fig.legend(handles, [r.optimizer for r in runs], loc="outside lower center", fontsize=9,
               ncol=columns, title="final points of the runs, N = 2")


def _objective_label(problem: Problem, i: int) -> str:
    s = problem.states[i]
    return rf"$\log_{{10}}(J_{{{i + 1}}}/s_{{{i + 1}}})$, {s.name} [decades]"
