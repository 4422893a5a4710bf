"""Calibrate the constants of aircraft6 that the paper does not print, and predict the rest.

Run ``python scripts/aircraft6_calibration.py``: it fits, then prints the fit, its residuals,
the predictions beside the paper's Tables 1a and 1b, the per-state optima of J over
(lambda_0, lambda_1) and the share of steps from the consistency line that improve every J_i,
and writes them to ``results/aircraft6_calibration.txt``. The fit starts from the constants
``arso_bench.problems.aircraft6`` holds and from one other guess (about a minute in all);
``--quick`` skips it and reports at those constants.

Unknowns z: the input u = alpha0 + a sin(w t), its amplitude a and frequency w, then v0, T/m,
the drag and lift accelerations at v0 (D0 = (d/m) v0^2, L0 = (l/m) v0^2), the initial
flight-path angle gamma0 and the trim elevator alpha0 (= alpha(0), with omega(0) = 0, so that
the alpha loop starts at rest).

Targets, matched in log space, weight 30: Table 1b's forward-difference column (J1..J6) and
Table 1a's ARSO-1 J1 = 126 at lambda_0 = 1.00722. The fit leaves freedom, so every other
number of Tables 1a and 1b with fully usable lambdas enters with weight 1 (a preference among
the fits of the targets, not a target), and so does the text's "the error [J1] reaches its
minimum value, 3.9, for a parameter value of unity" (N = 1), weight 3. Left out of the
preference: J1 of ARSO-2 and ARSO-4, whose printed lambdas are truncated (J1 grows by about
1.7e4 ft per unit of sum(lambda) - 1, so their missing digits decide J1). Weights, ranges and
the reading of ARSO-4's lambdas are ours.

Table 1a prints ARSO-4's lambda_2 as "...46801e-3": only a leading 1 keeps lambda_1 = -0.502...
with sum(lambda) = 1 (0 or 2 give -0.5018 or -0.5038); lambda_1 then follows from the sum:
lambda = (1.49938, -0.50283734, 1.46801e-3, 1.98933e-3).

Plausible ranges: v0 in [600, 2000] ft/s, T/m in [0.2, 32] ft/s^2, D0 in [0, 32] and L0 in
[16, 64] ft/s^2, |gamma0| <= 0.1 rad, alpha0 in [-0.1, 0.35] rad, elevator deviation at most
0.35 rad.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares, minimize

from arso_bench import Problem, performance_index
from arso_bench.engine.steppers import milne_reynolds
from arso_bench.problems import aircraft6 as a6
from arso_bench.problems.paper_tables import AIRCRAFT6
from outfile import RESULTS, command_line, tee

# Tables 1a and 1b by column label, each entry naming its table and column (paper_tables.py).
PAPER = {p.label: p for p in AIRCRAFT6}
ARSO4 = (1.49938, -0.50283734, 1.46801e-3, 1.98933e-3)  # our reading, see the docstring
# The columns given by name, or printed truncated, as lambdas.
LAMBDAS = {"forward difference": (1.0,), "delayed Tustin": (0.5, 0.5), "ARSO-4": ARSO4}
COLUMNS = ("forward difference", "ARSO-1", "ARSO-2", "ARSO-3", "ARSO-4", "delayed Tustin")
TARGETS = {"forward difference": range(6), "ARSO-1": (0,)}
PREFERENCES = {"ARSO-1": range(1, 6), "ARSO-2": range(1, 6), "ARSO-3": range(6),
               "ARSO-4": range(1, 6), "delayed Tustin": range(6)}
W_TARGET, W_PREFERENCE, W_TEXT = 30.0, 1.0, 3.0

LOWER = np.array([0.005, 0.3, 600.0, 0.2, 0.0, 16.0, -0.1, -0.1])
UPPER = np.array([0.35, 2.0, 2000.0, 32.0, 32.0, 64.0, 0.1, 0.35])
PEAK = 0.35
LAMBDA0_N1 = 1.0 + np.linspace(-2e-3, 2e-3, 401)
NAMES = ("a", "w", "v0", "T/m", "D0", "L0", "gamma0", "alpha0")


def rhs_free(x, u):
    """Eq. (10) with T/m, d/m, l/m carried as constant inputs u[1..3].

    One compiled kernel then serves every candidate calibration; with the constants as
    closure floats each candidate would be compiled anew.
    """
    v, gamma, alpha, omega = x[2], x[3], x[4], x[5]
    thrust, drag, lift = u[1], u[2], u[3]
    return (v * np.cos(gamma),
            v * np.sin(gamma),
            -a6.g * np.sin(gamma) - drag * v * v + thrust * np.cos(alpha),
            (-a6.g * np.cos(gamma) + lift * v * v + thrust * np.sin(alpha)) / v,
            omega,
            1.311 * u[0] - 0.806 * omega - 1.311 * alpha)


def twin(z) -> Problem:
    """aircraft6 with the constants z = (a, w, v0, T/m, D0, L0, gamma0, alpha0)."""
    a, w, v0, thrust, D0, L0, gamma0, alpha0 = (float(c) for c in z)
    drag, lift = D0 / v0**2, L0 / v0**2

    def control(t):
        return (alpha0 + a * np.sin(w * t), thrust, drag, lift)

    return Problem("aircraft6-twin", a6.STATES, rhs_free, control,
                   (0.0, 0.0, v0, gamma0, alpha0, 0.0), inputs=("u", "T/m", "d/m", "l/m"))


def table(problem: Problem) -> dict[str, np.ndarray]:
    """J of every lambda-operator of Tables 1a and 1b, by the tables' column labels."""
    out = {}
    for label in COLUMNS:
        p = PAPER[label]
        at = problem if p.T in (None, problem.T) else problem.with_T(p.T)
        out[label] = performance_index(at, np.array(p.lambdas or LAMBDAS[label]))
    return out


