"""A sweep: the specs not yet in the store, through an executor, into the store.

CLI -> plan of run specs -> executor -> one record per run -> store; this module is the
arrow between the executor and the store, plus the session log in ``sweep.json`` and the
problems' facts the report needs.
"""
from __future__ import annotations

import os
import platform
import socket
import time
import warnings
from datetime import datetime, timezone
from importlib import metadata

from .facts import problem_facts
from .plan import RunSpec, canonical
from .progress import Progress
from .store import Store, StoreError


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def finals_N2(store: Store, problem: str) -> list[list[float]]:
    """Final lambdas of the stored N = 2 runs on ``problem``."""
    return [r["lambdas"] for r in store.records
            if r["problem"] == problem and r["N"] == 2 and r["lambdas"] is not None]


# The fields of a record that come from its spec and define its cell, in the plan's words.
PLAN_FIELDS = ("problem", "optimizer", "options", "N", "seed", "budget", "start")


def check_plan(specs: list[RunSpec], store: Store):
    """A StoreError, one line, if the store holds runs that ``specs`` does not plan.

    A plan may grow what is stored (more seeds, N, optimizers or problems, each run with the
    settings of the stored ones), never change it: a resume at another budget, entropy,
    start or options would otherwise mix two plans in one cell of the report.
    """
    planned = {s.run_id for s in specs}
    # As specs: a record of an instance run holds the start it was given, not its spec's.
    stray = [RunSpec.from_dict(r) for r in store.records if r["run_id"] not in planned]
    if not stray:
        return
    plan_values = {f: {canonical(getattr(s, f) if f != "options" else dict(s.options))
                       for s in specs} for f in PLAN_FIELDS}
    differs = [f for f in PLAN_FIELDS
               if any(canonical(dict(r.options) if f == "options" else getattr(r, f))
                      not in plan_values[f] for r in stray)]
    examples = "; ".join(f"{f} {_values(stray, f)} where this plan has {_values(specs, f)}"
                         for f in differs) or "other settings"
    sessions = (store.read_json("sweep.json") or {}).get("sessions", [])
    hint = f"resume with its own plan ({sessions[-1]['command']})" if sessions and \
        "command" in sessions[-1] else "resume with the plan that made them"
    raise StoreError(f"{store.directory} holds {len(stray)} runs this plan does not have "
                     f"({examples}); {hint}, or use another --out")


def check_settings(store: Store):
    """A StoreError, one line, if the store holds runs made with other settings than this
    install gives the same optimizer and options (a default changed between versions):
    resumed, its cells would mix the two. Records from before runs held their settings pass.
    """
    from ..registry import get_optimizer
    from .record import settings

    now: dict = {}
    for r in store.records:
        stored = r.get("settings")
        if stored is None:
            continue
        key = (r["optimizer"], canonical(r["options"]))
        if key not in now:
            try:
                now[key] = settings(get_optimizer(r["optimizer"], **r["options"]))
            except Exception:  # not installed here: the sweep says so for its own runs
                now[key] = stored
        changed = sorted(k for k in set(stored) | set(now[key])
                         if stored.get(k) != now[key].get(k))
        if changed:
            k = changed[0]
            raise StoreError(f"{store.directory} holds runs of {r['optimizer']} made with "
                             f"{k}={stored.get(k)!r} where this install has "
                             f"{k}={now[key].get(k)!r}; resume with the version that made "
                             f"them, or use another --out")


def _values(specs: list[RunSpec], field: str) -> str:
    shown = sorted({canonical(dict(s.options) if field == "options" else getattr(s, field))
                    for s in specs})
    return ", ".join(shown[:3]) + (", ..." if len(shown) > 3 else "")


def sweep(specs: list[RunSpec], store: Store, executor, *, session: dict,
          quiet: bool = False, retry_errors: bool = False) -> dict:
    """Run the specs of ``specs`` that ``store`` lacks; the session as logged.

    Parameters
    ----------
    specs : list of RunSpec
        The whole plan; the ones already stored are skipped.
    store : Store
        Open for writing.
    executor : LocalExecutor or DaskExecutor
    session : dict
        How the sweep was asked for (command line, executor, jobs); logged with its times.
    quiet : bool
        No progress bar.
    retry_errors : bool
        Also run again the specs whose stored record is an error; the new record supersedes
        it (:class:`Store`).

    Returns
    -------
    dict
        The session: its settings, start, end, elapsed seconds, runs planned, done before,
        done now, errors, and whether it completed (False if interrupted or failed).
    """
    check_plan(specs, store)
    check_settings(store)
    done = store.done - (store.errors if retry_errors else set())
    todo = [s for s in specs if s.run_id not in done]
    before = [r for r in store.records if r["run_id"] in done]
    log = {**session, "started": _now(), "host": socket.gethostname(),
           "cpu_count": os.cpu_count(), "python": platform.python_version(),
           "platform": platform.platform(), "arso_bench": metadata.version("arso-bench"),
           "runs_planned": len(specs), "runs_done_before": len(before), "runs_done": 0,
           "errors": 0, "retried": len(store.done) - len(done), "complete": False}
    progress = Progress(len(specs), before, quiet=quiet)
    t0 = time.perf_counter()
    try:
        with executor:
            for spec, record, trace in executor.results(todo):
                store.append(record, trace)
                progress.update(record)
                log["runs_done"] += 1
                log["errors"] += record["status"] == "error"
            store_facts(store, sorted({s.problem for s in specs}), executor.call)
            log["screen_audit"] = screen_audits(store, specs)
        log["complete"] = True
    finally:
        progress.close()
        log["finished"] = _now()
        log["elapsed_seconds"] = round(time.perf_counter() - t0, 3)
        sessions = (store.read_json("sweep.json") or {"sessions": []})["sessions"]
        try:
            store.write_json("sweep.json", {"sessions": sessions + [log]})
        except StoreError:
            # A sweep stopped by an error (the store unwritable) reports that error, not this
            # consequence of it.
            if log["complete"]:
                raise
    return log


def store_facts(store: Store, problems: list[str], call=lambda fn, *args: fn(*args)):
    """Compute ``problems.json`` entries for ``problems`` (by ``call``, e.g. in a worker).

    A problem whose facts fail is warned about and left out; the report then says so.
    """
    facts = store.read_json("problems.json") or {}
    for problem in problems:
        try:
            facts[problem] = call(problem_facts, problem, finals_N2(store, problem))
        except Exception as exc:  # the runs are stored; only the report's extras are missing
            warnings.warn(f"facts of problem {problem!r} not computed: "
                          f"{type(exc).__name__}: {exc}", stacklevel=2)
    store.write_json("problems.json", facts)
    return facts


def screen_audits(store: Store, specs: list[RunSpec]) -> dict:
    """For each (problem, N) of the plan whose runs screened candidates: the runs, the
    candidates screened, and of those how many would have run to the end and how many would
    have improved their run's best so far (exact counts, each screened candidate simulated
    unseen: :class:`~arso_bench.objective.Objective`); ``{"problem N=2": {...}}``."""
    planned = {s.run_id for s in specs}
    cells: dict[str, dict] = {}
    for r in store.records:
        if r["run_id"] in planned and r.get("screened"):
            c = cells.setdefault(f"{r['problem']} N={r['N']}",
                                 {"runs": 0, "screened": 0, "screened_run": 0,
                                  "screened_better": 0})
            c["runs"] += 1
            for key in ("screened", "screened_run", "screened_better"):
                c[key] += r.get(key, 0)
    return dict(sorted(cells.items()))

