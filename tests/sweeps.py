"""The small sweep the harness tests share, and what they compare its records by."""
import functools
import json

from arso_bench.harness.executors import LocalExecutor
from arso_bench.harness.plan import RunSpec, plan
from arso_bench.harness.record import CIRCUMSTANTIAL
from arso_bench.harness.store import Store
from arso_bench.harness.sweep import sweep
from arso_bench.report.build import build

# Two built-in methods.
OPTIMIZERS = [("arso", {}), ("nelder-mead", {})]
BUDGET = 400


def small_plan():
    return list(plan(["oscillator"], OPTIMIZERS, [1, 2], 2, BUDGET))


# A run that raises: the optimizer refuses an unknown option inside the worker.
BAD = RunSpec("oscillator", "arso", (("no_such_option", 1),), 1, 7, BUDGET)


def comparable(record):
    return {k: v for k, v in record.items() if k not in CIRCUMSTANTIAL}


def comparable_trace(trace):
    return {k: v for k, v in trace.items() if k != "seconds"}


def read_lines(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


@functools.cache
def swept(base):
    """The small sweep run with the local executor into ``base``, its report built."""
    directory = base / "local-sweep"
    with Store(directory, writable=True) as store:
        log = sweep(small_plan() + [BAD], store, LocalExecutor(2, ["oscillator"]),
                    session={"command": "test"}, quiet=True)
    assert log["runs_done"] == len(small_plan()) + 1 and log["complete"]
    build(directory)
    return directory
