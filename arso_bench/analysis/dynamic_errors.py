"""Dynamic errors: characteristic-root and transfer-function errors of an integration method.

The standard way real-time integration methods are judged (Howe): apply the method to the
test equation x' = mu x + u with q = mu T.

- Characteristic root. Without input the method is a linear recurrence; its principal root
  z1 (the one nearest exp(q)) defines the equivalent root lambda* = ln(z1) / T. The
  fractional root error is e = (lambda* - mu) / mu = ln(z1) / q - 1; asymptotically
  e ~ c q^k, with k the order on the test equation and c its coefficient. Along the
  imaginary axis (q = i w T, an undamped mode) it splits into the fractional frequency error
  e_w = Im(ln z1) / (w T) - 1 and the equivalent damping ratio zeta* = -Re(ln z1) / |ln z1|.
- Transfer function. With u(t) = exp(i w t), the discrete steady state is x(k) = H* exp(i w k T);
  against the continuous H(i w) = 1 / (i w - mu), the gain error is |H*/H| - 1 and the phase
  error arg(H*/H), functions of w T.

A method is read as a linear map, so one implementation serves the simulation and this
analysis: a lambda-operator, or any :class:`~arso_bench.engine.realtime.RealTimeMethod`, is
the step x(k+1) = step(f, x(k), F, T, U) with F the derivative history and U the inputs at
the step's offsets. For the root, the history x(k-j) = z^-j gives the characteristic
polynomial z^m - sum_j d_j z^(m-1-j), d_j the step's response to x(k-j) = 1 alone; for the
transfer function, x(k-j) = X z^-j, u(t) = exp(i w t) and z = exp(i w T) give X z = a0 + a1 X.

Closed forms (derived in tests/test_dynamic_errors.py): AB-k has e = -gamma_k q^k + O(q^(k+1))
with gamma_k the Adams-Bashforth error constants 1/2, 5/12, 3/8, 251/720, ... (Hairer,
Norsett and Wanner, Table III.1.1); a one-step method of order p whose stability function is
the Taylor polynomial of exp has e = -q^p / (p+1)! + O(q^(p+1)); Euler as an integrator
(mu = 0) has H*/H = (w T / 2) / sin(w T / 2) exp(-i w T / 2): a phase lag of half a sample.

Ours: (k, c) are not fitted to curves but read from the Taylor series of e(q), whose
coefficients come from Cauchy's integral formula on the circle |q| = RADIUS (e is analytic
there: the principal root is simple); k is the first coefficient above rounding. An operator
that is not consistent (sum(lambdas) != 1) has k = 0 and c = sum(lambdas) - 1: its root
error does not vanish as T -> 0.

References
----------
Howe, R. M., "Transfer function and characteristic root errors for fixed-step integration
algorithms", Trans. SCS 2(4) (1985); "Dynamics of Real-Time Digital Simulation", Applied
Dynamics International (1995).
Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, sec. III.1-III.2.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.realtime import METHODS, RK4_HELD, RealTimeMethod
from ..operators import get_operator

# Cauchy's formula for e's Taylor coefficients: CIRCLE points on |q| = RADIUS, TERMS kept;
# a term counts when |a_j| RADIUS^j exceeds NOISE (rounding in e is ~1e-15 there).
RADIUS, CIRCLE, TERMS, NOISE = 0.1, 64, 10, 1e-12


def lambda_method(lambdas, name: str = "") -> RealTimeMethod:
    """The lambda-operator x(k+1) = x(k) + T sum_j lambdas_j xdot(k-j) as a step."""
    lam = tuple(float(v) for v in lambdas)

    def step(f, x, F, T, U):
        return x + T * sum(l_j * F_j for l_j, F_j in zip(lam, F))
    return RealTimeMethod(name or ",".join(f"{v:g}" for v in lam), 1, len(lam), (), step)


def method(name: str) -> RealTimeMethod:
    """A named operator as a step: lambda-operators, ``rk4`` (input held) and the real-time
    methods; a ValueError for one this analysis cannot read (``milne-reynolds``)."""
    if name in METHODS:
        return METHODS[name]
    if name == "rk4":
        return RK4_HELD
    op = get_operator(name)
    if op.lambdas is None:
        raise ValueError(f"dynamic errors of {name!r} are not available: it is neither a "
                         "lambda-operator nor a real-time method; pick another operator")
    return lambda_method(op.lambdas, name)


def _response(m: RealTimeMethod, q: complex, x, F, U) -> complex:
    """One step of x' = mu x + u at T = 1 (so mu = q) from scalar history and inputs."""
    def f(x, u):
        return q * x + u
    return complex(np.asarray(m.step(f, np.complex128(x), [np.complex128(v) for v in F], 1.0,
                                     [np.complex128(u) for u in U])).reshape(()))


def characteristic_polynomial(m: RealTimeMethod, q: complex) -> np.ndarray:
    """Coefficients, highest power first, of the method's characteristic polynomial at q."""
    zeros_u = [0.0] * len(m.offsets)
    d = [_response(m, q, float(j == 0), [q * (i == j) for i in range(m.memory)], zeros_u)
         for j in range(m.memory)]
    return np.array([1.0] + [-v for v in d], dtype=complex)


