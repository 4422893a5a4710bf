"""Problems from FMUs: two FMI 2.0 model-exchange FMUs built here from tests/fmu_src, each
against the same model written as a Python problem.

The FMUs are compiled with the system C compiler against the FMI headers fmpy ships
(``fmpy/c-code``) and zipped with their modelDescription.xml. ``vanderpol.fmu`` is the
built-in ``vanderpol`` (mu = 1, x0 = (2, 0), T = 0.1, 15 s) with its input u held at 0;
``msd.fmu`` is a mass-spring-damper driven by a force F, with no DefaultExperiment stepSize.
"""
import csv
import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import fmpy
from arso_bench import get_problem, optimize, performance_index, reference, simulate
from arso_bench.engine.simulation import grid
from arso_bench.engine.validate import validate
from arso_bench.operators import get_operator
from arso_bench.plugins import PluginError
from arso_bench.problem import Problem, ProblemError, State
from arso_bench.problems.vanderpol import vanderpol
from commands import in_a_process, in_process, said
from scores import fd_score

SOURCES = Path(__file__).with_name("fmu_src")
HEADERS = Path(fmpy.__file__).with_name("c-code")
OPERATORS = ("ab2", "fd", "ab4")
M_, C_, K_ = 2.0, 0.8, 8.0  # msd's parameters, as msd.h and msd.xml give them


def build(model: str, out: Path) -> Path:
    """``out/MODEL.fmu`` from fmi2_me.c, MODEL.h and MODEL.xml."""
    tree = out / model
    binaries = tree / "binaries" / fmpy.platform
    binaries.mkdir(parents=True)
    subprocess.run(["cc", "-std=c99", "-O2", "-shared", "-fPIC", f"-I{HEADERS}", f"-I{SOURCES}",
                    f'-DMODEL="{model}.h"', str(SOURCES / "fmi2_me.c"), "-o",
                    str(binaries / f"{model}{fmpy.sharedLibraryExtension}")], check=True)
    shutil.copy(SOURCES / f"{model}.xml", tree / "modelDescription.xml")
    fmu = out / f"{model}.fmu"
    with zipfile.ZipFile(fmu, "w") as archive:
        for file in sorted(tree.rglob("*")):
            archive.write(file, file.relative_to(tree).as_posix())
    return fmu


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu")
    return {model: build(model, out) for model in ("vanderpol", "msd")}


def vanderpol_unforced() -> Problem:
    """The built-in vanderpol with its input held at 0, as the FMU's start value holds it."""
    return dataclasses.replace(vanderpol(), control=lambda t: (0.0,))


def msd_rhs(x, u):
    return (x[1], (u[0] - C_ * x[1] - K_ * x[0]) / M_)


def held(times, values):
    """The zero-order hold of values[k] over [times[k], times[k+1])."""
    def control(t):
        return (values[max(int(np.searchsorted(times, t, side="right")) - 1, 0)],)
    return control


def msd_python(T: float, control, jumps=()) -> Problem:
    return Problem("msd-python", (State("x", "m"), State("v", "m/s")), msd_rhs, control,
                   (0.1, 0.0), T, 10.0, 10, ("F",), jumps=jumps)


def force_csv(path: Path, T: float, M: int, columns=("t", "F")) -> np.ndarray:
    """A CSV of the force F: 0.5 N, 1.0 N from 2 s, -0.3 N from 5 s; returns the rows' F."""
    t = np.arange(M) * T
    F = np.where(t < 2.0 - 1e-9, 0.5, np.where(t < 5.0 - 1e-9, 1.0, -0.3))
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows([[f"{tk:.6f}", repr(float(Fk))][:len(columns)] for tk, Fk in zip(t, F)])
    return F


def J(problem, name):
    return performance_index(problem, np.array(get_operator(name).lambdas))