def lambda0_n1(problem: Problem) -> tuple[float, float]:
    """N = 1: the lambda_0 near 1 that minimises J1, and that minimum."""
    J1 = performance_index(problem, LAMBDA0_N1[:, None])[:, 0]
    k = int(np.argmin(J1))
    return float(LAMBDA0_N1[k]), float(J1[k])


def log_errors(J: dict, rows: dict) -> np.ndarray:
    return np.concatenate([np.log(J[label][list(i)] / np.array(PAPER[label].J)[list(i)])
                           for label, i in rows.items()])


def residuals(z) -> np.ndarray:
    p = twin(z)
    J = table(p)
    text = np.log(lambda0_n1(p)[1] / J["forward difference"][0])
    peak = max(0.0, z[0] - PEAK)
    r = np.r_[W_TARGET * log_errors(J, TARGETS), W_PREFERENCE * log_errors(J, PREFERENCES),
              W_TEXT * text, W_TARGET * peak]
    # An aborted candidate is as bad as a decade off everywhere, not a crash of the fit.
    return np.where(np.isfinite(r), r, 30.0)


def fit(starts) -> np.ndarray:
    """The best least-squares fit over several starts, each clipped into the box."""
    best = None
    for z0 in starts:
        z0 = np.clip(z0, LOWER, UPPER)
        s = least_squares(residuals, z0, bounds=(LOWER, UPPER), x_scale=np.abs(z0) + 0.02,
                          diff_step=1e-4, max_nfev=300)
        if best is None or s.cost < best.cost:
            best = s
    return best.x


def per_state_optima(problem: Problem) -> np.ndarray:
    """(lambda_0, lambda_1, J_i) minimising each J_i, shape (n, 3).

    A grid over [1.25, 1.75] x [-0.75, -0.25] finds each basin, Nelder-Mead on log J_i
    polishes it.
    """
    l0, l1 = np.meshgrid(np.linspace(1.25, 1.75, 101), np.linspace(-0.75, -0.25, 101))
    grid = np.stack([l0.ravel(), l1.ravel()], axis=1)
    J = performance_index(problem, grid)
    out = []
    for i in range(problem.n):
        def f(lam, i=i):
            Ji = performance_index(problem, np.asarray(lam))[i]
            return np.log(Ji) if np.isfinite(Ji) else 50.0
        r = minimize(f, grid[np.argmin(J[:, i])], method="Nelder-Mead",
                     options=dict(xatol=1e-7, fatol=1e-10, maxiter=2000))
        out.append((r.x[0], r.x[1], np.exp(r.fun)))
    return np.array(out)


def improving_share(problem: Problem, lambda0: float, step: float = 0.01,
                    directions: int = 100_000) -> float:
    """The share of steps of length ``step`` from (lambda0, 1 - lambda0) that lower every J_i.

    It is the chance that one ARSO trial from that point of the consistency line succeeds
    under the paper's vector rule; the directions are evenly spaced in angle (ours).
    """
    start = np.array([lambda0, 1.0 - lambda0])
    angle = np.linspace(0.0, 2 * np.pi, directions, endpoint=False)
    trials = start + step * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    J0 = performance_index(problem, start)
    return float(np.mean(np.all(performance_index(problem, trials) < J0, axis=1)))


def row(values, paper) -> str:
    return "".join(f"{o:10.3g} ({q:7.3g})" for o, q in zip(values, paper))


def report(z) -> None:
    p = twin(z)
    J = table(p)
    print("fit:", ", ".join(f"{n} = {c:.6g}" for n, c in zip(NAMES, z)))
    print("target residuals log(ours/paper), forward difference J1..J6 then ARSO-1 J1:",
          " ".join(f"{r:+.4f}" for r in log_errors(J, TARGETS)))
    l0, J1 = lambda0_n1(p)
    print(f"N = 1: J1 is least, {J1:.4g}, at lambda_0 = {l0:.5f} (paper: 3.9 at 1)")
    print("ours (paper's), T = 0.5 s but delayed Tustin and Milne-Reynolds at 0.25 s:")
    print(f"{'':24s}" + "".join(f"{f'J{i + 1}':>20s}" for i in range(6)))
    for label, Jn in J.items():
        print(f"{label:24s}" + row(Jn, PAPER[label].J))
    print(f"{'Milne-Reynolds':24s}"
          + row(milne_reynolds(p.with_T(0.25)), PAPER["Milne-Reynolds"].J))
    print("delayed Tustin at T = 0.5 s:", performance_index(p, np.array([0.5, 0.5])))
    print("per-state optima (lambda_0, lambda_1):")
    for name, (a, b, Ji) in zip(p.state_names, per_state_optima(p)):
        print(f"  {name:6s} ({a:.4f}, {b:.4f})  J = {Ji:.3g}")
    for lambda0 in (1.1, 1.45):
        print(f"steps of 0.01 from ({lambda0}, {1 - lambda0:.2f}) that lower every J_i: "
              f"{100 * improving_share(p, lambda0):.3g} %")


def main() -> None:
    args = command_line(__doc__, RESULTS / "aircraft6_calibration.txt",
                        quick="report at aircraft6's constants, without fitting").parse_args()
    current = (a6.a, a6.w, a6.v0, a6.thrust, a6.D0, a6.L0, a6.gamma0, a6.alpha0)
    z = current if args.quick else fit(
        [current, (0.064, 0.947, 1035.0, 2.93, 2.65, 31.5, -0.0087, 0.171)])
    with tee(args.out):
        report(z)


if __name__ == "__main__":
    main()
