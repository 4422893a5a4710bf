"""Seconds to rebuild the default store's report: ``report`` in new processes, figures on one
core and on every core.

Run ``python scripts/report_seconds.py``: it copies the files ``report`` reads (records,
traces, sweep and problems) of ``results/`` into a temporary store, then runs ``python -P -m
arso_bench report STORE`` ``--repeats`` times, and as many times with its figures drawn in
its own process alone (``--jobs 1``), round-robin so that a change in the
machine's load falls on both alike, and writes the best and median wall seconds and the CPU
seconds of each (the process and its children) to ``results/report_seconds.txt``. The best
of several, not the mean: other processes on a shared machine only ever add time (ours).
"""
from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from outfile import RESULTS, command_line, tee

READ = ("runs.jsonl", "traces.jsonl.gz", "sweep.json", "problems.json")
GOAL = 10.0  # s of wall time on 2 cores


def timed(store: Path, jobs: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``report`` of ``store`` (and ``jobs``) in a new process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-P", "-m", "arso_bench", "report", str(store),
                           *jobs], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"report {store} failed:\n{done.stderr}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    parser = command_line(__doc__, RESULTS / "report_seconds.txt")
    parser.add_argument("--repeats", type=int, default=3,
                        help="reports per setting (default 3)")
    args = parser.parse_args()
    ways = {"figures on every core": [], "figures on one core": ["--jobs", "1"]}
    with tempfile.TemporaryDirectory() as folder:
        store = Path(folder) / "default"
        store.mkdir()
        for name in READ:
            shutil.copy(RESULTS / name, store / name)
        timed(store, [])  # the problem's kernels and facts are cached from here on
        times = {way: [] for way in ways}
        for _ in range(args.repeats):
            for way, jobs in ways.items():
                times[way].append(timed(store, jobs))
    with tee(args.out):
        print(f"python scripts/report_seconds.py --repeats {args.repeats}")
        print(f"report of results/ ({sum(1 for _ in open(RESULTS / 'runs.jsonl'))} runs) in a "
              f"new process, best of {args.repeats}; {os.cpu_count()} cores, "
              f"Python {sys.version.split()[0]}")
        print(f"{'figures':<24}  {'best wall s':>11}  {'median wall s':>13}  {'CPU s':>6}")
        for way, t in times.items():
            walls = sorted(w for w, _ in t)
            cpu = min(c for _, c in t)
            print(f"{way:<24}  {walls[0]:11.2f}  {walls[len(walls) // 2]:13.2f}  {cpu:6.2f}")
        best = min(w for w, _ in times["figures on every core"])
        print(f"report: {best:.2f} s ({'within' if best <= GOAL else 'above'} the goal of "
              f"{GOAL:g} s on 2 cores)")


if __name__ == "__main__":
    main()
