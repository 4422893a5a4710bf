"""Where a figure function draws: into the caller's Axes or Figure, or into a new Figure.

Every figure function of the package takes ``ax=`` (one panel) or ``fig=`` (several, a
Figure or SubFigure the panels are laid into) and returns the Figure it drew on; given a
``path`` it also writes it there. A new Figure is matplotlib's Figure class made directly,
outside pyplot: no backend is chosen, no figure is left open for anyone to close, and a
notebook shows it once, as the value of a cell (under the inline backend, active once
pyplot is imported or ``%matplotlib inline`` has run). ``savefig`` renders it with Agg.

matplotlib is imported with the first figure, so that a command that draws none does not
pay for it.
"""
from __future__ import annotations


def figure(fig=None, **options):
    """``fig`` if given (its size and layout are the caller's), else ``Figure(**options)``."""
    if fig is not None:
        return fig
    from matplotlib.figure import Figure

    return Figure(**options)


def axes(ax=None, **options):
    """``ax`` if given, else the one Axes of a new ``Figure(**options)``."""
    return figure(**options).subplots() if ax is None else ax


def finish(fig, path=None, dpi: int = 110):
    """The Figure holding ``fig`` (a Figure, or a SubFigure of one), first written to
    ``path`` (PNG at ``dpi``) if a path is given."""
    root = fig.figure  # a Figure's figure is itself
    if path is not None:
        root.savefig(path, dpi=dpi)
    return root
