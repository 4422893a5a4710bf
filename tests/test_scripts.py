"""The scripts of scripts/, each run as a user runs it, in a fresh process outside the checkout.

Each writes into a temporary file instead of results/, takes ``--quick`` where it offers it,
and is held to a value that results/REPRODUCTION.md or results/README.md quotes.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPTS = ROOT / "scripts"
RESULTS = ROOT / "results"

pytestmark = pytest.mark.slow


def run(tmp_path, name: str, *args: str) -> str:
    """The script's output; what it wrote to --out must be what it printed."""
    out = tmp_path / f"{name}.txt"
    done = subprocess.run([sys.executable, str(SCRIPTS / f"{name}.py"), "--out", str(out),
                           *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.read_text() == done.stdout
    return done.stdout


def numbers(line: str) -> list[float]:
    return [float(v) for v in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", line)]


def kept_rows(path: Path, prefix: str) -> list[str]:
    return [line for line in path.read_text().splitlines() if line.startswith(prefix)]


@pytest.mark.process
def test_aircraft6_calibration_quick_gives_the_residuals_of_aircraft6s_docstring(tmp_path):
    out = run(tmp_path, "aircraft6_calibration", "--quick")
    line = next(x for x in out.splitlines() if x.startswith("target residuals"))
    residuals = numbers(line.partition(":")[2])
    assert residuals == pytest.approx([-0.021, -0.008, 0.019, 0.018, 0.0045, -0.0046, 0.023],
                                      abs=1e-3)
    assert "steps of 0.01 from (1.1, -0.10) that lower every J_i: 0.303 %" in out


@pytest.mark.process
def test_claim_03_reference_error(tmp_path):
    out = run(tmp_path, "reproduce_claim_03_reference_error")
    rms = numbers(out.partition(":")[2])
    assert rms == pytest.approx([9.7e-8, 5.5e-8, 1.2e-8, 2.8e-11, 1.1e-8, 1.1e-8], rel=0.05)


@pytest.mark.process
def test_claim_03_milne_reynolds_from_the_reference(tmp_path):
    out = run(tmp_path, "reproduce_claim_03_exact_start").splitlines()
    J = numbers(out[0].partition(" J ")[2])
    assert J == pytest.approx([9.0e-5, 3.0e-5, 7.8e-6, 1.4e-8, 4.9e-6, 5.7e-6], rel=0.03)
    assert out[-1] == "aircraft6 T 0.5 m never aborted"
    assert all("runs" in line for line in out[1:-1])


@pytest.mark.process
def test_claim_09_j1_is_least_just_above_one(tmp_path):
    out = run(tmp_path, "reproduce_claim_09")
    assert out.strip() == "J1 least 0.557 ft at lambda_0 = 1.000205; J1(1) = 3.811 ft"


@pytest.mark.process
def test_claim_10_nothing_dominates_the_papers_arso2_on_aircraft12(tmp_path):
    out = run(tmp_path, "reproduce_claim_10", "--quick")
    assert out.startswith("0 of 1681 grid points dominate")


@pytest.mark.process
def test_claim_12_milne_reynolds_against_the_corrector_spacing(tmp_path):
    out = {tuple(line.split()[:3]): line.split()[3:]
           for line in run(tmp_path, "reproduce_claim_12").splitlines()[1:]}
    aborted = {key for key, J in out.items() if J == ["aborted"]}
    assert aborted == ({("aircraft6", "0.5", m) for m in ("5", "10", "never")}
                       | {("aircraft12", "0.5", m) for m in ("1", "2", "3", "4", "5", "10", "never")}
                       | {("aircraft12", "0.25", "never")})
    assert float(out[("aircraft6", "0.5", "2")][0]) == pytest.approx(0.0102, rel=0.01)
    assert float(out[("aircraft6", "0.25", "never")][0]) == pytest.approx(0.472, rel=0.01)


@pytest.mark.process
def test_claim_13_milne_reynolds_calls_the_rhs_250_times_against_60(tmp_path):
    out = run(tmp_path, "reproduce_claim_13", "--quick").splitlines()
    # The times depend on the machine's load; the counts do not.
    pattern = r"MR [\d.]+ ms, 250 calls; AB2 [\d.]+ ms, 60 calls; time ratio [\d.]+"
    assert [line.split()[0] for line in out] == ["aircraft6", "aircraft12"]
    assert all(re.fullmatch(r"\S+ " + pattern, line) for line in out)


@pytest.mark.process
def test_claims_14_and_27_from_the_kept_summaries_rewrite_the_kept_file(tmp_path):
    out = run(tmp_path, "reproduce_claim_14", "--summary", str(RESULTS / "summary.csv"),
              "--summary", str(RESULTS / "n5-8" / "summary.csv"))
    kept = (RESULTS / "reproduction" / "claim_14.txt").read_text()
    # The first line is the command, with the paths as given.
    assert out.splitlines()[1:] == kept.splitlines()[1:]
    assert [line.split(":")[0] for line in kept.splitlines() if line.startswith("N = ")] == \
        ["N = 5", "N = 6", "N = 7", "N = 8"]


@pytest.mark.process
def test_families_conditioning_quick_rewrites_the_kept_rows(tmp_path):
    out = run(tmp_path, "families_conditioning", "--quick")
    rows = [line for line in out.splitlines() if line.startswith("| oscillator | 2 |")]
    assert len(rows) == 2
    assert rows == kept_rows(RESULTS / "families" / "conditioning.md", "| oscillator | 2 |")


@pytest.mark.process
def test_robust_training_objective_quick_rewrites_the_kept_rows(tmp_path):
    out = run(tmp_path, "robust_training_objective", "--quick")
    rows = [line for line in out.splitlines() if line.startswith("| aircraft6 |")]
    assert len(rows) == 4
    assert rows == kept_rows(RESULTS / "robust" / "training_objective.md", "| aircraft6 |")


@pytest.mark.process
def test_first_answer_times_both_commands_beside_importing_numba(tmp_path):
    out = run(tmp_path, "first_answer", "--repeats", "1").splitlines()
    assert out[0] == "python scripts/first_answer.py --repeats 1"
    rows = {line.split("  ")[0]: numbers(line.split("  ", 1)[1]) for line in out[3:7]}
    numba, floor, evaluate, optimize = (rows[k] for k in (
        "python -P -c 'import numba'", "python -P first_load.py (numba's floor)",
        "python -P -m arso_bench evaluate --problem aircraft6 --operators ab2",
        "python -P -m arso_bench optimize --problem aircraft6 --optimizer arso --budget 10000"))
    assert len(numba) == 2 and 0 < numba[0] == numba[1]  # one run: best = median
    for row, line in ((evaluate, out[7]), (optimize, out[8])):
        assert row[2] == pytest.approx(row[0] - numba[0], abs=1.5e-3)
        beyond = numbers(line.partition(":")[2])
        assert beyond[0] == pytest.approx(row[2], abs=1e-3)
        assert beyond[2] == pytest.approx(row[0] - floor[0], abs=1.5e-3)


def test_box_shares_quick_rewrites_the_kept_aircraft6_rows(tmp_path):
    out = run(tmp_path, "box_shares", "--quick").splitlines()
    assert out[0] == "python scripts/box_shares.py --quick"
    rows = [line for line in out if line.startswith("aircraft6:input1")]
    # Its two rows of the box's shares, and a row per referenced cell of its cubes.
    assert sum(line.startswith("aircraft6:input1  ") for line in rows) == 2
    assert any(line.startswith("aircraft6:input1 N=2 consistent") for line in rows)
    assert rows == kept_rows(RESULTS / "box_shares.txt", "aircraft6:input1")


@pytest.mark.process
def test_signal_scales_quick_rewrites_the_kept_aircraft6_rows(tmp_path):
    out = run(tmp_path, "signal_scales", "--quick").splitlines()
    assert out[0] == "python scripts/signal_scales.py --quick"
    rows = [line for line in out if line.startswith("aircraft6:")]
    assert len(rows) == 2 and rows == kept_rows(RESULTS / "signal_scales.txt", "aircraft6:")


def test_thin_traces_keeps_all_but_j_and_lambdas_in_either_packing(tmp_path):
    from arso_bench.harness.record import TRACE_SCHEMA
    from arso_bench.harness.store import read_records

    traces = [{"schema": TRACE_SCHEMA, "run_id": f"{i:016x}", "evaluations": [1, 7],
               "seconds": [0.001, 0.02], "score": [-0.5 - i, -1.25 - i],
               "calls": [[1, 0, 0], [5, 1, 0]], "J": [[0.1, 0.2], [0.05, 0.1]],
               "lambdas": [[1.0, 0.0], [1.5, -0.5]]} for i in range(3)]
    source = tmp_path / "traces.jsonl"
    source.write_text("".join(json.dumps(t) + "\n" for t in traces))
    thinned = [{k: v for k, v in t.items() if k not in ("J", "lambdas")} for t in traces]
    for suffix in (".gz", ".xz"):
        out = tmp_path / f"thin{suffix}"
        for _ in range(2):  # the same traces, the same bytes
            before = out.read_bytes() if out.exists() else None
            done = subprocess.run([sys.executable, str(SCRIPTS / "thin_traces.py"), str(source),
                                   "--out", str(out)], capture_output=True, text=True)
            assert done.returncode == 0, done.stderr
            assert before is None or out.read_bytes() == before
        assert read_records(out, TRACE_SCHEMA) == thinned
    done = subprocess.run([sys.executable, str(SCRIPTS / "thin_traces.py"), str(source),
                           "--out", str(tmp_path / "thin.bz2")], capture_output=True, text=True)
    assert done.returncode == 2 and "--out must end in .gz or .xz" in done.stderr