def principal_root(m: RealTimeMethod, q: complex) -> complex:
    """The root of the characteristic polynomial nearest exp(q)."""
    r = np.roots(characteristic_polynomial(m, q))
    return complex(r[np.argmin(np.abs(r - np.exp(q)))])


def root_error(m: RealTimeMethod, q) -> np.ndarray:
    """e = ln(z1)/q - 1 at each q (complex)."""
    q = np.atleast_1d(np.asarray(q, dtype=complex))
    return np.array([np.log(principal_root(m, v)) / v - 1 for v in q])


def frequency_damping(m: RealTimeMethod, wT) -> tuple[np.ndarray, np.ndarray]:
    """(e_w, zeta*) along the imaginary axis, q = i wT."""
    wT = np.atleast_1d(np.asarray(wT, dtype=float))
    L = np.array([np.log(principal_root(m, 1j * v)) for v in wT])
    return L.imag / wT - 1, -L.real / np.abs(L)


def transfer_ratio(m: RealTimeMethod, muT: float, wT) -> np.ndarray:
    """H*/H of x' = mu x + u at each wT (complex): gain |.| and phase arg(.)."""
    out = []
    for w in np.atleast_1d(np.asarray(wT, dtype=float)):
        z = np.exp(1j * w)
        U = [np.exp(1j * w * c) for c in m.offsets]
        # The input's part of the past derivatives: u(k-j) = z^-j; the state's: mu X z^-j.
        a0 = _response(m, muT, 0.0, [z ** -j for j in range(m.memory)], U)
        a1 = _response(m, muT, 1.0, [muT * z ** -j for j in range(m.memory)],
                       [0.0] * len(m.offsets))
        X = a0 / (z - a1)
        out.append(X * (1j * w - muT))  # T = 1: H*(w) / H(w), H = 1/(i w - mu)
    return np.array(out)


def taylor(m: RealTimeMethod, n: int = TERMS, r: float = RADIUS) -> np.ndarray:
    """a_0..a_(n-1) of e(q) = sum_j a_j q^j, by Cauchy's formula on |q| = r (an FFT)."""
    q = r * np.exp(2j * np.pi * np.arange(CIRCLE) / CIRCLE)
    a = np.fft.fft(root_error(m, q)) / CIRCLE
    a = a[:n] / r ** np.arange(n)
    # Real methods have real coefficients; what is left in the imaginary part is rounding.
    return a.real


@dataclass(frozen=True)
class Asymptote:
    """error ~ c x^k as x -> 0."""

    k: int
    c: float


def leading(a, parity: int | None = None, r: float = RADIUS) -> Asymptote:
    """The first term of ``a`` (with j of the given parity, if any) above rounding."""
    for j, v in enumerate(a):
        if (parity is None or j % 2 == parity) and abs(v) * r ** j > NOISE:
            return Asymptote(j, float(v))
    return Asymptote(len(a), 0.0)


def asymptotes(m: RealTimeMethod) -> dict[str, Asymptote]:
    """``root``: e ~ c q^k; ``frequency``: e_w ~ c (wT)^k; ``damping``: zeta* ~ c (wT)^k.

    With e(i w) = sum_j a_j (i w)^j, e_w = Re e(i w) takes the even j with sign (-1)^(j/2),
    and zeta* = Im e(i w) + O(e^2) the odd j with sign (-1)^((j-1)/2).
    """
    a = taylor(m)
    even, odd = leading(a, 0), leading(a, 1)
    return {"root": leading(a),
            "frequency": Asymptote(even.k, even.c * (-1) ** (even.k // 2)),
            "damping": Asymptote(odd.k, odd.c * (-1) ** ((odd.k - 1) // 2))}


def summary(m: RealTimeMethod, muT: float = -0.2, wT: float = 0.2) -> dict:
    """The numbers of one method: its asymptotes, e at q = -wT, e_w and zeta* at q = i wT,
    and the transfer-function gain and phase errors at wT for x' = mu x + u."""
    a = asymptotes(m)
    e_w, zeta = frequency_damping(m, [wT])
    ratio = transfer_ratio(m, muT, [wT])[0]
    return {"method": m.name, "evals": m.evals,
            **{f"{name}_{what}": getattr(v, what) for name, v in a.items() for what in "kc"},
            "e_real": float(root_error(m, [-wT])[0].real), "e_w": float(e_w[0]),
            "zeta": float(zeta[0]), "gain_error": float(abs(ratio) - 1),
            "phase_error": float(np.angle(ratio))}


def problem_modes(problem) -> np.ndarray:
    """q = mu T of the problem's Jacobian at its first sample, one per mode (of a complex
    pair, the one with Im > 0), fastest first. Modes with mu = 0 (pure integrators, such as
    range) are left out: there z = 1 is every method's exact root and e is undefined."""
    from ..linear.linearisation import eigenvalues  # CasADi: only for this table

    q = eigenvalues(problem)[0] * problem.T
    q = q[(np.abs(q) > 1e-12) & (q.imag >= 0)]
    return q[np.argsort(-np.abs(q))]


def mode_errors(m: RealTimeMethod, q) -> np.ndarray:
    """|e| at each q (the fractional error of the equivalent root of each mode)."""
    return np.abs(root_error(m, q))
