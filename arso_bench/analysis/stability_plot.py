"""The stability picture: an operator's region in the complex q = mu T plane, with a
problem's Jacobian eigenvalues times T along its run.

Two panels (our layout): the whole region, and a zoom on the origin where the slow modes
(phugoid, spiral) sit and where a physically growing mode (Re(mu) > 0) is judged against
|exp(mu T)| rather than against the unit circle (see :mod:`.stability`).
"""
from __future__ import annotations

import numpy as np
from matplotlib.ticker import MaxNLocator

from ..linear.stability import RunStability, boundary_locus, root_modulus
from . import canvas


def _extent(lambdas, q: np.ndarray) -> tuple[float, float, float, float]:
    """A box holding the stable set near the origin (searched within 10 of it) and every q."""
    X, Y = np.meshgrid(np.linspace(-10.0, 4.0, 281), np.linspace(-7.0, 7.0, 281))
    stable = root_modulus(lambdas, X + 1j * Y) <= 1.0
    pts = np.concatenate([X[stable] + 1j * Y[stable], q.ravel(), [0.0]])
    x0, x1, y0, y1 = pts.real.min(), pts.real.max(), pts.imag.min(), pts.imag.max()
    pad = 0.12 * max(x1 - x0, y1 - y0, 0.2)
    return x0 - pad, x1 + pad, y0 - pad, y1 + pad


def _zoom(q: np.ndarray) -> float:
    """Half-width of the zoom: the slow modes, those below a fifth of the fastest."""
    a = np.abs(q.ravel())
    slow = a[a < 0.2 * a.max()]
    return 1.4 * max(float(slow.max()) if slow.size else 0.0, 0.02)


def _panel(ax, run: RunStability, box, title: str, n_grid: int):
    x0, x1, y0, y1 = box
    X, Y = np.meshgrid(np.linspace(x0, x1, n_grid), np.linspace(y0, y1, n_grid))
    rho = root_modulus(run.lambdas, X + 1j * Y)
    ax.contourf(X, Y, rho, levels=[0.0, 1.0], colors=["#cfe3f5"])
    ax.contour(X, Y, rho, levels=[1.0], colors=["#1f5f9f"], linewidths=1.4)
    locus = boundary_locus(run.lambdas)
    ax.plot(locus.real, locus.imag, color="0.45", lw=0.8, ls="--")
    t = np.repeat(run.t[:, None], run.q.shape[1], axis=1)
    sc = ax.scatter(run.q.real.ravel(), run.q.imag.ravel(), c=t.ravel(), cmap="viridis",
                    s=18, zorder=3, edgecolors="none")
    k, i = run.worst
    ax.scatter([run.q[k, i].real], [run.q[k, i].imag], s=110, facecolors="none",
               edgecolors="#c0392b", linewidths=1.8, zorder=4)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    for axis in (ax.xaxis, ax.yaxis):  # a narrow zoom's labels are long
        axis.set_major_locator(MaxNLocator(5))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("Re(mu T)")
    ax.set_ylabel("Im(mu T)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.4, alpha=0.5)
    return sc


def plot_stability(run: RunStability, title: str, path=None, *, fig=None):
    """The two-panel stability figure of ``run``.

    Parameters
    ----------
    run : RunStability
    title : str
        First line of the figure title (problem, operator); the verdict is added.
    path : str or path-like, optional
        Also write the figure there (PNG).
    fig : matplotlib Figure or SubFigure, optional
        Draw the two panels, their colour bar and the title into it; by default into a new
        Figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    box = _extent(run.lambdas, run.q)
    r = _zoom(run.q)
    fig = canvas.figure(fig, figsize=(12.0, 5.4), layout="constrained")
    axes = fig.subplots(1, 2)
    _panel(axes[0], run, box, "stability region (shaded: every root |z| <= 1)", 420)
    sc = _panel(axes[1], run, (-r, r, -r, r), "zoom on the origin, the slow modes\n"
                "(Re > 0: growing in the physics, judged against |exp(mu T)|)", 420)
    verdict = "stable" if run.stable else "unstable"
    k, i = run.worst
    fig.suptitle(f"{title}, T = {run.T:g} s: {verdict}, worst margin {run.worst_margin:+.3g} "
                 f"at t = {run.t[k]:g} s (red ring)\n"
                 "dots: eigenvalues of d rhs/dx along the reference, times T; "
                 "dashed: boundary locus", fontsize=11)
    fig.colorbar(sc, ax=axes[1], label="t [s]", shrink=0.9)
    return canvas.finish(fig, path, dpi=130)
