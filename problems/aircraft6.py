"""Sixth-order vertical-plane aircraft, the paper's Eq. (10) as printed (Tables 1a, 1b).

    x'     = v cos(gamma)
    h'     = v sin(gamma)
    v'     = -g sin(gamma) - (d/m) v^2 + (T/m) cos(alpha)
    gamma' = (1/v) [-g cos(gamma) + (l/m) v^2 + (T/m) sin(alpha)]
    alpha' = omega
    omega' = 1.311 u - 0.806 omega - 1.311 alpha

States x (range, ft), h (altitude, ft), v (ft/s), gamma, alpha (rad), omega (rad/s); one
input u (elevator, rad). T = 0.5 s, RK4 reference at 0.05 s, 30 s run.

Chosen by us: US customary units with g = 32.174 ft/s^2; x(0) = h(0) = 0 (neither enters
Eq. 10); alpha(0) = u(0) = alpha0 and omega(0) = 0, so the alpha loop starts at rest; the input
u = alpha0 + a sin(w t) (a single slow sinusoid, preferred over 1 - cos(w t) and two-sinusoid
shapes whose predictions matched less well); abort bounds |x|, |h| <= 1e6 ft,
100 <= v <= 5000 ft/s, |gamma| <= 1.5, |alpha| <= 1 rad, |omega| <= 10 rad/s; "input2"
(1.2 a, 0.85 w) and "input3" (0.8 a, 1.1 w), the paper's further inputs "of the same general
type" (their forward-difference J lie within a factor 3 of input1's).

Calibrated by ``scripts/aircraft6_calibration.py`` (log-space least squares within plausible
ranges, its docstring says which, and its weights, are ours): a = 0.0663505 rad,
w = 0.941505 rad/s, v0 = 1039.0 ft/s, T/m = 2.90708 ft/s^2, d/m = D0 / v0^2 and
l/m = L0 / v0^2 with D0 = 2.68605 and L0 = 31.4604 ft/s^2, gamma0 = -0.00992653 rad,
alpha0 = 0.195272 rad. The start is not trimmed: v' = 0.49 ft/s^2 and gamma' = -1.4e-4 rad/s
at t = 0. Targets, Table 1b's forward-difference column (J1..J6) and Table 1a's ARSO-1 J1;
residuals log(ours/paper):

    J1 -0.021, J2 -0.008, J3 +0.019, J4 +0.018, J5 +0.0045, J6 -0.0046; ARSO-1 J1 +0.023.

Those seven numbers are fitted, not reproduced. The script's output
(``results/aircraft6_calibration.txt``) predicts every other number of Tables 1a and 1b;
``results/REPRODUCTION.md`` judges each prediction.

References
----------
.. [1] G. O. Beale and G. Cook, "Optimal Digital Simulation of Aircraft via Random Search
   Techniques", J. Aircraft 15(4), 1978, Eq. (10), Tables 1a and 1b.
"""
from __future__ import annotations

import numpy as np

from arso_bench.problem import Problem, State

from .paper_tables import AIRCRAFT6

g = 32.174
a, w = 0.0663505, 0.941505
v0, thrust, D0, L0 = 1039.0, 2.90708, 2.68605, 31.4604
gamma0, alpha0 = -0.00992653, 0.195272
drag, lift = D0 / v0**2, L0 / v0**2

STATES = (
    State("x", "ft", 1e6),
    State("h", "ft", 1e6),
    State("v", "ft/s", (100.0, 5000.0)),
    State("gamma", "rad", 1.5),
    State("alpha", "rad", 1.0),
    State("omega", "rad/s", 10.0),
)

# Elevator deviation from trim, A sin(W t): (A rad, W rad/s).
INPUTS = {
    "input1": (a, w),
    "input2": (1.2 * a, 0.85 * w),
    "input3": (0.8 * a, 1.1 * w),
}


def rhs(x, u):
    v, gamma, alpha, omega = x[2], x[3], x[4], x[5]
    return (v * np.cos(gamma),
            v * np.sin(gamma),
            -g * np.sin(gamma) - drag * v * v + thrust * np.cos(alpha),
            (-g * np.cos(gamma) + lift * v * v + thrust * np.sin(alpha)) / v,
            omega,
            1.311 * u[0] - 0.806 * omega - 1.311 * alpha)


def aircraft6(input: str = "input1") -> Problem:
    """The sixth-order problem under one of the inputs "input1", "input2", "input3".

    Parameters
    ----------
    input : str
        Elevator history: "input1" (the calibrated one), "input2" and "input3" (the paper's
        two further inputs "of the same general type").

    Returns
    -------
    Problem
        Starting at v0, gamma0, alpha0 = u(0), omega = 0; the input u is the elevator in
        radians, trim setting alpha0 included.
    """
    if input not in INPUTS:
        raise ValueError(f"aircraft6: unknown input {input!r}; valid: {', '.join(INPUTS)}")
    amplitude, frequency = INPUTS[input]

    def control(t):
        return (alpha0 + amplitude * np.sin(frequency * t),)

    return Problem(
        name="aircraft6", states=STATES, rhs=rhs, control=control,
        x0=(0.0, 0.0, v0, gamma0, alpha0, 0.0), T=0.5, horizon=30.0, ref_substeps=10,
        inputs=("u",),
        summary="Sixth-order vertical-plane aircraft, Eq. (10), elevator input",
        citation="Beale & Cook, J. Aircraft 15(4), 1978, Eq. (10), Tables 1a-1b",
        variant=input, published=AIRCRAFT6 if input == "input1" else ())
