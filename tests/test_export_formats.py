"""export-data: a store's runs as COCO and IOHprofiler data, read back by cocopp, ioh's own
logger and iohinspector.

The fast tests pin the files on hand-made runs; the slow ones make a small store with the real
``run``, export it, and check that cocopp's aRT and iohinspector's best-so-far equal the
project's own.
"""
import json
import math
import warnings

import numpy as np
import pytest

from arso_bench.formats.best_so_far import f_of, instances, points, runs
from arso_bench.formats.coco import LOGGED_FOR_INFINITE, write_coco
from arso_bench.formats.ioh import write_ioh
from arso_bench.harness.store import Store
from arso_bench.report import ert
from arso_bench.report.cells import best_scores
from arso_bench.report.runtimes import as_arrays

from commands import in_process


def record(optimizer, seed, N, evaluations, score, run_id, status="done"):
    return {"run_id": run_id, "problem": "oscillator", "optimizer": optimizer, "options": {},
            "N": N, "seed": seed, "budget": 100, "status": status, "evaluations": evaluations,
            "score": score, "lambdas": [1.0] * N, "J": None, "variant": "default"}


def trace(run_id, evaluations, scores):
    return {"run_id": run_id, "evaluations": evaluations, "score": scores}


# Two optimizers, two seeds, N = 1: "b" on seed 9 is the best (score -1); "a" on seed 5 starts
# at evaluation 3 (a first call charged 3) and stops at 40; one error run is left out.
RECORDS = [record("a", 5, 1, 40, -0.5, "a5"), record("a", 9, 1, 100, -0.25, "a9"),
           record("b", 5, 1, 100, -0.75, "b5"), record("b", 9, 1, 60, -1.0, "b9"),
           record("b", 7, 1, 0, None, "bad", status="error")]
TRACES = {"a5": trace("a5", [3, 10], [0.0, -0.5]), "a9": trace("a9", [1, 50], [0.0, -0.25]),
          "b5": trace("b5", [1, 2, 80], [None, 0.0, -0.75]),
          "b9": trace("b9", [1, 30], [0.0, -1.0]), "bad": trace("bad", [], [])}


def test_f_is_ten_to_the_score_and_inf_where_there_is_none():
    assert f_of([0.0, -1.0, 0.5]) == pytest.approx([1.0, 0.1, 10 ** 0.5], rel=1e-15)
    assert list(f_of([np.inf, np.nan, 400.0])) == [np.inf] * 3


def test_points_begin_at_evaluation_one_and_end_at_the_records_count():
    e, f = points(RECORDS[0], TRACES["a5"])
    assert list(e) == [1, 3, 10, 40] and list(f) == [np.inf, 1.0, 10 ** -0.5, 10 ** -0.5]
    e, f = points(RECORDS[3], TRACES["b9"])
    assert list(e) == [1, 30, 60]


def test_instances_are_the_ranks_of_the_seeds_and_errors_are_left_out():
    assert instances(RECORDS) == {5: 1, 7: 2, 9: 3}
    kept = runs(RECORDS, TRACES)
    assert sorted((r.algorithm, r.instance) for r in kept) == [("a", 1), ("a", 2), ("b", 1),
                                                                ("b", 2)]


def test_coco_files_hold_f_less_f_opt_from_the_default_reference(tmp_path):
    done = write_coco(RECORDS, TRACES, tmp_path)
    assert done["algorithms"] == ["a", "b"] and done["runs"] == 4
    header, comment, data = (tmp_path / "a" / "bbobexp_f1.info").read_text().splitlines()
    assert header.startswith("suite = 'bbob', funcId = 1, DIM = 1, Precision = 1.000e-08, "
                             "algId = 'a'")
    assert comment.startswith("% arso-bench: oscillator, N = 1; f = 10**score")
    assert data == "data_f1/bbobexp_f1_DIM1.dat, 1:40|2.2e-01, 2:100|4.6e-01"
    fopt = 0.1  # 10**-1.0, the best final score of (oscillator, None, 1)
    text = (tmp_path / "a" / "data_f1" / "bbobexp_f1_DIM1.dat").read_text()
    assert text == (tmp_path / "a" / "data_f1" / "bbobexp_f1_DIM1.tdat").read_text()
    blocks = [b.splitlines() for b in text.split("% f evaluations")[1:]]
    assert [b[0].split("(")[1].split(")")[0] for b in blocks] == [f"{fopt:13.12e}"] * 2
    rows = [[float(v) for v in line.split()] for line in blocks[0][1:]]
    assert [r[0] for r in rows] == [1, 3, 10, 40] and all(r[1] == 0 for r in rows)
    assert rows[0][2:] == [LOGGED_FOR_INFINITE] * 3
    assert [r[2] for r in rows[1:]] == pytest.approx([1 - fopt, 10 ** -0.5 - fopt,
                                                      10 ** -0.5 - fopt], rel=1e-15)
    assert [r[3] for r in rows[1:]] == [r[4] for r in rows[1:]] == [1.0, 10 ** -0.5, 10 ** -0.5]
    last = (tmp_path / "b" / "data_f1" / "bbobexp_f1_DIM1.dat").read_text().splitlines()[-1]
    assert last.split()[:3] == ["60", "0", "0.0"]  # the best run ends at f_opt
    assert (tmp_path / "functions.txt").read_text() == "f1 oscillator\n"


