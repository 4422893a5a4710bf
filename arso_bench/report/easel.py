"""Drawing a report's figures side by side: each figure in a process of its own.

A report's figures are independent of one another and each costs about a second of
matplotlib (layout and rendering), several times the tables' arithmetic, so a report waits
mostly for them. :func:`draw` takes the pending figures as (function, path) pairs and draws
them in forked worker processes, one per core; a forked worker inherits the function and
its data, so nothing is pickled but the figure's index. Where ``fork`` is not available
(Windows, macOS' default), in a daemonic process (which may not have children) or with one
core, they are drawn here, one after the other. The files are the same either way.
"""
from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable
from pathlib import Path

Pending = tuple[Callable[[Path], object], Path]

_pending: list[Pending] = []  # what a forked worker draws, set before the fork


def draw(pending: list[Pending], jobs: int | None = None) -> list[Path]:
    """Draw every ``(function, path)`` of ``pending`` (``function(path)`` writes the file);
    the paths, in order. ``jobs``: worker processes (default: the cores, as `run --jobs`)."""
    global _pending
    jobs = min(len(pending), jobs or os.cpu_count() or 1)
    if jobs <= 1 or not _can_fork():
        for function, path in pending:
            function(path)
        return [path for _, path in pending]
    _pending = pending
    try:
        with multiprocessing.get_context("fork").Pool(jobs) as pool:
            # one figure per task, so that a long figure does not hold up a queue of short ones
            list(pool.imap_unordered(_draw, range(len(pending)), chunksize=1))
    finally:
        _pending = []
    return [path for _, path in pending]


def _draw(i: int) -> None:
    function, path = _pending[i]
    function(path)


def _can_fork() -> bool:
    return ("fork" in multiprocessing.get_all_start_methods()
            and not multiprocessing.current_process().daemon)
