"""The rhs as C: traced on CasADi symbols and written by CasADi's code generator.

References
----------
Andersson, Gillis, Horn, Rawlings, Diehl, "CasADi: a software framework for nonlinear
optimization and optimal control", Math. Prog. Comp. 11 (2019), sec. 5 (code generation).
"""
from __future__ import annotations

import os
from pathlib import Path

from ..problem import Problem


def generate_rhs(problem: Problem, out: Path) -> dict[str, int]:
    """Write ``arso_rhs.c`` and ``arso_rhs.h`` into ``out``: ``arso_rhs(x, u) -> xdot``.

    The caller has checked that the rhs traces (:func:`arso_bench.engine.validate.validate`).
    Returns the work-array sizes the generated function needs (sz_arg, sz_res, sz_iw, sz_w).
    """
    import casadi as ca

    from ..engine.symbolic import rhs_expression

    x, u = ca.SX.sym("x", problem.n), ca.SX.sym("u", problem.r)
    xdot = rhs_expression(problem, x, u)
    f = ca.Function("arso_rhs", [x, u], [xdot], ["x", "u"], ["xdot"])
    cg = ca.CodeGenerator("arso_rhs.c", {"with_header": True, "casadi_real": "double",
                                         "casadi_int": "long long int"})
    cg.add(f)
    cg.generate(str(out) + os.sep)
    return {"sz_arg": f.sz_arg(), "sz_res": f.sz_res(), "sz_iw": f.sz_iw(), "sz_w": f.sz_w()}
