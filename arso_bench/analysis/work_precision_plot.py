"""The work-precision figures: the score, and each J_i, against derivative evaluations per
simulated second, log-log, one line per operator across the periods T.

Our conventions: the tuned operator at N and Adams-Bashforth N share a colour (solid and
dashed), Milne-Reynolds is grey, the two RK4s black (dotted with the input held, dashed with
stage-time inputs) and the real-time classics brown, one marker each; aborted runs
(J = +inf) are an x on the top edge of the panel at their cost, labelled with the operators'
names, so that they are shown without an invented error value.
"""
from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator
from matplotlib.transforms import blended_transform_factory

from . import canvas
from .work_precision import Point

_N_COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
# The RK4s and the real-time classics by name: (colour, line style, marker, label).
_CLASSICS = {
    "rk4": ("black", ":", "D", "RK4, input held"),
    "rk4-stage-u": ("black", "--", "d", "RK4, stage-time input"),
    "rtrk-2": ("#a6761d", ":", "v", "RTRK-2"),
    "rtrk-3": ("#a6761d", ":", "<", "RTRK-3"),
    "rtrk-4": ("#a6761d", ":", ">", "RTRK-4"),
    "rtpc-2": ("#a6761d", "--", "P", "RTPC-2"),
    "rtam-4": ("#a6761d", "--", "X", "RTAM-4 (Howe)"),
    "rtpc-233": ("#a6761d", "-.", "*", "P-2/PC-3/C-3 (Howe)"),
}


def _style(name: str) -> dict:
    if name.startswith("tuned-N"):
        N = int(name[7:])
        return dict(color=_N_COLOURS[(N - 1) % 6], ls="-", marker="o", lw=2.0, label=f"tuned N={N}")
    if name.startswith("ab"):
        N = int(name[2:])
        return dict(color=_N_COLOURS[(N - 1) % 6], ls="--", marker="^", lw=1.3,
                    label=f"Adams-Bashforth {N}")
    if name == "milne-reynolds":
        return dict(color="0.55", ls="-.", marker="s", lw=1.4, label="Milne-Reynolds")
    color, ls, marker, label = _CLASSICS.get(name, ("black", ":", "D", name.upper()))
    return dict(color=color, ls=ls, marker=marker, lw=1.4, label=label)


def _series(ax, points: list[Point], value, labels: bool = True) -> None:
    for name in dict.fromkeys(p.operator for p in points):
        mine = sorted((p for p in points if p.operator == name), key=lambda p: p.evals_per_second)
        x = np.array([p.evals_per_second for p in mine])
        y = np.array([value(p) for p in mine])
        ok = np.isfinite(y)
        st = _style(name)
        ax.plot(x, np.where(ok, y, np.nan), color=st["color"], ls=st["ls"], lw=st["lw"],
                marker=st["marker"], ms=5)
    _aborted(ax, points, labels)


def _aborted(ax, points: list[Point], labels: bool) -> None:
    costs = sorted({p.evals_per_second for p in points if p.aborted})
    if not costs:
        return
    top = blended_transform_factory(ax.transData, ax.transAxes)
    ax.plot(costs, np.ones(len(costs)), transform=top, ls="none", marker="x", ms=8, mew=2,
            color="0.3", clip_on=False)
    if not labels:
        return
    # Headroom of a quarter of the decades shown, for the names of the aborted runs.
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * (hi / lo) ** 0.25)
    for cost in costs:
        names = [p.operator for p in points if p.aborted and p.evals_per_second == cost]
        ax.text(cost, 0.97, "aborted:\n" + "\n".join(names), transform=top, fontsize=7,
                ha="left", va="top", color="0.3")


def _cost_ticks(ax, points: list[Point]) -> None:
    costs = sorted({p.evals_per_second for p in points})
    ax.xaxis.set_major_locator(FixedLocator(costs))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlim(costs[0] / 1.25, costs[-1] * 1.25)


def _axes(ax, ylabel: str) -> None:
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("derivative evaluations per simulated second")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", lw=0.4, alpha=0.5)


def _legend_handles(points: list[Point]) -> list[Line2D]:
    handles = []
    for name in dict.fromkeys(p.operator for p in points):
        st = _style(name)
        handles.append(Line2D([], [], color=st["color"], ls=st["ls"], lw=st["lw"],
                              marker=st["marker"], label=st["label"]))
    handles.append(Line2D([], [], ls="none", marker="x", mew=2, color="0.3",
                          label="aborted runs (J = inf), top edge"))
    return handles


def plot_work_precision(points: list[Point], title: str, path=None, *, ax=None):
    """Score (as 10^score, the geometric mean of J_i / s_i, s_i the signal) against cost.

    Parameters
    ----------
    points : list of Point
    title : str
        The figure's title.
    path : str or path-like, optional
        Also write the figure there (PNG).
    ax : matplotlib Axes, optional
        Draw into it (the legend to its right, the title over its figure); by default into
        a new Figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax = canvas.axes(ax, figsize=(9.5, 6.0), layout="constrained")
    _axes(ax, "error: geometric mean over states of J_i / s_i (signal at the problem's T)")
    _series(ax, points, lambda p: 10.0 ** p.score if np.isfinite(p.score) else np.inf)
    _cost_ticks(ax, points)
    ax.legend(handles=_legend_handles(points), loc="upper left", bbox_to_anchor=(1.01, 1.0),
              fontsize=9, frameon=False)
    ax.figure.suptitle(title, fontsize=11)
    return canvas.finish(ax.figure, path, dpi=130)


def plot_work_precision_states(points: list[Point], title: str, states, path=None, *,
                               fig=None):
    """Each J_i against cost, one panel per state.

    Parameters
    ----------
    points : list of Point
    title : str
        The figure's title.
    states : sequence of State
        The problem's states, one panel each.
    path : str or path-like, optional
        Also write the figure there (PNG).
    fig : matplotlib Figure or SubFigure, optional
        Draw the panels, the legend and the title into it; by default into a new Figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(states)
    cols = min(n, 3 if n <= 6 else 4)
    rows = -(-n // cols)
    fig = canvas.figure(fig, figsize=(4.2 * cols + 2.4, 3.3 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    for i, s in enumerate(states):
        ax = axes.flat[i]
        _axes(ax, f"J{i + 1} {s.name} [{s.unit}]")
        _series(ax, points, lambda p, i=i: p.J[i], labels=False)
        _cost_ticks(ax, points)
        ax.xaxis.label.set_size(8)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    # Centred on the right: at the top it can run into a long two-line title.
    fig.legend(handles=_legend_handles(points), loc="outside right center", fontsize=9,
               frameon=False)
    fig.suptitle(title, fontsize=11)
    return canvas.finish(fig, path)