def test_the_model_description_makes_the_problem(fmus):
    p = get_problem(f"fmu:{fmus['vanderpol']}")
    assert p.state_names == ("y", "v")
    assert [s.unit for s in p.states] == ["", "1/s"]
    assert [s.limits for s in p.states] == [(-5.0, 5.0), (-50.0, 50.0)]  # min, max
    assert p.x0 == (2.0, 0.0) and p.inputs == ("u",)
    assert (p.T, p.horizon, p.M, p.ref_substeps) == (0.1, 15.0, 150, 10)
    assert "nominal y 2, v 3" in p.summary


def test_the_rhs_is_the_fmus_c_code(fmus):
    p = get_problem(f"fmu:{fmus['vanderpol']}")
    x, u = (1.5, -0.7), (0.25,)
    assert p.rhs(x, u) == (-0.7, 1.0 * (1 - 1.5 ** 2) * -0.7 - 1.5 + 0.25)
    compiled = validate(p)  # the load-time check: no symbolic and no batched path
    assert not compiled.symbolic and not compiled.batched
    assert "compiled C code" in compiled.reason
    assert compiled.reason.endswith("; tune it with a derivative-free method (nelder-mead, arso, "
                                    "...), or write the model as a Python problem for gradients "
                                    "and the linearisation (docs/fmu.md)")
    with pytest.raises(TypeError, match="compiled C code"):
        p.rhs((np.zeros(3), np.zeros(3)), u)


def test_an_fmi_error_gives_nan_derivatives(fmus, capsys):
    """vanderpol.fmu's fmi2GetDerivatives fails beyond |y| = 5, its declared range, and
    logs why."""
    p = get_problem(f"fmu:{fmus['vanderpol']}")
    capsys.readouterr()
    assert np.isnan(p.rhs((5.5, 0.0), (0.0,))).all()
    printed = capsys.readouterr()
    assert printed.out == ""
    assert printed.err == "arso-bench: vanderpol.fmu: error: the model is not valid at x[0] = 5.5\n"
    assert p.rhs((-5.0, 0.0), (0.0,)) == (0.0, 5.0)  # on the boundary, inside the range
    compiled = grid(p).kernels.rhs
    assert np.isnan(compiled(np.array([5.5, 0.0]), np.array([0.0]))).all()
    np.testing.assert_array_equal(compiled(np.array([-5.0, 0.0]), np.array([0.0])), [0.0, 5.0])


@pytest.mark.parametrize("name", OPERATORS)
def test_vanderpol_equals_the_builtin(fmus, name):
    p, q = get_problem(f"fmu:{fmus['vanderpol']}"), vanderpol_unforced()
    np.testing.assert_allclose(reference(p), reference(q), rtol=1e-12, atol=1e-12)
    Jp, Jq = J(p, name), J(q, name)
    assert np.all(np.isfinite(Jp)) and Jp.min() > 0
    np.testing.assert_allclose(Jp, Jq, rtol=1e-9, atol=0)


@pytest.mark.slow  # seconds of compiling: an FMU's kernels are not cached
def test_the_batched_kernel_serialises_the_fmus_calls(fmus):
    """Candidates run on numba's threads at once through one FMI instance: calls that
    interleaved would mix their states."""
    p = get_problem(f"fmu:{fmus['vanderpol']}")
    rng = np.random.default_rng(1)
    lambdas = np.array([1.5, -0.5]) + rng.uniform(-0.2, 0.2, size=(64, 2))
    batch = performance_index(p, lambdas)
    single = np.array([performance_index(p, lam) for lam in lambdas])
    np.testing.assert_array_equal(batch, single)
    np.testing.assert_allclose(batch, performance_index(vanderpol_unforced(), lambdas),
                               rtol=1e-9, atol=0)


