"""export: the card, the Python stepper and the C, compiled and checked against simulate."""
import importlib.util
import json
import math
import os
import shutil

import numpy as np
import pytest

import outside_package
from arso_bench import simulate
from arso_bench.engine.simulation import performance_index
from arso_bench.export import export
from arso_bench.export.check import CHECK_RTOL, check
from arso_bench.harness.plan import RunSpec
from arso_bench.harness.record import execute
from arso_bench.harness.store import Store
from arso_bench.registry import get_problem
from arso_bench.report.runtimes import summary

from commands import in_a_process

ARSO2 = (1.50358, -0.503)  # Beale & Cook 1978, Table 1a, column ARSO-2
AB3 = (23 / 12, -16 / 12, 5 / 12)  # no short decimal form: full precision matters

needs_cc = pytest.mark.skipif(not any(map(shutil.which, ("cc", "gcc", "clang"))),
                              reason="no C compiler on this machine")


@pytest.fixture
def outside(tmp_path, monkeypatch):
    (tmp_path / "pkg").mkdir()
    outside_package.install(tmp_path / "pkg", monkeypatch)
    return tmp_path / "pkg"


@pytest.mark.slow
@needs_cc
@pytest.mark.parametrize("name, lambdas", [("aircraft6", ARSO2), ("aircraft12", AB3),
                                           ("vdp", (1.5, -0.5))])
def test_compiled_c_matches_simulate(outside, tmp_path, name, lambdas):
    problem = get_problem(name)
    card = export(problem, lambdas, tmp_path / "out", command="test")
    result = check(problem, lambdas, tmp_path / "out")
    assert result.passed and result.max_relative_difference <= CHECK_RTOL
    assert result.samples == problem.M + 1 and result.aborted_at is None
    assert card["c_model"] == "arso_model.c"


@needs_cc
def test_check_fails_when_the_c_differs(tmp_path):
    problem = get_problem("aircraft6")
    export(problem, ARSO2, tmp_path)
    source = (tmp_path / "arso_operator.c").read_text()
    assert "{1.50358, -0.503}" in source
    (tmp_path / "arso_operator.c").write_text(source.replace("-0.503}", "-0.50300001}"))
    result = check(problem, ARSO2, tmp_path)
    assert not result.passed and result.max_relative_difference > CHECK_RTOL


def test_card_holds_full_precision_and_the_facts(tmp_path):
    problem = get_problem("aircraft12")
    card = export(problem, AB3, tmp_path, command="python -m arso_bench export ...")
    on_disk = json.loads((tmp_path / "operator.json").read_text())
    assert on_disk == card
    assert tuple(card["lambdas"]) == AB3  # bit for bit
    assert card["consistency"] == math.fsum(AB3) - 1 and abs(card["consistency"]) < 1e-15
    assert card["N"] == 3 and card["T"] == problem.T
    J = performance_index(problem, np.array(AB3))
    assert list(card["J"].values()) == list(J)
    assert card["stability"]["verdict"] in ("stable", "unstable")
    assert card["command"].startswith("python -m arso_bench export")
    assert card["arso_bench_version"] == "0.1.0" and card["problem"] == "aircraft12"
    assert sorted(card["files"]) == sorted(p.name for p in tmp_path.iterdir() if p.is_file())


def test_python_stepper_reproduces_simulate_bit_for_bit(tmp_path):
    problem = get_problem("aircraft6")
    export(problem, ARSO2, tmp_path)
    spec = importlib.util.spec_from_file_location("stepper", tmp_path / "arso_operator.py")
    stepper = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(stepper)
    assert stepper.LAMBDAS == ARSO2 and stepper.T == problem.T
    U = problem.sample_control(np.arange(problem.M) * problem.T)
    op = stepper.Operator(problem.x0)
    X = [list(problem.x0)] + [op.advance(problem.rhs(np.array(op.x), U[k]))
                              for k in range(problem.M)]
    np.testing.assert_array_equal(np.array(X), simulate(problem, ARSO2))


def test_untraceable_problem_exports_the_operator_but_no_c_model(outside, tmp_path):
    card = export(get_problem("vdp-branch"), (1.5, -0.5), tmp_path)
    assert card["c_model"] is None and "truth value" in card["c_model_why_not"]
    assert card["stability"]["verdict"] is None
    assert (tmp_path / "arso_operator.c").exists() and not (tmp_path / "arso_rhs.c").exists()


def _cli(*args, env=None, cwd=None):
    return in_a_process(*args, env=env, cwd=cwd)


@pytest.mark.process
@needs_cc
def test_cli_export_check_from_a_store_cell(tmp_path):
    specs = [RunSpec("oscillator", "nelder-mead", (), 2, seed, 60) for seed in (1, 2)]
    with Store(tmp_path / "store", writable=True) as store:
        records = []
        for spec in specs:
            record, trace = execute(spec)
            store.append(record, trace)
            records.append(record)
    best = min(records, key=lambda r: r["score"])
    row = summary(records, {})[0]  # summary.csv's row of the cell names its best operator
    assert row["best_run_id"] == best["run_id"]
    assert row["best_lambdas"] == " ".join(repr(v) for v in best["lambdas"])
    done = _cli("export", "--store", str(tmp_path / "store"), "--optimizer", "nelder-mead",
                "--params", "2", "--out", str(tmp_path / "out"), "--check")
    assert done.returncode == 0, done.stderr
    card = json.loads((tmp_path / "out" / "operator.json").read_text())
    assert card["lambdas"] == best["lambdas"]
    assert "check: " in done.stdout and ": passed" in done.stdout
    assert f"sum(lambda) - 1 = {sum(best['lambdas']) - 1:.3g}" in done.stdout


@pytest.mark.process
@needs_cc
@pytest.mark.parametrize("relative", [True, False], ids=["relative", "absolute"])
def test_cli_export_check_with_a_relative_or_absolute_out(tmp_path, relative):
    # The compiler runs inside the output folder: a relative --out must not reach it as is.
    out = "op" if relative else str(tmp_path / "op")
    done = _cli("export", "--problem", "oscillator", "--lambdas", "1.5,-0.5", "--out", out,
                "--check", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert ": passed" in done.stdout
    assert (tmp_path / "op" / "build" / "arso_run").exists()


@pytest.mark.process
def test_cli_out_that_cannot_be_created_is_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    done = _cli("export", "--problem", "oscillator", "--operator", "ab2", "--out",
                str(tmp_path / "file" / "out"))
    assert done.returncode == 2 and done.stderr.strip().count("\n") == 0
    assert done.stderr.startswith("arso-bench: error: ") and "cannot write " in done.stderr and "Traceback" not in \
        done.stderr


@pytest.mark.process
def test_cli_check_without_a_compiler_refuses_in_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "CC"}
    env["PATH"] = str(tmp_path)  # nothing on it
    done = _cli("export", "--problem", "oscillator", "--operator", "ab2", "--out",
                str(tmp_path / "out"), "--check", env=env)
    assert done.returncode == 2 and done.stderr.strip().count("\n") == 0
    assert done.stderr.startswith("arso-bench: error: --check: no C compiler found")
