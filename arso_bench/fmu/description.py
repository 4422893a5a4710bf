"""What an FMU declares: its continuous states, real inputs and default experiment.

Read with fmpy (``fmpy.read_model_description``), after checks that each refuse an unusable
file in one line naming why: a missing file, a file that is not a ZIP archive holding a
``modelDescription.xml``, an FMI version other than 2.0, an FMU without model exchange
(co-simulation only), one with no continuous states, and one without a binary for this
platform.

References
----------
Modelica Association, *Functional Mock-up Interface for Model Exchange and Co-Simulation*,
version 2.0.4 (2022): section 2.2 (the model description, ``DefaultExperiment``,
``ModelStructure/Derivatives``, ``ScalarVariable`` with ``start``, ``min``, ``max`` and
``nominal``) and section 3 (model exchange).
fmpy 0.3 documentation and source: ``fmpy.read_model_description``, ``fmpy.platform``.
"""
from __future__ import annotations

import math
import zipfile
from dataclasses import dataclass
from pathlib import Path

from ..problem import ProblemError


@dataclass(frozen=True)
class Variable:
    """One real variable of the FMU, as the problem uses it.

    Attributes
    ----------
    name, unit : str
        From the model description (the unit of its declared type if it names none).
    reference : int
        Its value reference, the index the FMI functions take.
    start : float
        Its start value (0.0 where none is given).
    bound : (float, float)
        Its ``min`` and ``max`` (infinite where not given): a state's abort bounds.
    nominal : float
        Its nominal value (1.0 where none is given), its order of magnitude.
    """

    name: str
    unit: str
    reference: int
    start: float
    bound: tuple[float, float]
    nominal: float


@dataclass(frozen=True)
class Description:
    """The parts of an FMU's model description that make a problem.

    Attributes
    ----------
    path : Path
        The FMU, resolved.
    model : object
        fmpy's ``ModelDescription``.
    states : tuple of Variable
        The continuous states, in the order of ``ModelStructure/Derivatives`` (the order of
        the FMI state vector).
    inputs : tuple of Variable
        The real variables of causality "input", in the order of the model variables.
    start_time, stop_time, step_size : float or None
        The ``DefaultExperiment`` (start 0.0 if not given).
    """

    path: Path
    model: object
    states: tuple[Variable, ...]
    inputs: tuple[Variable, ...]
    start_time: float
    stop_time: float | None
    step_size: float | None

    @property
    def identifier(self) -> str:
        return self.model.modelExchange.modelIdentifier


def describe(path: str) -> Description:
    """The model description of the FMU at ``path``, checked; a ProblemError naming what is
    wrong otherwise."""
    file = Path(path).expanduser()
    if not file.is_file():
        raise ProblemError(f"no such file: {path}")
    if not zipfile.is_zipfile(file):
        raise ProblemError(f"{path} is not an FMU (not a ZIP archive)")
    with zipfile.ZipFile(file) as archive:
        names = set(archive.namelist())
    if "modelDescription.xml" not in names:
        raise ProblemError(f"{path} is not an FMU (no modelDescription.xml in it)")
    try:
        import fmpy
    except ImportError:
        raise ProblemError("reading an FMU needs fmpy: pip install 'arso-bench[fmu]'") \
            from None
    try:
        model = fmpy.read_model_description(str(file))
    except Exception as exc:
        raise ProblemError(f"{path}: its modelDescription.xml cannot be read "
                           f"({_first_line(exc)})") from None
    if model.fmiVersion != "2.0":
        raise ProblemError(f"{path} is an FMI {model.fmiVersion} FMU; only FMI 2.0 model "
                           "exchange is supported")
    if model.modelExchange is None:
        raise ProblemError(f"{path} is a co-simulation FMU only; a problem needs its "
                           "model exchange interface (the derivatives, integrated here)")
    if not model.derivatives:
        raise ProblemError(f"{path} has no continuous states; there is nothing for an "
                           "integration operator to integrate")
    binary = (f"binaries/{fmpy.platform}/{model.modelExchange.modelIdentifier}"
              f"{fmpy.sharedLibraryExtension}")
    if binary not in names:
        raise ProblemError(f"{path} has no binary for this platform ({binary})")
    states = tuple(_variable(d.variable.derivative) for d in model.derivatives)
    inputs = tuple(_variable(v) for v in model.modelVariables
                   if v.causality == "input" and v.type == "Real")
    experiment = model.defaultExperiment
    return Description(file.resolve(), model, states, inputs,
                       _number(experiment, "startTime") or 0.0,
                       _number(experiment, "stopTime"), _number(experiment, "stepSize"))


def _variable(v) -> Variable:
    declared = v.declaredType

    def attribute(name, default):
        own = getattr(v, name, None)
        if own is None and declared is not None:
            own = getattr(declared, name, None)
        return default if own is None else own

    return Variable(v.name, attribute("unit", "") or "", int(v.valueReference),
                    float(attribute("start", 0.0)),
                    (float(attribute("min", -math.inf)), float(attribute("max", math.inf))),
                    float(attribute("nominal", 1.0)))


def _number(experiment, name: str) -> float | None:
    value = getattr(experiment, name, None) if experiment is not None else None
    return None if value is None else float(value)


def _first_line(exc: Exception) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__
