"""Bad input on the command line: exactly one line on stderr, ``arso-bench: error: ...``, that
names the problem, exit status 2, no traceback, nothing on stdout, no warning.

Two sets of cases. CASES are written by hand, each with what its line must say. GENERATED
are made from ``build_parser()``: for every option of every command, whatever commands it
has, bad values of the kind its validator declares (``arso_bench.cli.parse``), the option
without its value, a flag given one; an option without a kind fails
``test_every_option_declares_its_kind``. Every case runs in this process through
``main(argv)``; the few in SUBPROCESS also run as a user meets them, in a process of their own.

Each generated case puts the bad option first and the command's other options after it, all
good: a case whose check let its value through would run the command (cheaply: small budgets)
and fail on the exit status, or fail on a line that does not name the option.
"""
import gzip
import json
import os
import shutil
import subprocess
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor

import pytest

from arso_bench.cli import parse
from arso_bench.cli.main import build_parser, main

from builtin import builtin
from commands import said
from sweeps import read_lines, small_plan


THIRTEEN = ",".join(["0.1"] * 13)
HUGE = "99999999999999999999"


def run(*args):
    """A sweep with ``args`` first, so argparse meets them first; its other settings after, its
    store, unless ``args`` give another, under a regular file."""
    settings = {"--optimizers": "arso", "--problems": "oscillator", "--params": "1",
                "--seeds": "1", "--budget": "10", "--jobs": "1", "--out": "{file}/store"}
    rest = [x for k, v in settings.items() if k not in args for x in (k, v)]
    return ["run", *args, *rest, "--quiet"]


def optimize(*args):
    return ["optimize", "--problem", "oscillator", "--optimizer", "arso", "--budget", "10",
            *args]