@pytest.mark.slow  # seconds of compiling: an FMU's kernels are not cached
def test_the_rhs_leaves_numbas_threading_layer_unloaded(fmus):
    """A sweep's forkserver compiles and runs the single-candidate kernel; once numba's
    threading layer (GNU OpenMP) is loaded it can no longer fork its workers."""
    code = ("import sys, numba, numpy as np\n"
            "from arso_bench import get_problem, performance_index\n"
            "p = get_problem(sys.argv[1])\n"
            "performance_index(p, np.array([1.5, -0.5]))\n"
            "try:\n"
            "    print(numba.threading_layer())\n"
            "except ValueError:\n"
            "    print('unloaded')\n")
    done = subprocess.run([sys.executable, "-P", "-c", code, f"fmu:{fmus['vanderpol']}"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0 and done.stdout == "unloaded\n", done.stdout + done.stderr


def test_nelder_mead_finds_the_same_lambdas(fmus):
    p, q = get_problem(f"fmu:{fmus['vanderpol']}"), vanderpol_unforced()
    a = optimize(p, "nelder-mead", 2, seed=3, budget=300)
    b = optimize(q, "nelder-mead", 2, seed=3, budget=300)
    assert a.evaluations == b.evaluations and a.status == b.status
    np.testing.assert_allclose(a.lambdas, b.lambdas, rtol=0, atol=1e-6)
    assert a.score == pytest.approx(b.score, rel=1e-9) and a.score < fd_score(q) - 1.0


def test_optimize_on_the_command_line(fmus):
    """The same run given its start and family, which the command would otherwise choose."""
    r = in_process("optimize", "--problem", f"fmu:{fmus['vanderpol']}", "--optimizer",
                   "nelder-mead", "--params", "2", "--seed", "3", "--budget", "300",
                   "--start", "1,0", "--family", "free", "--json")
    assert r.returncode == 0, r.stderr
    lambdas = json.loads(r.stdout)["lambdas"]
    b = optimize(vanderpol_unforced(), "nelder-mead", 2, seed=3, budget=300, start=[1.0, 0.0],
                 family="free")
    np.testing.assert_allclose(lambdas, b.lambdas, rtol=0, atol=1e-6)
    assert not np.allclose(b.lambdas, [1.0, 0.0])


@pytest.mark.slow  # seconds of compiling: an FMU's kernels are not cached
def test_a_sweep_of_an_fmu_named_by_its_path(fmus, tmp_path):
    """``run`` on ``fmu:DIR/NAME.fmu``: the workers load the FMU, the report's figures are
    named after the problem with its path's separators replaced."""
    store = tmp_path / "store"
    r = in_a_process("run", "--optimizers", "nelder-mead", "--problems",
                     f"fmu:{fmus['vanderpol']}", "--params", "2", "--seeds", "2", "--budget",
                     "200", "--jobs", "1", "--quiet", "--out", str(store))
    assert r.returncode == 0, r.stderr
    records = [json.loads(line) for line in (store / "runs.jsonl").read_text().splitlines()]
    assert len(records) == 2 and all(r["score"] < 0 for r in records)
    figures = sorted(p.name for p in (store / "figures").iterdir())
    assert f"fmu-{str(fmus['vanderpol']).replace('/', '-')}-convergence.png" in figures


def test_a_gradient_method_is_refused_in_one_line(fmus):
    p = get_problem(f"fmu:{fmus['vanderpol']}")
    with pytest.raises(ProblemError, match=r"lbfgsb \(exact gradients\) is unavailable: .*"
                                           "compiled C code") as e:
        optimize(p, "lbfgsb", 2, seed=0, budget=50)
    assert "\n" not in str(e.value)
    r = in_process("optimize", "--problem", f"fmu:{fmus['vanderpol']}", "--optimizer",
                   "lbfgsb", "--budget", "50")
    assert r.returncode == 2
    errors = [line for line in said(r.stderr) if "error" in line]
    assert len(errors) == 1 and "exact gradients" in errors[0]


def test_bench_is_refused_in_one_line(fmus):
    r = in_process("bench", "--problem", f"fmu:{fmus['vanderpol']}")
    errors = [line for line in said(r.stderr) if "error" in line]
    assert r.returncode == 2 and len(errors) == 1, r.stderr
    assert "symbolic path" in errors[0] and "evaluate or optimize" in errors[0]


def test_export_writes_the_operator_without_a_c_model_and_stability_is_refused(fmus,
                                                                              tmp_path):
    spec = f"fmu:{fmus['vanderpol']}"
    r = in_process("export", "--problem", spec, "--operator", "ab2", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "operator.json").is_file() and (tmp_path / "arso_operator.py").is_file()
    assert not (tmp_path / "arso_rhs.c").exists() and "no C model" in r.stdout
    r = in_process("stability", "--problem", spec, "--operator", "ab2")
    errors = [line for line in said(r.stderr) if "error" in line]
    assert r.returncode == 2 and len(errors) == 1 and "linearisation" in errors[0]


@pytest.mark.slow  # seconds of compiling: an FMU's kernels are not cached
def test_msd_held_at_the_start_value(fmus):
    p = get_problem(f"fmu:{fmus['msd']}@0.05")
    assert p.inputs == ("F",) and p.jumps == () and p.horizon == 10.0 and p.T == 0.05
    assert [s.unit for s in p.states] == ["m", "m/s"]
    assert [s.limits for s in p.states] == [(-math.inf, math.inf)] * 2
    q = msd_python(0.05, lambda t: (0.5,))
    for name in OPERATORS:
        np.testing.assert_allclose(J(p, name), J(q, name), rtol=1e-9, atol=0)


def test_msd_driven_by_a_csv(fmus, tmp_path):
    T, M = 0.05, 200
    F = force_csv(tmp_path / "force.csv", T, M)
    p = get_problem(f"fmu:{fmus['msd']}:csv={tmp_path / 'force.csv'}@{T}")
    np.testing.assert_allclose(p.jumps, (2.0, 5.0), rtol=1e-12)
    q = msd_python(T, held(np.arange(M) * T, F), jumps=p.jumps)
    np.testing.assert_allclose(reference(p), reference(q), rtol=1e-12, atol=1e-15)
    for name in OPERATORS:
        np.testing.assert_allclose(J(p, name), J(q, name), rtol=1e-9, atol=0)
    # The force steps: the run differs from the one held at 0.5 N.
    assert not np.allclose(simulate(p, [1.0]), simulate(get_problem(f"fmu:{fmus['msd']}@{T}"),
                                                         [1.0]))


@pytest.mark.slow  # seconds of compiling: an FMU's kernels are not cached
def test_a_period_and_a_horizon_given_in_the_name(fmus):
    p = get_problem(f"fmu:{fmus['vanderpol']}@0.05")
    q = vanderpol_unforced().with_T(0.05)
    assert (p.T, p.M, p.ref_substeps) == (0.05, 300, q.ref_substeps)
    np.testing.assert_allclose(J(p, "ab2"), J(q, "ab2"), rtol=1e-9, atol=0)
    r = get_problem(f"fmu:{fmus['msd']}:horizon=4@0.1")
    assert (r.horizon, r.M) == (4.0, 40)
    np.testing.assert_allclose(
        J(r, "ab2"), J(dataclasses.replace(msd_python(0.1, lambda t: (0.5,)), horizon=4.0), "ab2"),
        rtol=1e-9, atol=0)


def test_a_model_without_inputs_gets_a_placeholder(fmus, tmp_path):
    """vanderpol.fmu with u declared a parameter: no input is left."""
    with zipfile.ZipFile(fmus["vanderpol"]) as z:
        files = {name: z.read(name) for name in z.namelist()}
    xml = files["modelDescription.xml"].decode()
    files["modelDescription.xml"] = xml.replace(
        'causality="input" variability="continuous"',
        'causality="parameter" variability="fixed" initial="exact"').encode()
    path = tmp_path / "closed.fmu"
    with zipfile.ZipFile(path, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    p = get_problem(f"fmu:{path}")
    assert p.inputs == ("none",) and p.r == 1
    for name in OPERATORS:
        np.testing.assert_allclose(J(p, name), J(vanderpol_unforced(), name), rtol=1e-9, atol=0)
    with pytest.raises(PluginError, match="no real inputs for csv="):
        get_problem(f"fmu:{path}:csv={tmp_path / 'any.csv'}")


def test_evaluate_on_the_command_line(fmus):
    r = in_process("evaluate", "--problem", f"fmu:{fmus['vanderpol']}", "--operators",
                   ",".join(OPERATORS), "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["results"]
    got = {row["operator"]: [row["J"]["y"], row["J"]["v"]] for row in rows}
    for name in OPERATORS:
        np.testing.assert_allclose(got[name], J(vanderpol_unforced(), name), rtol=1e-9, atol=0)


def archive(path: Path, description: str) -> Path:
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("modelDescription.xml", description)
    return path


CO_SIMULATION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="cs" guid="{0}">
  <CoSimulation modelIdentifier="cs"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"""
NO_STATES = CO_SIMULATION.replace("CoSimulation", "ModelExchange")
FMI3 = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="m3" instantiationToken="{0}">
  <ModelExchange modelIdentifier="m3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"""


@pytest.fixture(scope="module")
def bad(fmus, tmp_path_factory):
    """name -> (problem spec, what its one line must say)."""
    d = tmp_path_factory.mktemp("bad")
    (d / "text.fmu").write_text("not a zip archive\n")
    force_csv(d / "wrong.csv", 0.05, 200, columns=("t", "G"))
    return {
        "missing file": (f"fmu:{d / 'absent.fmu'}", "no such file"),
        "not an FMU": (f"fmu:{d / 'text.fmu'}", "is not an FMU"),
        "co-simulation only": (f"fmu:{archive(d / 'cs.fmu', CO_SIMULATION)}",
                               "co-simulation FMU only"),
        "FMI 3.0": (f"fmu:{archive(d / 'm3.fmu', FMI3)}", "FMI 3.0 FMU; only FMI 2.0"),
        "no continuous states": (f"fmu:{archive(d / 'none.fmu', NO_STATES)}",
                                 "no continuous states"),
        "CSV missing an input": (f"fmu:{fmus['msd']}:csv={d / 'wrong.csv'}@0.05",
                                 "no column for the FMU's input 'F'"),
        "no stepSize": (f"fmu:{fmus['msd']}", "no DefaultExperiment stepSize"),
        "unknown option": (f"fmu:{fmus['vanderpol']}:input=x", "unknown option 'input=x'"),
        "a period off the horizon": (f"fmu:{fmus['vanderpol']}@0.7",
                                     "T = 0.7 does not divide the horizon 15"),
        "a negative horizon": (f"fmu:{fmus['vanderpol']}:horizon=-2",
                               "the horizon must be positive, got -2 s"),
    }


@pytest.mark.parametrize("case", ["missing file", "not an FMU", "co-simulation only", "FMI 3.0",
                                  "no continuous states", "CSV missing an input", "no stepSize",
                                  "unknown option", "a period off the horizon",
                                  "a negative horizon"])
@pytest.mark.parametrize("command", ["evaluate", "simulate"])
def test_bad_input_is_one_line_and_status_2(bad, case, command):
    spec, says = bad[case]
    operator = [] if command == "evaluate" else ["--operator", "ab2"]  # simulate needs one
    r = in_process(command, "--problem", spec, *operator)
    assert r.returncode == 2
    lines = said(r.stderr)
    assert len(lines) == 1 and says in lines[0] and "Traceback" not in r.stderr, r.stderr


def test_bad_input_in_a_process_of_its_own(bad):
    spec, says = bad["co-simulation only"]
    r = in_a_process("optimize", "--problem", spec, "--optimizer", "nelder-mead")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and says in r.stderr, r.stderr
    assert os.path.exists(spec[len("fmu:"):])
