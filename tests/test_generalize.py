"""The generalisation test: tune on one input, judge on others."""
import json
import math

import numpy as np

from arso_bench import get_problem, performance_index
from arso_bench.analysis.generalization import generalize
from arso_bench.cli.main import main

from commands import in_process


def test_transfer_is_judged_against_direct_tuning():
    tuned, transfers = generalize("aircraft6", "input1", ["input2"], "arso", 2, seed=0,
                                  budget=3000)
    (t,) = transfers
    p = get_problem("aircraft6:input2")
    np.testing.assert_array_equal(t.J_transferred, performance_index(p, np.array(tuned.lambdas)))
    np.testing.assert_array_equal(t.J_fd, performance_index(p, np.array([1.0])))
    np.testing.assert_allclose(t.ratio, t.J_transferred / t.J_direct)
    assert t.same_order == bool(np.all(t.ratio < 10))


def test_cli_rejects_an_unknown_input_before_tuning():
    out = in_process("generalize", "--problem", "aircraft6", "--train", "input1", "--test",
                     "input9")
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "input9" in out.stderr


def test_cli_json():
    out = in_process("generalize", "--problem", "aircraft6", "--train", "input2", "--test",
                     "input3", "--budget", "500", "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["tests"][0]["test"] == "input3" and len(doc["tests"][0]["J_direct"]) == 6


def test_family_reaches_every_tuning(capsys):
    assert main(["generalize", "--problem", "aircraft6", "--train", "input1", "--test",
                 "input2,input3", "--optimizer", "nelder-mead", "--params", "3", "--budget",
                 "150", "--family", "order:2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["family"] == "order:2" and doc["N"] == 3
    tuned = [doc["lambdas"]] + [t["lambdas_direct"] for t in doc["tests"]]
    assert len(tuned) == 3
    for lam in tuned:
        assert abs(math.fsum(lam) - 1) < 1e-12  # r = 0
        assert abs(-lam[1] - 2 * lam[2] - 0.5) < 1e-12  # r = 1
        assert lam[2] != 0.0  # searched, not left at Adams-Bashforth 2
    assert main(["generalize", "--problem", "aircraft6", "--train", "input1", "--test",
                 "input2", "--params", "2", "--budget", "50", "--family", "consistent"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("arso, N = 2, family consistent, tuned on aircraft6:input1: ")


def test_family_leaving_nothing_to_search_is_one_line(capsys):
    assert main(["generalize", "--problem", "aircraft6", "--train", "input1", "--test",
                 "input2", "--params", "2", "--family", "order:2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("arso-bench: error: --family order:2 with N = 2 is Adams-Bashforth 2")