# id: (argv, what the one line must say); the {placeholders} are made by `paths`.
CASES = {
    "unknown-problem": (["evaluate", "--problem", "oscilator"],
                        ["unknown problem 'oscilator' (did you mean 'oscillator'?)",
                         "; installed: ", *builtin("problems")]),
    "unknown-optimizer": (optimize("--optimizer", "arsoo"),
                          ["unknown optimizer 'arsoo' (did you mean 'arso'?)", "nelder-mead"]),
    "unknown-optimizer-in-sweep": (run("--optimizers", "arso,nelder-maed", "--out", "{tmp}"),
                                   ["'nelder-maed' (did you mean 'nelder-mead'?)"]),
    "params-zero": (optimize("--params", "0"), ["--params", "'0'"]),
    "params-negative": (run("--params", "-2"), ["--params", "'-2'"]),
    "params-open-range": (run("--params", "1-"), ["--params", "'1-'"]),
    "params-not-a-number": (optimize("--params", "a"), ["--params", "'a'"]),
    "params-above-12": (optimize("--params", "13"), ["--params: goes up to 12"]),
    "budget-zero": (optimize("--budget", "0"),
                    ["--budget: must be an integer from 1 to 1000000000, got '0'"]),
    "budget-fraction": (run("--budget", "2.5"), ["--budget: must be an integer from 1"]),
    "budget-huge": (optimize("--budget", HUGE), [f"--budget: must be an integer from 1 to "
                                                 f"1000000000, got '{HUGE}'"]),
    "seeds-zero": (run("--seeds", "0"), ["--seeds: must be an integer from 1"]),
    "T-zero": (["evaluate", "--problem", "oscillator", "--T", "0"],
               ["--T: must be positive"]),
    "T-negative": (["stability", "--problem", "oscillator", "--lambdas", "1.5,-0.5",
                    "--T", "-0.25"], ["--T: must be positive"]),
    "T-not-dividing-evaluate": (["evaluate", "--problem", "oscillator", "--T", "0.7"],
                                ["T = 0.7 does not divide the horizon 30"]),
    "T-not-dividing-stability": (["stability", "--problem", "oscillator", "--operator", "ab2",
                                  "--T", "0.7"], ["T = 0.7 does not divide the horizon 30"]),
    "lambdas-too-many": (["evaluate", "--problem", "oscillator", "--lambdas", THIRTEEN],
                         ["--lambdas: has 13 values; at most 12"]),
    "lambdas-empty": (["evaluate", "--problem", "oscillator", "--lambdas", ""],
                      ["--lambdas: must be comma-separated numbers"]),
    "lambdas-nan": (["evaluate", "--problem", "oscillator", "--lambdas", "1,nan"],
                    ["--lambdas: must be finite"]),
    "start-wrong-length": (optimize("--params", "2", "--start", "1,0,0"),
                           ["--start has 3 values for --params 2"]),
    "start-infinite": (optimize("--params", "2", "--start", "1,inf"),
                       ["--start: must be finite"]),
    "stability-lambdas-too-many": (["stability", "--problem", "oscillator", "--lambdas",
                                    THIRTEEN], ["--lambdas: has 13 values; at most 12"]),
    "stability-lambdas-infinite": (["stability", "--problem", "oscillator", "--lambdas",
                                    "1,-inf"], ["--lambdas: must be finite"]),
    "plot-under-a-file": (["stability", "--problem", "oscillator", "--operator", "ab2",
                           "--plot", "{file}/ab2.png"],
                          ["--plot: cannot write {file}/ab2.png: {file} is not a directory"]),
    "out-under-a-file": (run(), ["--out: cannot write {file}/store: {file} is not a directory"]),
    "out-in-proc": (run("--out", "/proc/arso-bench-store"), ["/proc/arso-bench-store"]),
    "report-of-text": (["report", "{text}"], ["runs.jsonl, line 1: not an arso-bench record"]),
    "resume-of-text": (run("--resume", "--out", "{text}"),
                       ["runs.jsonl, line 1: not an arso-bench record"]),
    "resume-of-other-json": (run("--resume", "--out", "{json}"),
                             ["runs.jsonl, line 1: not an arso-bench record"]),
    "report-of-foreign-problems-json": (["report", "{alien}"], [
        "{alien}/problems.json is not this store's problems.json; refusing a foreign"]),
    "report-of-damaged-traces": (["report", "{damaged}"], [
        "cannot read {damaged}/traces.jsonl.gz: the compressed file is damaged"]),
    "pareto-runs-of-one-foreign-line": (["pareto", "--problem", "oscillator", "--runs",
                                         "{oneline}/runs.jsonl"],
                                        ["{oneline}/runs.jsonl, line 1: not an arso-bench record"]),
    "report-of-one-foreign-line": (["report", "{oneline}"],
                                   ["{oneline}/runs.jsonl, line 1: not an arso-bench record"]),
    "pareto-runs-of-text": (["pareto", "--problem", "oscillator", "--runs", "{text}/runs.jsonl"],
                            ["{text}/runs.jsonl, line 1: not an arso-bench record "
                             "(arso-bench/run/1); refusing a foreign or damaged file"]),
    "family-leaving-nothing-to-search": (
        ["generalize", "--problem", "aircraft6", "--train", "input1", "--test", "input2",
         "--params", "2", "--family", "order:2"],
        ["--family order:2 with N = 2 is Adams-Bashforth 2, with nothing to search"]),
    "family-leaving-nothing-at-any-N": (
        ["work-precision", "--problem", "oscillator", "--family", "order:4", "--out", "{tmp}"],
        ["--family order:4 leaves nothing to search at N = 1-4"]),
    "family-longer-than-N": (["bench", "--params", "1", "--family", "order:2"],
                             ["--family: family order:2 needs N >= 2, got N = 1"]),
    "stability-lambdas-outside-family": (
        ["stability", "--problem", "oscillator", "--lambdas", "1.5,-0.4", "--family",
         "consistent"], ["--lambdas: lambdas (1.5, -0.4) are not in family consistent: order "
                         "condition r = 0 fails"]),
    "export-lambdas-outside-family": (
        ["export", "--problem", "oscillator", "--lambdas", "1,0", "--family", "order:2",
         "--out", "{tmp}"], ["--lambdas: lambdas (1, 0) are not in family order:2: order "
                             "condition r = 1 fails"]),
    "option-unknown": (optimize("--option", "bogus=1"),
                       ["arso: unknown option 'bogus'; valid options: F, R,"]),
    "option-unknown-in-sweep": (run("--option", "arso:bogus=1", "--out", "{tmp}"),
                                ["arso: unknown option 'bogus'; valid options: F, R,"]),
}

# Also run in a process of their own.
SUBPROCESS = ["budget-huge", "plot-under-a-file", "out-under-a-file", "report-of-text",
              "pareto-runs-of-text", "unknown-problem"]


# ---- generated cases ----------------------------------------------------------------------