def test_coco_reference_is_one_mapping_that_can_be_replaced(tmp_path):
    write_coco(RECORDS, TRACES, tmp_path / "default")
    write_coco(RECORDS, TRACES, tmp_path / "same", reference=best_scores(RECORDS))
    write_coco(RECORDS, TRACES, tmp_path / "other", reference={("oscillator", None, 1): -2.0})
    path = "b/data_f1/bbobexp_f1_DIM1.dat"
    assert (tmp_path / "same" / path).read_text() == (tmp_path / "default" / path).read_text()
    last = (tmp_path / "other" / path).read_text().splitlines()[-1].split()
    assert float(last[2]) == pytest.approx(0.1 - 0.01, rel=1e-15)
    done = write_coco(RECORDS, TRACES, tmp_path / "none", reference={})
    assert done["runs"] == 0 and done["left_out"] == [("oscillator", None, 1)]


def test_ioh_layout_is_the_ioh_analyzers(tmp_path):
    """One run replayed through ioh's own Analyzer logger gives the same files as ours."""
    import ioh

    r, t = record("a", 9, 2, 12, -0.25, "x"), trace("x", [1, 4, 9], [0.0, -0.125, -0.25])
    e, f = points(r, t)
    best = dict(zip(e, f))

    def objective(_x, counter=[0]):
        counter[0] += 1
        k = counter[0]  # a worse value between improvements; the best so far at the end
        return float(best.get(k, f[-1] if k == 12 else 2.0))

    problem = ioh.wrap_problem(objective, name="oscillator", dimension=2, instance=1,
                               optimization_type=ioh.OptimizationType.MIN, lb=-5, ub=5)
    logger = ioh.logger.Analyzer(root=str(tmp_path), folder_name="ioh", algorithm_name="a",
                                 store_positions=False)
    problem.attach_logger(logger)
    for _ in range(12):
        problem([1.0, 0.0])
    problem.reset()
    logger.close()
    write_ioh([r], {"x": t}, tmp_path / "ours")
    theirs_json, = (tmp_path / "ioh").glob("*.json")
    theirs, ours = json.loads(theirs_json.read_text()), json.loads(
        (tmp_path / "ours" / "a" / "IOHprofiler_f1_oscillator.json").read_text())
    assert set(ours) == set(theirs)
    assert ours["attributes"] == theirs["attributes"] == ["evaluations", "raw_y"]
    assert ours["maximization"] is theirs["maximization"] is False
    (s1,), (s2,) = ours["scenarios"], theirs["scenarios"]
    assert set(s1) == set(s2) and s1["dimension"] == s2["dimension"] == 2
    assert set(s1["runs"][0]) == set(s2["runs"][0]) and s1["runs"][0]["evals"] == 12
    assert s1["runs"][0]["best"]["evals"] == s2["runs"][0]["best"]["evals"] == 9
    assert s1["runs"][0]["best"]["y"] == pytest.approx(s2["runs"][0]["best"]["y"], rel=1e-12)
    rows = [[line.split() for line in (folder / s["path"]).read_text().splitlines()]
            for folder, s in ((tmp_path / "ours" / "a", s1), (theirs_json.parent, s2))]
    assert rows[0][0] == rows[1][0] == ["evaluations", "raw_y"]
    assert [int(a) for a, _ in rows[0][1:]] == [int(a) for a, _ in rows[1][1:]] == [1, 4, 9, 12]
    assert np.allclose([float(b) for _, b in rows[0][1:]], [float(b) for _, b in rows[1][1:]],
                       rtol=1e-9)


