"""Every command of the command line, in a fresh process started outside the checkout.

The commands are read from the parser, so a new one is covered by the --help test at once and
fails the real-call test until it has a call of its own. The real calls are the slow tier:
together they take over a minute, most of it the figures of run, report and work-precision.
"""
import argparse
import csv
import functools
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import arso_bench
from arso_bench.cli.main import build_parser

ROOT = Path(__file__).resolve().parent.parent


def _commands() -> list[str]:
    # argparse keeps its subcommands only on this (private) action: the parser's own list.
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return list(sub.choices)


COMMANDS = _commands()


def cli(cwd: Path, *args: str, env=None) -> subprocess.CompletedProcess:
    # -P and a cwd outside the checkout: the installed package, as a user's shell finds it.
    return subprocess.run([sys.executable, "-P", "-m", "arso_bench", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def ok(cwd: Path, *args: str) -> str:
    done = cli(cwd, *args)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.mark.process
def test_the_fresh_process_imports_the_installed_package(tmp_path):
    done = subprocess.run([sys.executable, "-P", "-c", "import arso_bench; print(arso_bench.__file__)"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=60)
    path = Path(done.stdout.strip()).resolve()
    assert path == Path(arso_bench.__file__).resolve()
    assert not path.is_relative_to(ROOT)


@pytest.mark.process
@pytest.mark.parametrize("command", COMMANDS)
def test_help(tmp_path, command):
    out = ok(tmp_path, command, "--help")
    assert out.startswith(f"usage: arso-bench {command} ")


REAL_CALLS = {}


@functools.cache
def oscillator_optimum() -> float:
    """The best score of the oscillator at N = 2 in the free family, the simplex run to the
    score's resolution (what 50 evaluations of Nelder-Mead from (1, 0) reach there)."""
    return arso_bench.optimize("oscillator", "nelder-mead", 2, seed=0, budget=3000,
                               start=(1.5, -0.5), family="free",
                               options=dict(xatol=1e-10, fatol=1e-12)).score


def real_call(*commands: str):
    """Mark a test as the real call of ``commands``, in the slow tier."""
    def register(test):
        REAL_CALLS.update(dict.fromkeys(commands, test))
        return pytest.mark.slow(test)
    return register


def test_every_command_has_a_real_call():
    assert sorted(REAL_CALLS) == sorted(COMMANDS)


@pytest.mark.process
@real_call("list")
def test_list(tmp_path):
    out = ok(tmp_path, "list")
    assert {"problems:", "optimizers:", "suites:"} <= set(out.splitlines())
    assert "  oscillator " in out and "  nelder-mead " in out


@pytest.mark.process
@real_call("evaluate")
def test_evaluate(tmp_path):
    result, = json.loads(ok(tmp_path, "evaluate", "--problem", "oscillator", "--operators",
                            "ab2", "--json"))["results"]
    assert result["J"]["y"] == pytest.approx(0.0925233, rel=1e-6)
    assert not result["aborted"] and result["derivative_evals_per_second"] == 2.0


@pytest.mark.process
@real_call("optimize")
def test_optimize(tmp_path):
    r = json.loads(ok(tmp_path, "optimize", "--problem", "oscillator", "--optimizer",
                      "nelder-mead", "--params", "2", "--budget", "50", "--start", "1,0",
                      "--family", "free", "--json"))
    assert r["score"] == pytest.approx(oscillator_optimum(), abs=1e-5) and r["evaluations"] <= 50


@pytest.mark.process
@real_call("bench")
def test_bench(tmp_path):
    r = json.loads(ok(tmp_path, "bench", "--problem", "oscillator", "--params", "1", "--json"))
    assert r["steps"] == 60 and 0 < r["compiled_us"] < r["naive_us"]


@pytest.mark.process
@real_call("generalize")
def test_generalize(tmp_path):
    r = json.loads(ok(tmp_path, "generalize", "--problem", "vanderpol", "--train", "input1",
                      "--test", "input2", "--optimizer", "nelder-mead", "--budget", "50",
                      "--json"))
    test, = r["tests"]
    assert test["test"] == "input2" and test["same_order"]


@pytest.mark.process
@real_call("run", "report", "export-data")
def test_run_then_report(tmp_path):
    # One test for both, so that the sweep report reads is made once, in one worker.
    ok(tmp_path, "run", "--optimizers", "nelder-mead", "--problems", "oscillator", "--params",
       "2", "--seeds", "1", "--budget", "50", "--jobs", "1", "--out", "store", "--quiet")
    record, = [json.loads(line) for line in (tmp_path / "store" / "runs.jsonl").open()]
    assert record["optimizer"] == "nelder-mead" and record["evaluations"] <= 50
    assert record["score"] == pytest.approx(oscillator_optimum(), abs=1e-5)
    (tmp_path / "store" / "summary.csv").unlink()
    assert "report: store/report.md" in ok(tmp_path, "report", "store")
    row, = csv.DictReader((tmp_path / "store" / "summary.csv").open())
    assert float(row["best_known"]) == pytest.approx(record["score"], abs=1e-12)
    assert ok(tmp_path, "export-data", "store", "--format", "ioh", "--out", "ioh").startswith(
        "1 runs of 1 optimizers on 1 functions written to ioh (ioh)")
    data = json.loads((tmp_path / "ioh" / "nelder-mead" / "IOHprofiler_f1_oscillator.json")
                      .read_text())
    assert data["scenarios"][0]["runs"][0]["evals"] == record["evaluations"]


@pytest.mark.process
@real_call("stability")
def test_stability(tmp_path):
    r = json.loads(ok(tmp_path, "stability", "--problem", "oscillator", "--operator", "ab2",
                      "--json"))
    assert r["verdict"] == "stable" and r["samples"] == 60 and r["worst_margin"] < 0


@pytest.mark.process
@real_call("operator")
def test_operator(tmp_path):
    card = json.loads(ok(tmp_path, "operator", "--problem", "oscillator", "--operator", "ab2",
                         "--json"))
    assert card["lambdas"] == [1.5, -0.5] and card["order_conditions"]["order"] == 2
    assert card["comparison"][1]["operator"] == "ab2" and card["largest_stable_T"]["T"] > 0.5


@pytest.mark.process
@real_call("export")
def test_export(tmp_path):
    args = ("export", "--problem", "oscillator", "--operator", "ab2", "--out", "rel", "--check")
    if any(map(shutil.which, filter(None, (os.environ.get("CC"), "cc", "gcc", "clang")))):
        assert ": passed" in ok(tmp_path, *args)
        card = json.loads((tmp_path / "rel" / "operator.json").read_text())
        assert card["lambdas"] == [1.5, -0.5]
    else:
        done = cli(tmp_path, *args)
        assert done.returncode == 2 and done.stderr.count("\n") == 1
        assert done.stderr.startswith("arso-bench: error: --check: no C compiler found")


@pytest.mark.process
@real_call("simulate")
def test_simulate(tmp_path):
    r = json.loads(ok(tmp_path, "simulate", "--problem", "oscillator", "--operator", "ab2",
                      "--out", "sim", "--json"))
    assert r["J"]["y"] == pytest.approx(0.0925233, rel=1e-6) and r["aborted_at"] is None
    rows = list(csv.reader((tmp_path / "sim" / "trajectory.csv").open()))
    assert len(rows) == 1 + r["samples"] + 1  # the header, then x(0..M)


@pytest.mark.process
@real_call("pareto")
def test_pareto(tmp_path):
    r = json.loads(ok(tmp_path, "pareto", "--problem", "oscillator", "--grid", "20",
                      "--weights", "5", "--json"))
    assert r["N"] == 2 and r["set"]["count"] >= 1
    # Every point of the set beats forward difference on every state.
    assert all(max(J[i] / r["J_scale"][i] for i in range(2)) < 1 for J in r["set"]["J"])


@pytest.mark.process
@real_call("work-precision")
def test_work_precision(tmp_path):
    r = json.loads(ok(tmp_path, "work-precision", "--problem", "oscillator", "--budget", "20",
                      "--out", "wp", "--json"))
    assert r["budget"] == 20 and r["points"]
    assert all((tmp_path / f).exists() for f in r["files"])


@pytest.mark.process
@real_call("dynamic-errors")
def test_dynamic_errors(tmp_path):
    method, = json.loads(ok(tmp_path, "dynamic-errors", "--operators", "ab2", "--json"))["methods"]
    assert method["root_k"] == 2 and method["root_c"] == pytest.approx(-5 / 12, abs=1e-9)


@pytest.mark.process
@real_call("references")
def test_references_writes_the_best_point_and_keeps_a_better_one(tmp_path):
    args = ["references", "--problems", "oscillator", "--params", "2", "--optimizers",
            "nelder-mead", "--seeds", "1", "--jobs", "1", "--out", "refs.json"]
    out = ok(tmp_path, *args, "--budget", "300")
    assert "oscillator N=2 free: " in out and "written: refs.json" in out
    table = json.loads((tmp_path / "refs.json").read_text())
    entry = table["references"]["oscillator N=2 free"]
    assert entry["optimizer"] == "nelder-mead" and entry["evaluations"] == 300
    assert "--budget 300" in entry["command"] and len(entry["lambdas"]) == 2
    # A shorter run finds no better point: the entry is kept as it was.
    out = ok(tmp_path, *args, "--budget", "20")
    assert "kept" in out
    again = json.loads((tmp_path / "refs.json").read_text())["references"]["oscillator N=2 free"]
    assert again == entry
    # An entry made on another version of the problem (another J of forward difference) is
    # stale: replaced by this command's best, however much better it scored.
    table["references"]["oscillator N=2 free"]["J_scale"][0] *= 2
    (tmp_path / "refs.json").write_text(json.dumps(table))
    done = cli(tmp_path, *args, "--budget", "20")
    assert done.returncode == 0 and "was made on another version of oscillator" in done.stderr
    fresh = json.loads((tmp_path / "refs.json").read_text())["references"]["oscillator N=2 free"]
    assert fresh["evaluations"] == 20