# Good values of the options a command requires, and the cheap settings it runs with if a bad
# value got through; an option not named here gets the good value of its kind (GOOD).
BASE = {
    "run": {"--optimizers": "arso", "--problems": "oscillator", "--params": "1",
            "--seeds": "1", "--budget": "10", "--jobs": "1", "--out": "{tmp}"},
    "optimize": {"--budget": "10"},
    "generalize": {"--problem": "aircraft6", "--train": "input1", "--test": "input2",
                   "--budget": "10"},
    "stability": {"--operator": "ab2"},
    "evaluate": {"--operators": "fd"},
    "pareto": {"--grid": "3", "--weights": "1"},
    "work-precision": {"--budget": "1", "--out": "{tmp}"},
    "export": {"--problem": "oscillator", "--operator": "ab2", "--out": "{tmp}"},
    "simulate": {"--problem": "oscillator", "--operator": "ab2"},
    "operator": {"--problem": "oscillator", "--operator": "ab2"},
    "export-data": {"--format": "ioh", "--out": "{tmp}"},
    "references": {"--problems": "oscillator", "--params": "1", "--optimizers": "nelder-mead",
                   "--seeds": "1", "--budget": "10", "--jobs": "1", "--out": "{tmp}/r.json"},
}
# Options that exclude another of BASE: testing the first drops the second.
EXCLUDES = {("stability", "--lambdas"): "--operator", ("export", "--lambdas"): "--operator",
            ("export", "--store"): "--operator", ("simulate", "--lambdas"): "--operator",
            ("simulate", "--store"): "--operator", ("operator", "--lambdas"): "--operator",
            ("operator", "--store"): "--operator"}
GOOD = {("name", "problem"): "oscillator", ("name", "optimizer"): "arso",
        ("name", "operator"): "ab2", ("name", "input"): "input1", ("store", None): "{store}"}


def bad_values(validator) -> list[tuple[str, str | None]]:
    """(bad value, what the line must say besides the option) for a validator's kind."""
    kind = validator.kind
    if kind == "integer":
        lo, hi = validator.least, validator.limit
        values = {str(lo - 1), "-1", "2.5", "x", "", "nan", str(hi + 1)} | \
            ({HUGE} if int(HUGE) > hi else set())
        return [(v, None) for v in sorted(values)]
    if kind == "float":
        return [(v, None) for v in ("0", "-1", "nan", "inf", "-inf", "1e999", "x", "")]
    if kind == "real":
        return [(v, None) for v in ("nan", "inf", "-inf", "1e999", "x", "")]
    if kind == "floats":
        return [(v, None) for v in ("", "1,,2", "1,nan", "1,inf", "x", THIRTEEN, "1e999")]
    if kind in ("params", "param"):
        values = ["0", "-2", "1-", "2-1", "a", "13", "", HUGE, "1-99"]
        return [(v, None) for v in values + (["1-2"] if kind == "param" else [])]
    if kind == "name":
        unknown = f"no-such-{validator.of}"
        return [("", None), ("a,b", None), (unknown, unknown)]
    if kind == "names":
        unknown = f"no-such-{validator.of}"
        return [(",", None), ("a,,b", None), (unknown, unknown)] + \
            ([] if validator.empty else [("", None)])
    if kind == "option":
        return [("novalue", None), ("=1", None), ("no_such_option=1", "no_such_option")]
    if kind == "sweep-option":
        return [("nocolon", None), ("arso:novalue", None), (":R=1", None),
                ("no-such:R=1", "no-such"), ("arso:no_such_option=1", "no_such_option")]
    if kind == "address":
        return [("nonsense", None), ("tcp://127.0.0.1:99999", None), ("", None),
                ("tcp://127.0.0.1:8786", None)]  # the last: a scheduler without dask
    if kind == "store":
        return [(v, v) for v in ("{missing}", "{file}", "{empty}", "{text}", "{json}",
                                 "{binary}", "{nested}", "{oneline}", "{alien}", "{damaged}",
                                 "")]
    if kind == "runs":
        return [(v, v) for v in ("{missing}/runs.jsonl", "{empty}", "{text}/runs.jsonl",
                                 "{json}/runs.jsonl", "{binary}/runs.jsonl",
                                 "{oneline}/runs.jsonl", "")]
    if kind == "in-file":
        return [(v, v) for v in ("{missing}", "{empty}")] + [("", None)]
    if kind == "out-dir":
        return [("", None), ("{file}", "{file}"), ("{file}/sub", "{file}/sub")]
    if kind == "out-file":
        suffix = validator.suffixes[0]
        return [("", None), ("{empty}", "{empty}"), (f"{{file}}/x{suffix}", f"{{file}}/x{suffix}"),
                ("{empty}/x.xyz", suffix)]
    raise AssertionError(f"no bad values for kind {kind!r}")