def test_export_data_refuses_bad_input_in_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    store = tmp_path / "store"
    store.mkdir()
    (store / "runs.jsonl").write_text("")
    for args, words in [((str(tmp_path / "missing"), "--format", "coco"), "is not a directory"),
                        ((str(tmp_path), "--format", "coco"), "holds no runs.jsonl"),
                        ((str(store), "--format", "csv"), "invalid choice: 'csv'")]:
        done = in_process("export-data", *args, "--out", str(tmp_path / "out"))
        assert done.returncode == 2 and done.stderr.count("\n") == 1 and words in done.stderr
    done = in_process("export-data", str(store), "--format", "ioh", "--out",
                      str(tmp_path / "file" / "out"))
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "is not a directory" in done.stderr


# The real sweep: three optimizers, N = 1 and 2, three seeds, a small budget.
SWEEP = ("--optimizers", "arso,nelder-mead,cma-es", "--problems", "oscillator", "--params",
         "1-2", "--seeds", "3", "--budget", "300", "--jobs", "1", "--quiet")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    base = tmp_path_factory.mktemp("formats")
    done = in_process("run", *SWEEP, "--out", str(base / "store"))
    assert done.returncode == 0, done.stderr
    for fmt in ("coco", "ioh"):
        done = in_process("export-data", str(base / "store"), "--format", fmt, "--out",
                          str(base / fmt))
        assert done.returncode == 0 and "18 runs of 3 optimizers on 1 functions" in done.stdout
    return base, Store(base / "store")


@pytest.fixture(scope="module")
def cocopp_output(exported):
    """cocopp's own post-processing of the COCO export, once: its data sets by algorithm."""
    import cocopp

    base, _ = exported
    # cocopp's bbob testbed compares with BBOB's best-2009 data, which has no such functions.
    cocopp.testbedsettings.GECCOBBOBTestbed.settings["reference_algorithm_filename"] = ""
    folders = " ".join(str(p) for p in sorted((base / "coco").iterdir()) if p.is_dir())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # fewer than BBOB's 15 instances, no archive online
        algorithms = cocopp.main(f"-o {base / 'cocopp'} {folders}")
    assert (base / "cocopp" / "index.html").exists()
    return algorithms


@pytest.mark.slow
@pytest.mark.xdist_group("formats")
def test_cocopp_art_equals_the_projects_art(exported, cocopp_output):
    _, store = exported
    traces = {k: as_arrays(t) for k, t in store.traces.items()}
    best = best_scores(store.records)
    compared = finite = unset = 0
    for (algorithm, _), datasets in cocopp_output.items():
        assert len(datasets) == 2
        for ds in datasets:
            ref = best[("oscillator", None, ds.dim)]
            # cocopp's targets: 5 per decade of f - f_opt, from 1 down to 1e-6.
            for k in range(0, -31, -1):
                target = float(np.power(10, k / 5))
                d = math.log10(1 + target / 10 ** ref)
                rows = [r for r in ert.table(store.records, traces, [d])
                        if r["optimizer"] == algorithm and r["cell"][2] == ds.dim]
                if not rows:  # a target the starts meet: the report sets none
                    unset += 1
                    continue
                row, = rows
                ours, theirs = row["art"], ds.detERT([target])[0]
                assert theirs == pytest.approx(ours, rel=1e-12) or ours == theirs == math.inf
                compared += 1
                finite += math.isfinite(ours)
    assert compared + unset == 3 * 2 * 31 and unset < compared and 0 < finite < compared


@pytest.mark.slow
@pytest.mark.xdist_group("formats")
def test_iohinspector_best_so_far_equals_the_stores_traces(exported):
    import iohinspector

    base, store = exported
    manager = iohinspector.DataManager()
    manager.add_folder(str(base / "ioh"))
    assert manager.n_runs == len(store.records) == 18
    rows = manager.load(monotonic=False, include_meta_data=True)
    seeds = sorted({r["seed"] for r in store.records})
    for r in store.records:
        t = store.traces[r["run_id"]]
        run = rows.filter((rows["algorithm_name"] == r["optimizer"]) &
                          (rows["dimension"] == r["N"]) &
                          (rows["instance"] == seeds.index(r["seed"]) + 1))
        evaluations, f = list(t["evaluations"]), [10.0 ** s for s in t["score"]]
        if evaluations[-1] < r["evaluations"]:  # the run stopped after its last improvement
            evaluations, f = evaluations + [r["evaluations"]], f + [f[-1]]
        assert run["evaluations"].to_list() == evaluations
        # f = 10**score: within a rounding of the power (numpy's and libm's differ by an ulp).
        assert run["raw_y"].to_list() == pytest.approx(f, rel=4e-16)
        assert run["evals"].to_list() == [r["evaluations"]] * len(f)
