"""Fuzzing: any input to the Problem constructor or the command line yields a valid object or
the clear error, never an unexpected exception type; a `run` that cannot write its store
fails before a sweep starts."""
import io
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arso_bench import Problem, ProblemError, State
from arso_bench.cli.main import main
from arso_bench.problems import oscillator as osc

anything = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=5),
                     st.lists(st.floats(), max_size=3))
numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 100),
                    st.text(max_size=4), st.none())


@given(name=st.one_of(st.text(max_size=6), anything), x0=st.one_of(anything, st.lists(numbers, max_size=3)),
       T=numbers, horizon=numbers, substeps=st.one_of(st.integers(-2, 30), anything),
       bound=st.one_of(st.floats(), st.tuples(st.floats(), st.floats())),
       inputs=st.one_of(st.text(max_size=3), st.lists(st.text(max_size=3), max_size=2), anything))
def test_problem_constructor(name, x0, T, horizon, substeps, bound, inputs):
    try:
        states = (State("y", "m", bound), State("v", "m/s"))
        p = Problem(name, states, osc.rhs, osc.control, x0, T, horizon, substeps, inputs)
    except ProblemError:
        return
    assert p.n == 2 and p.M >= 1 and np.isfinite(p.x0).all() and p.T > 0


flags = {
    "optimize": ["--problem", "--optimizer", "--params", "--budget", "--seed", "--start", "--option"],
    "evaluate": ["--problem", "--operators", "--lambdas", "--T"],
}
values = st.one_of(st.sampled_from(["oscillator", "arso", "1", "2", "0", "-1", "1-", "a", "1-3",
                                    "13", "5", "0.5", "0.7", "1.5,-0.5", "inf", "nan", "x=1",
                                    "fd,ab2", "", "aircraft7", "budget=3"]),
                   st.text(max_size=6))


@given(command=st.sampled_from(sorted(flags)), data=st.data())
def test_command_line(command, data):
    chosen = data.draw(st.lists(st.sampled_from(flags[command]), max_size=5, unique=True))
    argv = [command]
    for flag in chosen:
        argv += [flag, data.draw(values)]
    if command == "optimize" and "--budget" not in chosen:
        argv += ["--budget", "20"]
    assert outcome(argv) in (0, 2)


def outcome(argv):
    """The exit status of ``main(argv)``; a failure must be one line on stderr."""
    err, out = io.StringIO(), io.StringIO()
    try:
        with redirect_stderr(err), redirect_stdout(out):
            code = main(argv)
    except SystemExit as exc:  # --help and friends
        code = exc.code
    if code == 2:
        lines = err.getvalue().strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("arso-bench: error: "), (argv, lines)
        assert "Traceback" not in err.getvalue()
    return code


@pytest.fixture(scope="module")
def regular_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("fuzz") / "file"
    path.write_text("a regular file\n")
    return path


run_flags = ["--optimizers", "--problems", "--params", "--seeds", "--budget", "--jobs",
             "--executor", "--scheduler", "--option", "--entropy", "--resume", "--quiet"]
run_values = st.one_of(
    st.sampled_from(["all", "arso", "arso,nelder-mead", "arsoo", "oscillator", "aircraft7",
                     "1", "0", "-1", "1-", "2-1", "1-3", "13", "2.5", "dask", "local",
                     "tcp://127.0.0.1:9", "arso:R=3", "arso:bogus=1", "R=3", ""]),
    # No digits: a long run of them as --seeds would plan millions of runs.
    st.text(alphabet="abc-:=,. ", max_size=6))


@given(data=st.data())
def test_run_with_an_unwritable_out_always_fails_fast(regular_file, data):
    """Whatever else is given, a sweep never starts: the store under a regular file is
    refused before any worker exists, or the arguments before it."""
    argv = ["run"]
    for flag in data.draw(st.lists(st.sampled_from(run_flags), max_size=6, unique=True)):
        argv += [flag] if flag in ("--resume", "--quiet") else [flag, data.draw(run_values)]
    assert outcome(argv + ["--out", f"{regular_file}/store"]) == 2


@given(name=st.text(max_size=8),
       extra=st.lists(st.sampled_from(["--json", "-x", "more", "--quiet", ""]), max_size=2))
def test_report_of_no_store_fails_with_one_line(regular_file, name, extra):
    assert outcome(["report", f"{regular_file.parent}/{name}", *extra]) == 2