def commands():
    """name -> subparser, for every command of the parser."""
    sub = next(a for a in build_parser()._actions if a.choices and a.dest == "command")
    return dict(sub.choices)


def options(parser):
    return [a for a in parser._actions if a.dest != "help"]


def switch(action) -> str:
    return action.option_strings[0] if action.option_strings else action.dest


def base_argv(command, parser, tested) -> list[str]:
    """The command's other options, good; positionals last."""
    given = dict(BASE.get(command, {}))
    if tested is not None:
        given.pop(EXCLUDES.get((command, switch(tested))), None)
    argv, positional = [], []
    for action in options(parser):
        if action is tested:
            continue
        name = switch(action)
        value = given.get(name)
        if value is None and (action.required or not action.option_strings):
            value = GOOD[action.type.kind, getattr(action.type, "of", None)]
        if value is None:
            continue
        (argv.extend([name, value]) if action.option_strings else positional.append(value))
    return argv + positional


def generated() -> dict[str, tuple[list[str], list[str]]]:
    cases = {}
    for command, parser in commands().items():
        cases[f"{command}-unknown-option"] = (
            [command, "--no-such-option", *base_argv(command, parser, None)],
            ["unrecognized arguments: --no-such-option"])
        for action in options(parser):
            name, base = switch(action), base_argv(command, parser, action)
            if action.nargs == 0:  # a flag
                cases[f"{command}{name}-given-a-value"] = (
                    [command, name, "surplus", *base], ["surplus"])
                continue
            if action.option_strings and action.nargs != "?":  # "?": the value is optional
                cases[f"{command}{name}-without-value"] = (
                    [command, *base, name],
                    [f"argument {name}: expected {'at least ' if action.nargs == '+' else ''}"
                     "one argument"])
            if action.choices:
                values = [("no-such-choice", "invalid choice: 'no-such-choice'")]
            else:
                values = bad_values(action.type)
            for i, (value, says) in enumerate(values):
                argv = [command, name, value, *base] if action.option_strings else \
                    [command, *base, value]
                cases[f"{command}{'-' if not action.option_strings else ''}{name}-{i}"] = (
                    argv, [name if says is None else says])
    return cases


GENERATED = generated()


# ---- running them -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def paths(tmp_path_factory):
    """A regular file, and stores that are not: a directory holding none, one holding text,
    JSON lines of another kind (a run record without the fields readers use, then a trace),
    bytes that are not UTF-8, one line of text without its newline (no cut-off record), or a
    directory named runs.jsonl; and two with a good record,
    one whose problems.json is a list, one whose compressed traces are damaged."""
    base = tmp_path_factory.mktemp("bad-input")
    (base / "file").write_text("a regular file\n")
    (base / "empty").mkdir()
    for name, data in (("text", b"Lorem ipsum dolor sit amet,\nconsectetur\n"),
                       ("json", b'{"schema":"arso-bench/run/1","run_id":"0123456789abcdef"}\n'
                                b'{"schema":"arso-bench/trace/1","run_id":"0123456789abcdef"}\n'),
                       ("binary", b"\xff\xfe\x00\x81\n\x9c\n"),
                       ("oneline", b"hello, world")):
        (base / name).mkdir()
        (base / name / "runs.jsonl").write_bytes(data)
    (base / "nested" / "runs.jsonl").mkdir(parents=True)
    record = {"schema": "arso-bench/run/1", "run_id": "0123456789abcdef",
              "problem": "oscillator", "optimizer": "arso", "N": 1, "seed": 0,
              "status": "budget", "lambdas": [1.0], "J": [1.0, 1.0]}
    for name in ("alien", "damaged"):
        (base / name).mkdir()
        (base / name / "runs.jsonl").write_text(json.dumps(record) + "\n")
    (base / "alien" / "problems.json").write_text("[1, 2]\n")
    packed = bytearray(gzip.compress(b'{"schema": "arso-bench/trace/1"}\n' * 100))
    packed[12:20] = b"\xff" * 8  # inside the deflate stream: header whole, data not
    (base / "damaged" / "traces.jsonl.gz").write_bytes(bytes(packed))
    return {name: str(base / name) for name in ("file", "empty", "text", "json", "binary",
                                                "oneline", "nested", "alien", "damaged",
                                                "missing")}


def filled(items, paths, tmp_path, store=None):
    return [item.format(tmp=tmp_path / "out", store=store, **paths) for item in items]


