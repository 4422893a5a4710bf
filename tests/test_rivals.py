"""A small aircraft6 sweep: the rivals a researcher expects reach the best known scores.

The best known scores are the lowest final scores of the committed default sweep
(results/runs.jsonl, aircraft6, budget 10,000): -1.2551 at N = 2, -1.5074 at N = 4 (both
Nelder-Mead). CMA-ES, differential evolution, sqpmethod (with qpOASES) and IPOPT (tol 1e-6)
run with their authors' settings must end within 0.05 decades of them.
"""
import pytest

from arso_bench.harness.plan import plan
from arso_bench.harness.record import execute

BEST_KNOWN = {2: -1.2551, 4: -1.5074}
RIVALS = ["cma-es", "differential-evolution", "sqpmethod", "ipopt"]


@pytest.fixture(scope="module")
def records():
    specs = plan(["aircraft6"], [(name, {}) for name in RIVALS], [2, 4], 1, 10_000)
    return [execute(spec)[0] for spec in specs]


@pytest.mark.slow
@pytest.mark.parametrize("N", [2, 4])
@pytest.mark.parametrize("name", RIVALS)
def test_rival_reaches_the_best_known_score(records, name, N):
    (record,) = [r for r in records if r["optimizer"] == name and r["N"] == N]
    assert record["status"] in ("done", "budget"), record["message"]
    assert record["score"] <= BEST_KNOWN[N] + 0.05, record["score"]
    assert record["evaluations"] <= 10_000
