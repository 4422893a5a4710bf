"""An FMU's derivatives as an rhs that numba compiles: the FMI C functions through ctypes.

The rhs of an FMU is its C code: ``fmi2SetContinuousStates``, ``fmi2SetReal`` on the inputs
and ``fmi2GetDerivatives``. numba calls a ctypes function whose arguments are pointers and
sizes in nopython mode (numba documentation, "Interfacing with C code: ctypes"), so the rhs
below is one function that runs in plain Python on floats (the RK4 reference, the checks)
and compiled inside the engine's kernels, with the same C code in both: every J, the
reference and ``simulate`` see one model. It cannot be traced on CasADi symbols nor run on
numpy arrays of shape (B,): the load-time check (:mod:`arso_bench.engine.validate`) finds so,
warns in one line, and gradient methods and the linearisation are refused.

An FMI instance holds the states and inputs last set in it, and the batched kernel runs
candidates on numba's threads (ctypes releases the GIL too), so one call's three FMI
functions run under a mutex, ``pthread_mutex_lock`` of the C library called as the FMI
functions are (ours). One instance per thread, picked by ``numba.get_thread_id``, was the
other way, but that call loads numba's threading layer (GNU OpenMP), after which the
sweep's forkserver cannot fork its workers (:mod:`arso_bench.harness.warm`); and an FMU may
declare that it can be instantiated only once per process. So the FMU's own calls are
serial, while the rest of each candidate's run is parallel; on a platform without POSIX
threads (Windows) the FMU is refused.

The instance is set up at the DefaultExperiment's start time, initialised, taken through
its event iteration (``fmi2NewDiscreteStates`` until it asks for no more) and put into
continuous-time mode, where it stays: the rhs never sets the time, handles no events and
never calls ``fmi2CompletedIntegratorStep`` (ours; the problem contract's rhs(x, u) has no
time, see :mod:`arso_bench.problem`). A call whose FMI status is an error returns NaN
derivatives, which abort the trial (J = +inf). The FMU's log messages go to stderr, one
line each (fmpy's default logger prints them on stdout, where they would corrupt a
command's ``--json``).

References
----------
Modelica Association, FMI 2.0.4 (2022), sections 3.1 (the model-exchange state machine) and
3.2.2 (``fmi2SetContinuousStates``, ``fmi2GetDerivatives``).
fmpy 0.3 source: ``fmpy.fmi2.FMU2Model`` (loading the library, ``instantiate``).
"""
from __future__ import annotations

import atexit
import ctypes
import os
import shutil
import sys
import tempfile

import numpy as np
from numba.extending import overload

from ..problem import ProblemError
from .description import Description

FMI2_WARNING = 1  # fmi2Status: fmi2OK = 0, fmi2Warning = 1, then the errors
ADVICE = ("tune it with a derivative-free method (nelder-mead, arso, ...), or write the model "
          "as a Python problem for gradients and the linearisation (docs/fmu.md)")
LEVELS = ("ok", "warning", "discard", "error", "fatal", "pending")  # fmi2Status, in order
# Room for a pthread_mutex_t: 40 bytes on Linux x86-64, 64 on macOS (ours, with margin).
MUTEX_BYTES = 128
# How the rhs is written for n states and r inputs: a tuple of n derivatives with constant
# indices, since numba builds only tuples of a length fixed when it compiles.
_SOURCE = """
def rhs(x, u):
    xs, us = floats(x, {n}), floats(u, {r})
    out = np.empty({n})
    lock(mutex)
    status = set_states(component, xs.ctypes.data, {n})
    if {r} > 0:
        status = max(status, set_real(component, references.ctypes.data, {r}, us.ctypes.data))
    status = max(status, get_derivatives(component, out.ctypes.data, {n}))
    unlock(mutex)
    if status > FMI2_WARNING:
        out[:] = np.nan
    return ({result},)
"""


class Instance:
    """The FMU's binary, loaded once, and one initialised FMI instance.

    Parameters
    ----------
    description : Description
        The checked model description.

    Attributes
    ----------
    rhs : callable
        ``rhs(x, u) -> tuple`` of n derivatives, for the n states and the FMU's real inputs.
    x0 : tuple of float
        The continuous states after initialisation (``fmi2GetContinuousStates``): the start
        values, as the FMU computes them.
    """

    def __init__(self, description: Description):
        from fmpy import extract
        from fmpy.fmi2 import FMU2Model

        d = description
        if os.name != "posix":
            raise ProblemError(f"{d.path.name}: FMUs are loaded on POSIX systems only (the "
                               "rhs serialises its FMI calls with a POSIX mutex)")
        self._directory = tempfile.mkdtemp(prefix="arso-fmu-")
        atexit.register(shutil.rmtree, self._directory, ignore_errors=True)
        extract(str(d.path), self._directory)
        # Kept: the instance's callbacks and library must outlive it.
        self._callbacks = _callbacks()
        self._fmu = FMU2Model(guid=d.model.guid, unzipDirectory=self._directory,
                              modelIdentifier=d.identifier, instanceName=d.path.name)
        try:
            _initialise(self._fmu, d, self._callbacks)
        except Exception as exc:
            raise ProblemError(f"{d.path.name} failed to initialise: "
                               f"{_first_line(exc)}") from None
        n = len(d.states)
        x = (ctypes.c_double * n)()
        self._fmu.getContinuousStates(x, n)
        self.x0 = tuple(float(v) for v in x)
        self.rhs = _rhs(self._fmu, n, [v.reference for v in d.inputs])


