"""The report's figures drawn side by side: the same files as one after the other, each
drawn once, a failing figure not lost."""
import os
import shutil

import pytest

from arso_bench.report import easel
from arso_bench.report.build import build


def _pid(path):
    path.write_text(str(os.getpid()))


def test_each_figure_is_drawn_once_in_a_worker(tmp_path):
    paths = [tmp_path / f"{i}.txt" for i in range(5)]
    assert easel.draw([(_pid, p) for p in paths], jobs=2) == paths
    pids = {int(p.read_text()) for p in paths}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2


def test_one_job_draws_here(tmp_path):
    paths = [tmp_path / f"{i}.txt" for i in range(3)]
    easel.draw([(_pid, p) for p in paths], jobs=1)
    assert {int(p.read_text()) for p in paths} == {os.getpid()}


def _fails(path):
    raise RuntimeError(f"cannot draw {path.name}")


def test_a_failing_figure_is_raised(tmp_path):
    with pytest.raises(RuntimeError, match="cannot draw b.png"):
        easel.draw([(_pid, tmp_path / "a.txt"), (_fails, tmp_path / "b.png")], jobs=2)


@pytest.mark.slow  # two reports of the small sweep
def test_parallel_figures_are_the_serial_ones(local_store, tmp_path):
    stores = []
    for jobs in (1, 2):
        copy = tmp_path / f"jobs{jobs}"
        shutil.copytree(local_store, copy)
        shutil.rmtree(copy / "figures")
        stores.append((copy, build(copy, jobs=jobs)))
    (serial, one), (parallel, two) = stores
    figures = sorted(p.name for p in (serial / "figures").iterdir())
    assert figures and figures == sorted(p.name for p in (parallel / "figures").iterdir())
    assert [p.name for p in one["paths"]] == [p.name for p in two["paths"]]
    for name in figures:
        assert (serial / "figures" / name).read_bytes() == \
            (parallel / "figures" / name).read_bytes(), name
