"""What the scripts share: the file each one writes into results/, and its command line.

The scripts run against the installed ``arso_bench``, from any directory: ``python
scripts/NAME.py`` puts this folder on the path, not the checkout's root.
"""
from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

RESULTS = Path(__file__).resolve().parent.parent / "results"


def command_line(doc: str, out: Path, quick: str | None = None) -> argparse.ArgumentParser:
    """A parser with ``--out`` (default ``out``) and, where a script offers one, ``--quick``.

    Parameters
    ----------
    doc : str
        The script's docstring; its first line describes the command.
    out : Path
        The file the script writes by default, under ``results/``.
    quick : str, optional
        What ``--quick`` leaves out; None where the script is quick already.
    """
    parser = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    parser.add_argument("--out", type=Path, default=out,
                        help=f"file to write (default {out.relative_to(RESULTS.parent)})")
    if quick:
        parser.add_argument("--quick", action="store_true", help=quick)
    return parser


class _Both:
    def __init__(self, *streams):
        self.streams = streams

    def write(self, text):
        for s in self.streams:
            s.write(text)

    def flush(self):
        for s in self.streams:
            s.flush()


@contextlib.contextmanager
def tee(path: Path):
    """Print to the terminal and into ``path`` at once (its folder made if needed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f, contextlib.redirect_stdout(_Both(sys.stdout, f)):
        yield
