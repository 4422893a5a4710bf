"""The report's Table 1a / 1b analogs follow the problem: columns at its own T, with costs."""
import pytest

from arso_bench.harness.facts import CLASSICAL, problem_facts
from arso_bench.report.tables import table_1a, table_1b


@pytest.fixture(scope="module")
def cstr_facts():
    return problem_facts("cstr")


@pytest.mark.slow
def test_a_problem_without_published_data_gets_classical_columns_at_its_own_T(cstr_facts):
    T = cstr_facts["T"]
    ops = [(o["operator"], o["T"]) for o in cstr_facts["classical"]]
    assert ops == [("fd", T), ("delayed-tustin", T)] + [(f"ab{k}", T) for k in range(2, 10)] + \
        [(name, T) for name in ("milne-reynolds", "rk4", "rtrk-2", "rtrk-3", "rtrk-4",
                                "rtpc-2", "rtam-4", "rtpc-233", "rk4-stage-u")]
    text = table_1b(cstr_facts, N_max=2)
    assert "ab3 T=0.05 s (20 evals/s)" in text and "ab4" not in text
    assert "milne-reynolds T=0.05 s (40 evals/s)" in text
    assert "rk4 T=0.05 s (80 evals/s, u held at u(kT))" in text
    assert "0.25" not in text.splitlines()[0]


def test_the_paper_problem_keeps_the_papers_columns():
    facts = problem_facts("aircraft6")
    assert [(o["operator"], o["T"]) for o in facts["classical"]] == \
        [(name, T or 0.5) for name, T in CLASSICAL]
    assert "delayed-tustin T=0.25 s (4 evals/s)" in table_1b(facts)


def test_table_1a_shows_the_best_of_any_optimizer_beside_arso(cstr_facts):
    def record(optimizer, N, J, lambdas):
        return {"problem": "cstr", "optimizer": optimizer, "options": {}, "N": N, "J": J,
                "lambdas": lambdas, "score": sum(J), "status": "done", "seed": 0}
    runs = [record("arso", 2, [1.0, 2.0], [1.4, -0.4]),
            record("ipopt", 2, [0.5, 0.25], [1.5, -0.5])]
    header = table_1a(runs, "cstr", cstr_facts).splitlines()[0]
    assert "ARSO-2 ours" in header and "best N=2: ipopt" in header


def test_a_store_scored_against_forward_difference_is_reported_in_that_unit(local_store, tmp_path):
    import json
    import shutil

    import numpy as np

    from arso_bench.report.build import build
    from arso_bench.report.units import fd_J
    from arso_bench.scoring import MEANING

    store = shutil.copytree(local_store, tmp_path / "store")
    assert f"Score: {MEANING}" in (store / "report.md").read_text()
    # The same runs as a store made before the signal unit would hold them.
    J_fd = fd_J(json.loads((store / "problems.json").read_text())["oscillator"])
    lines = []
    for line in (store / "runs.jsonl").read_text().splitlines():
        r = json.loads(line)
        if r.get("J") is not None and r.get("score") is not None:
            r["score"] = float(np.mean(np.log10(np.asarray(r["J"]) / J_fd)))
        lines.append(json.dumps(r))
    (store / "runs.jsonl").write_text("\n".join(lines) + "\n")
    text = build(store)["markdown"]
    assert MEANING not in text
    assert ("Score: mean over states of log10(J_i / J_i(forward difference)) on oscillator, "
            "the unit of the score when this store was made") in text
