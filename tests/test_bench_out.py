"""``bench --out FILE``: every figure ``bench`` prints, with the machine, in one JSON file.

No speed is asserted: the figures depend on the machine and its load. What is pinned is the
file's contents: the keys, the ratios computed from the times beside them, the reference
kernel's J equal to the project's, the goals as stated, the machine described.
"""
import json
import math

import pytest

from arso_bench.cli.bench_layout import goals, met
from commands import in_process

TIMES = ("compiled_us", "batched_us", "casadi_us", "naive_us", "soa_us", "soa_one_us",
         "single_us", "batched_one_thread_us", "batched_threads_us")
RATIOS = ("ratio", "batched_ratio", "gradient_values", "hessian_values", "batched_over_soa",
          "threads_speedup", "single_over_soa_one")
MACHINE = {"host", "cores", "cpu", "load_average", "python", "platform", "arso-bench", "numba",
           "llvmlite", "numpy", "date"}


@pytest.mark.slow
def test_bench_out_writes_what_it_prints_with_the_machine(tmp_path):
    path = tmp_path / "figures" / "bench.json"
    out = in_process("bench", "--problem", "oscillator", "--params", "1", "--json",
                     "--out", str(path))
    assert out.returncode == 0, out.stderr
    printed, written = json.loads(out.stdout), json.loads(path.read_text())
    assert set(written) - set(printed) == {"machine"}
    assert {k: written[k] for k in printed} == printed
    assert set(TIMES + RATIOS) <= set(written)
    assert all(math.isfinite(written[k]) and written[k] > 0 for k in TIMES + RATIOS)
    assert written["problem"] == "oscillator" and written["N"] == 1 and written["steps"] == 60
    assert written["soa_identical"] is True
    # the ratios are of the times written beside them
    assert written["batched_over_soa"] == written["batched_one_thread_us"] / written["soa_us"]
    assert written["threads_speedup"] == (written["batched_one_thread_us"]
                                          / written["batched_threads_us"])
    assert written["single_over_soa_one"] == written["single_us"] / written["soa_one_us"]
    assert written["goals"] == goals(written["threads"])
    assert written["goals_met"] == met(written)
    assert set(written["machine"]) == MACHINE and written["machine"]["cores"] >= 1
    assert written["machine"]["date"].endswith("+00:00")


def test_the_goals_are_judged_at_their_thresholds():
    at = {"batched_over_soa": 1.15, "threads_speedup": 1.8, "single_over_soa_one": 1.3,
          "threads": 2}
    assert met(at) == dict.fromkeys(("batched_over_soa", "threads_speedup",
                                     "single_over_soa_one"), True)
    past = {**at, "batched_over_soa": 1.1501, "threads_speedup": 1.7999,
            "single_over_soa_one": 1.3001}
    assert not any(met(past).values())
    assert goals(2) == {"batched_over_soa": "<= 1.15", "threads_speedup": ">= 1.80",
                        "single_over_soa_one": "<= 1.3"}
    assert met({**at, "threads": 4})["threads_speedup"] is False  # 3.6 asked of 4 threads


def test_bench_refuses_an_out_file_it_cannot_write(tmp_path):
    out = in_process("bench", "--out", str(tmp_path / "figures.txt"))
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [
        f"arso-bench: error: bench: argument --out: {tmp_path / 'figures.txt'}: the file name must "
        "end in one of .json"]