def check(code, out, err, says):
    lines = err.splitlines()
    assert code == 2, (code, err)
    assert len(lines) == 1 and lines[0].startswith("arso-bench: error: "), err
    assert "Traceback" not in err
    for part in says:
        assert part in lines[0], lines[0]
    assert out == ""


def in_process(argv, capsys):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main(argv)
    captured = capsys.readouterr()
    assert [str(w.message) for w in caught] == []
    return code, captured.out, captured.err


def test_the_cases_counted_in_the_readme():
    assert (len(CASES), len(GENERATED)) == (41, 738)


def test_every_option_declares_its_kind():
    """A new option, of a new command too, needs a validator of a kind with bad values."""
    missing = []
    for command, parser in commands().items():
        for action in options(parser):
            if action.nargs == 0 or action.choices:
                continue
            kind = getattr(action.type, "kind", None)
            if kind not in parse.KINDS:
                missing.append(f"{command} {switch(action)}")
            else:
                assert bad_values(action.type)
    assert missing == []


def test_every_command_is_covered():
    assert {argv[0] for argv, _ in GENERATED.values()} == set(commands())


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input(case, paths, tmp_path, capsys):
    argv, says = CASES[case]
    check(*in_process(filled(argv, paths, tmp_path), capsys), filled(says, paths, tmp_path))


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(GENERATED))
def test_generated_bad_input(case, paths, tmp_path, capsys, request):
    argv, says = GENERATED[case]
    store = request.getfixturevalue("local_store") if "{store}" in argv else None
    check(*in_process(filled(argv, paths, tmp_path, store), capsys),
          filled(says, paths, tmp_path, store))


@pytest.fixture(scope="module")
def outcomes(paths, tmp_path_factory):
    """The SUBPROCESS cases, each in a process of its own, all at once (each is a second of
    imports)."""
    tmp = tmp_path_factory.mktemp("subprocess")

    def one(case):
        argv = [sys.executable, "-P", "-m", "arso_bench", *filled(CASES[case][0], paths, tmp)]
        return case, subprocess.run(argv, capture_output=True, text=True, timeout=120)

    with ThreadPoolExecutor(os.cpu_count() or 2) as pool:
        return dict(pool.map(one, SUBPROCESS)), tmp


@pytest.mark.process
@pytest.mark.parametrize("case", SUBPROCESS)
def test_bad_input_in_a_process_of_its_own(case, outcomes, paths):
    done, tmp = outcomes
    done = done[case]
    check(done.returncode, done.stdout, done.stderr, filled(CASES[case][1], paths, tmp))


def cut_store(local_store, directory):
    """A copy of the store without its error run, the last record cut off mid-line."""
    shutil.copytree(local_store, directory)
    planned = {s.run_id for s in small_plan()}
    lines = [line for line in (directory / "runs.jsonl").read_text().splitlines(True)
             if json.loads(line)["run_id"] in planned]
    text = "".join(lines)
    (directory / "runs.jsonl").write_text(text[:len(text) - len(lines[-1]) // 2])
    return [l for l in read_lines(local_store / "runs.jsonl") if l["run_id"] in planned]


@pytest.mark.slow
def test_cut_off_last_line_costs_one_warning_and_no_run(local_store, tmp_path, capsys):
    directory = tmp_path / "store"
    records = cut_store(local_store, directory)
    assert main(["report", str(directory)]) == 0
    err = said(capsys.readouterr().err)
    assert err == [f"arso-bench: warning: {directory / 'runs.jsonl'}: the last line was cut "
                   "off (an interrupted write); ignored it (read-only)"]
    assert main(["pareto", "--problem", "oscillator", "--grid", "3", "--weights", "1",
                 "--runs", str(directory / "runs.jsonl")]) == 0
    err = said(capsys.readouterr().err)
    assert err == [f"arso-bench: warning: {directory / 'runs.jsonl'}: the last line was cut "
                   "off (an interrupted write); ignored it (read-only)"]
    argv = ["run", "--optimizers", "arso,nelder-mead", "--problems", "oscillator",
            "--params", "1,2", "--seeds", "2", "--budget", "400", "--jobs", "1",
            "--out", str(directory), "--resume", "--quiet"]
    assert main(argv) == 0
    err = said(capsys.readouterr().err)
    assert err == [f"arso-bench: warning: {directory / 'runs.jsonl'}: the last line was cut "
                   "off (an interrupted write); dropped it"]
    resumed = read_lines(directory / "runs.jsonl")
    assert [r["run_id"] for r in resumed] == [r["run_id"] for r in records]
    assert resumed[-1]["J"] == records[-1]["J"]
