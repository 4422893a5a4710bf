"""Problems from FMI 2.0 model-exchange FMUs: ``--problem fmu:PATH.fmu[:OPTIONS][@T]``.

:mod:`.description` reads and checks the FMU's model description, :mod:`.instance` loads
its binary and evaluates its derivatives through the FMI C functions, :mod:`.held` reads an
input history from a CSV, and :mod:`.problem` builds the :class:`~arso_bench.problem.Problem`.
The documentation's page docs/fmu.md says how to use it and what it cannot do.
"""
from .problem import fmu_problem

__all__ = ["fmu_problem"]
