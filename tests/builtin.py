"""The plugins this distribution registers itself: what the tests pin, whatever other plugins
are installed beside it. The conformance kit (tests/test_conformance.py) runs over every
installed optimizer instead when ``ARSO_BENCH_CONFORMANCE=all``, as a plugin author runs it."""
import os
from importlib import metadata


def builtin(group: str) -> list[str]:
    """Names registered by arso-bench under ``arso_bench.GROUP`` (problems, optimizers, suites)."""
    eps = metadata.distribution("arso-bench").entry_points
    return sorted(ep.name for ep in eps if ep.group == f"arso_bench.{group}")


def conformance_optimizers() -> list[str]:
    """The optimizers the conformance kit checks: the built-in ones, or every installed one."""
    if os.environ.get("ARSO_BENCH_CONFORMANCE") == "all":
        from arso_bench import list_optimizers

        return list_optimizers()
    return builtin("optimizers")