def _callbacks():
    """fmpy's default callbacks with a logger that writes to stderr.

    fmpy's proxy, which formats the message, keeps one Python logger per process (the last
    one given): so the line names the instance, which is named after its file, not a label
    of the logger's own.
    """
    from fmpy.fmi2 import defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
    from fmpy.logging import addLoggerProxy

    def log(environment, instance, status, category, message):
        level = LEVELS[status] if 0 <= status < len(LEVELS) else str(status)
        print(f"arso-bench: {instance.decode('utf-8', 'replace')}: {level}: "
              f"{message.decode('utf-8', 'replace')}", file=sys.stderr)

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    # The proxy formats the message's variadic arguments, which ctypes cannot pass.
    addLoggerProxy(ctypes.byref(callbacks))
    return callbacks


def _initialise(fmu, d: Description, callbacks) -> None:
    fmu.instantiate(callbacks=callbacks)
    fmu.setupExperiment(startTime=d.start_time)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    while True:
        new_discrete_states, _, _, _, _, _ = fmu.newDiscreteStates()
        if not new_discrete_states:
            break
    fmu.enterContinuousTimeMode()


def floats(values, n: int) -> np.ndarray:
    """The first n of ``values`` as a float array; a TypeError for anything but numbers.

    In Python a CasADi symbol or a numpy array in ``values`` would become NaN or raise a
    message about neither, so the load-time check would report a wrong derivative rather
    than the reason; compiled, the kernels pass arrays of floats and this is a plain copy.
    """
    out = np.empty(n)
    for i in range(n):
        v = values[i]
        if not isinstance(v, (float, int, np.floating, np.integer)):
            raise TypeError(f"an FMU's rhs is its compiled C code and takes numbers, not "
                            f"{type(v).__name__}")
        out[i] = v
    return out


@overload(floats)
def _floats_compiled(values, n):
    def copy(values, n):
        out = np.empty(n)
        for i in range(n):
            out[i] = values[i]
        return out
    return copy


def _rhs(fmu, n: int, references: list[int]):
    pointer, size = ctypes.c_void_p, ctypes.c_size_t

    def function(library, name, *argtypes):
        # library[name] makes a new function object, leaving fmpy's own (and its argtypes)
        # alone.
        f = library[name]
        f.argtypes, f.restype = list(argtypes), ctypes.c_int
        return f

    libc = ctypes.CDLL(None)  # the process's own symbols, the C library's among them
    mutex = ctypes.create_string_buffer(MUTEX_BYTES)
    if function(libc, "pthread_mutex_init", pointer, pointer)(mutex, None) != 0:
        raise ProblemError("cannot make the mutex that serialises the FMU's calls")
    namespace = dict(
        np=np, floats=floats, FMI2_WARNING=FMI2_WARNING,
        component=ctypes.cast(fmu.component, ctypes.c_void_p).value,
        mutex=ctypes.addressof(mutex),
        lock=function(libc, "pthread_mutex_lock", pointer),
        unlock=function(libc, "pthread_mutex_unlock", pointer),
        references=np.array(references, dtype=np.uint32),
        set_states=function(fmu.dll, "fmi2SetContinuousStates", pointer, pointer, size),
        set_real=function(fmu.dll, "fmi2SetReal", pointer, pointer, size, pointer),
        get_derivatives=function(fmu.dll, "fmi2GetDerivatives", pointer, pointer, size),
        # Held so that the instance and the mutex live as long as the rhs that points at
        # them (the instance holds its callbacks).
        _held=(fmu, mutex), __name__=__name__)
    r = len(references)
    source = _SOURCE.format(
        n=n, r=r, result=", ".join(f"out[{i}]" for i in range(n)))
    exec(compile(source, "<fmu rhs>", "exec"), namespace)
    rhs = namespace["rhs"]
    rhs.advice = ADVICE  # the load-time check's advice, in place of rewriting the rhs
    return rhs


def _first_line(exc: Exception) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__
