"""The rules that decide whether the report's tests can reject, against cases by hand."""
import math

import numpy as np
import pytest
from scipy.stats import f as fisher, mannwhitneyu

from arso_bench.report import ranking, statistics
from arso_bench.report.cells import by_cell
from arso_bench.report.runtimes import as_arrays


def run(run_id, optimizer, score, problem="toy", N=1, seed=0, evaluations=100):
    return {"run_id": run_id, "problem": problem, "optimizer": optimizer, "options": {},
            "N": N, "seed": seed, "budget": 1000, "evaluations": evaluations, "score": score,
            "status": "done", "cpu_seconds": None, "lambdas": [1.0] * N, "J": [1.0]}


def test_smallest_p_against_holms_first_threshold():
    # 2 / C(10, 5) = 2 / 252 = 0.0079 > 0.05 / 19; 2 / C(20, 10) = 1.1e-5 <= 0.05 / 1.
    assert ranking.smallest_p(5, 5) == pytest.approx(2 / 252)
    assert not ranking.testable(5, 5, 19)
    assert ranking.testable(10, 10, 1)
    assert ranking.testable(5, 5, 1) and not ranking.testable(2, 2, 1)
    assert ranking.smallest_p(2, 2) == pytest.approx(1 / 3) and ranking.smallest_p(1, 1) == 1


def test_the_leader_is_compared_with_each_other_method_only():
    rng = np.random.default_rng(0)
    runs = {f"m{i:02d}": (rng.permutation(10)[:5] + 10 * i, [0.0] * 5) for i in range(20)}
    rows = ranking.leader_tests(runs, "m03")
    assert len(rows) == 19 and {r["other"] for r in rows} == set(runs) - {"m03"}
    # 5 against 5 over 19 comparisons cannot reach 0.05 / 19, however far apart.
    assert not any(r["testable"] for r in rows)
    assert {statistics.p_text(r) for r in rows} == {"not testable with 5 runs"}
    assert ranking.not_testable((1, 1)) == "not testable with 1 run"
    # 10 against 10 with one comparison can: the exact p of separated samples is printed.
    (row,) = ranking.leader_tests({"a": (np.arange(10), [0.0] * 10),
                                   "b": (np.arange(10) + 10, [0.0] * 10)}, "a")
    assert row["testable"] and statistics.p_text(row) == "1.1e-05 *"


def test_failed_runs_rank_after_successes_by_final_score():
    # Leader a: reached at 10 and 20, missed with final -1.8; b: reached at 15, missed with
    # -1.5 and -0.5. Joint ranks a 1, 3, 4 and b 2, 5, 6: U_a = 8 - 6 = 2, and of the 20
    # orderings of 3 and 3, 4 give U <= 2: two-sided exact p = 2 * 4 / 20 = 0.4.
    ta, fa = [10, 20, math.inf], [-2.0, -2.0, -1.8]
    tb, fb = [15, math.inf, math.inf], [-2.0, -1.5, -0.5]
    assert ranking.runtime_ranks(ta + tb, fa + fb).tolist() == [1, 3, 4, 2, 5, 6]
    (row,) = ranking.leader_tests({"a": (ta, fa), "b": (tb, fb)}, "a")
    assert row["p"] == pytest.approx(0.4)
    assert row["p"] == pytest.approx(mannwhitneyu([1, 3, 4], [2, 5, 6], method="exact").pvalue)


def test_iman_davenport_F_by_hand():
    # Ranks [1,2,3], [1,3,2], [1,2,3], [2,1,3]: R = 5, 8, 11, chi2 = 12 / (4 * 3 * 4) * 210
    # - 3 * 4 * 4 = 4.5, F = 3 * 4.5 / (4 * 2 - 4.5) = 27 / 7 on 2 and 6 degrees of freedom.
    table = np.array([[1, 2, 3], [1, 3, 2], [1, 2, 3], [2, 1, 3]], float)
    res = ranking.friedman(table)
    assert res["statistic"] == pytest.approx(4.5)
    assert res["F"] == pytest.approx(27 / 7)
    assert res["p_F"] == pytest.approx(fisher.sf(27 / 7, 2, 6))


def store(problems, Ns, order):
    """One run per optimizer s1, s2, s3 and cell; ``order(problem, N)`` gives their scores."""
    return [run(f"{p}{N}{o}", o, s, problem=p, N=N)
            for p in problems for N in Ns for o, s in zip(("s1", "s2", "s3"), order(p, N))]


def test_the_N_of_one_instance_are_one_block(tmp_path):
    # N = 1 ranks s1, s2, s3 and N = 3 the reverse: one block, ranks averaged to 2, 2, 2.
    records = store(["toy"], [1, 3], lambda p, N: [-3, -2, -1] if N == 1 else [-1, -2, -3])
    cells = by_cell(records)
    (block,) = statistics.blocks(cells, ["s1", "s2", "s3"]).items()
    assert block[0] == ("toy", None) and block[1].tolist() == [2, 2, 2]
    body = statistics.section(records, {}, tmp_path, "toy", draw=False)["body"]
    assert "this store has 1 such instance(s) in 2 cells" in body
    two = store(["toy", "other"], [1, 3], lambda p, N: [-3, -2, -1])
    assert len(statistics.blocks(by_cell(two), ["s1", "s2", "s3"])) == 2


def test_a_critical_difference_that_separates_no_pair_is_said(tmp_path):
    # Two instances ranking alike: F infinite (p 0), but CD(3, 2) = 2.34 > the gap of 2.
    records = store(["a", "b"], [1], lambda p, N: [-3, -2, -1])
    body = statistics.section(records, {}, tmp_path, "toy", draw=False)["body"]
    assert "exceeds every gap in mean ranks (largest 2.00)" in body
    assert "Told apart" not in body
    # Twelve such instances: CD(3, 12) = 0.96, every pair told apart.
    records = store([f"p{i}" for i in range(12)], [1], lambda p, N: [-3, -2, -1])
    body = statistics.section(records, {}, tmp_path, "toy", draw=False)["body"]
    assert "Told apart (mean ranks differ by at least the critical difference): s1 / s2, " \
           "s1 / s3, s2 / s3." in body


def test_too_few_runs_print_not_testable_in_the_report(tmp_path):
    # Two runs each, s1 at the best score after 10 and 11 evaluations, s2 after 100 and 101:
    # however apart, the smallest p is 1/3, above 0.05 / 1.
    records = [run(f"{o}{s}", o, -2.0, seed=s) for o in ("s1", "s2") for s in (1, 2)]
    traces = {r["run_id"]: as_arrays({"evaluations": [1, e + r["seed"]], "score": [0.0, -2.0]})
              for r, e in zip(records, (10, 10, 100, 100))}
    out = statistics.section(records, traces, tmp_path, "toy", draw=False)
    assert "not testable with 2 runs |" in out["top"]
    assert "| not testable with 2 runs |" in out["body"]
