"""ARSO: its equations on a scripted objective, and the paper's ARSO-2 result on aircraft6."""
import numpy as np
import pytest

from arso_bench import (BudgetExhausted, OptionError, get_optimizer, get_problem, optimize,
                        performance_index)


class Scripted:
    """What ARSO touches of an objective, answering trial k (1 = the start) with J(k, lambda)."""

    def __init__(self, J, n=2, bounds=((-5.0, 5.0), (-5.0, 5.0)), limit=None):
        self.J, self.limit = J, limit
        self.scale = np.ones(n)
        self.bounds = np.array(bounds)
        self.trials: list[np.ndarray] = []

    def vector(self, lam):
        if self.limit is not None and len(self.trials) >= self.limit:
            raise BudgetExhausted("scripted budget spent")
        self.trials.append(np.array(lam, dtype=float))
        return np.asarray(self.J(len(self.trials), lam), dtype=float)

    def batch(self, lambdas, *, stop=None):
        """The objective's speculative batch, one trial at a time: ends at the first stop."""
        out = []
        for lam in lambdas:
            out.append(self.vector(lam))
            if stop is not None and stop(out[-1][None])[0]:
                break
        return np.array(out)


def arso_run(J, start=(1.0, 0.0), seed=0, limit=None, bounds=((-5.0, 5.0), (-5.0, 5.0)),
             **options):
    objective = Scripted(J, bounds=bounds, limit=limit)
    best = get_optimizer("arso", **options)._run(objective, np.array(start),
                                                np.random.default_rng(seed))
    return best, np.array(objective.trials)


def test_after_a_success_mean_and_spread_follow_eqs_7_to_9():
    # Trial 2 succeeds; every later one fails, so mu and sigma stay those of Eqs. (7)-(9).
    J = lambda k, lam: [1.0, 1.0] if k == 1 else [0.5, 0.5] if k == 2 else [2.0, 2.0]
    start = np.array([1.0, 0.0])
    _, trials = arso_run(J, R=5000, F=5000)
    step = trials[1] - start
    # History filled with the start: mu = step / 2, half-width |mu + step|, so the uniform
    # runs from the previous best (the start) to start + 3 step, per parameter.
    later = trials[2:]
    lower, upper = np.minimum(start, start + 3 * step), np.maximum(start, start + 3 * step)
    assert np.all(later >= lower - 1e-12) and np.all(later <= upper + 1e-12)
    width = upper - lower
    assert np.all(later.min(axis=0) - lower < 0.01 * width)
    assert np.all(upper - later.max(axis=0) < 0.01 * width)
    np.testing.assert_allclose(later.mean(axis=0), trials[1] + step / 2, atol=0.03 * width.max())


def test_failures_change_nothing_until_R_then_reset_then_stop_at_F():
    J = lambda k, lam: [1.0, 1.0] if k == 1 else [2.0, 2.0]
    start = np.array([1.0, 0.0])
    best, trials = arso_run(J, mu0=0.3, sigma0=0.01, sigma_reset=0.2, R=50, F=120)
    assert len(trials) == 1 + 120
    np.testing.assert_array_equal(best, start)
    before, after = trials[1:51] - start, trials[51:] - start
    assert np.all(np.abs(before - 0.3) <= np.sqrt(3) * 0.01 + 1e-12)
    assert np.all(np.abs(after) <= np.sqrt(3) * 0.2 + 1e-12)
    assert np.ptp(after, axis=0).min() > 10 * np.sqrt(3) * 0.01


def test_vector_rule_rejects_what_the_score_rule_accepts():
    # Trial 2 is better by the score but worse in J_2: a failure only under the vector rule.
    J = lambda k, lam: [1.0, 1.0] if k == 1 else [0.1, 1.01] if k == 2 else [2.0, 2.0]
    best_vector, trials = arso_run(J, R=10, F=10)
    best_score, _ = arso_run(J, R=10, F=10, rule="score")
    np.testing.assert_array_equal(best_vector, trials[0])
    np.testing.assert_array_equal(best_score, trials[1])
    assert get_optimizer("arso").vector_valued
    assert not get_optimizer("arso", rule="score").vector_valued


def test_aborted_trial_fails_and_anything_finite_beats_an_aborted_start():
    inf = [np.inf, np.inf]
    best, trials = arso_run(lambda k, lam: [1.0, 1.0] if k == 1 else inf, R=10, F=10)
    np.testing.assert_array_equal(best, trials[0])
    best, trials = arso_run(lambda k, lam: inf if k == 1 else [5.0, 5.0] if k == 2 else inf,
                            start=(5.0, -5.0), R=10, F=10)
    np.testing.assert_array_equal(best, trials[1])


def test_stop_or_random_restart_after_F_failures():
    bounds = ((-1.0, 1.0), (2.0, 3.0))
    same = lambda k, lam: [1.0, 1.0]
    _, trials = arso_run(same, R=5, F=10, restart="stop", bounds=bounds)
    assert len(trials) == 1 + 10
    # "random" restarts after trial 11 and runs until the budget ends it.
    objective = Scripted(same, bounds=bounds, limit=30)
    with pytest.raises(BudgetExhausted):
        get_optimizer("arso", R=5, F=10, restart="random")._run(
            objective, np.array([1.0, 0.0]), np.random.default_rng(0))
    restart = objective.trials[11]
    assert -1.0 <= restart[0] <= 1.0 and 2.0 <= restart[1] <= 3.0


@pytest.mark.parametrize("options", [dict(restart="again"), dict(rule="pareto"),
                                     dict(R=10, F=5), dict(R=0)])
def test_invalid_options_are_refused(options):
    with pytest.raises(OptionError):
        get_optimizer("arso", **options)


def uniforms(seed, *batches, n=2):
    """The generator's uniforms as ARSO draws them: one (k, n) block per batch of k trials."""
    rng = np.random.default_rng(seed)
    return [rng.random((k, n)) for k in batches]


SQRT3 = np.sqrt(3.0)


def test_defaults_are_those_the_docstring_names():
    assert get_optimizer("arso").options == dict(mu0=0.0, sigma0=0.1, R=100, F=100000,
                                                 sigma_reset=0.1, sigma_floor=0.0,
                                                 restart="stop", rule="vector")


def test_trials_are_the_generators_next_uniforms_and_reset_after_R_failures():
    # mu0 = 0.3, the defaults sigma0 = 0.1, R = 100; every trial fails. Eq. (6) with RND the
    # generator's next uniforms; after R = 100 failures mu = 0 and sigma = sigma_reset = 0.1
    # about the best, for the 30 trials left up to F = 130.
    J = lambda k, lam: [1.0, 1.0] if k == 1 else [2.0, 2.0]
    start = np.array([1.0, 0.0])
    best, trials = arso_run(J, F=130, mu0=0.3)
    before, after = uniforms(0, 100, 30)
    assert len(trials) == 1 + 130
    np.testing.assert_allclose(trials[1:101], start + 0.3 + SQRT3 * 0.1 * (2 * before - 1),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(trials[101:], start + SQRT3 * 0.1 * (2 * after - 1),
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(best, start)


def test_two_successes_give_mu_and_sigma_of_eqs_7_to_9_exactly():
    # Trials 2 and 3 succeed, the first of their batches each; the next batch is drawn
    # about lambda* + mu with half-width |mu - l(j-1) + l(j)| (Eqs. 7-9), in a batch of 4
    # again. The history is l(j), l(j-1), then the start (ours) in the three older slots.
    J = lambda k, lam: {1: [1.0, 1.0], 2: [0.5, 0.5], 3: [0.25, 0.25]}.get(k, [2.0, 2.0])
    s = np.array([1.0, 0.0])
    best, trials = arso_run(J, R=12, F=12)
    assert len(trials) == 3 + 12  # the F = 12 failures are counted from the last success
    u1, u2, u3 = uniforms(0, 4, 4, 4)
    l1 = s + SQRT3 * 0.1 * (2 * u1[0] - 1)
    mu1 = l1 - (l1 / 2 + s / 4 + s / 8 + s / 16 + s / 16)
    l2 = l1 + mu1 + np.abs(mu1 - s + l1) * (2 * u2[0] - 1)
    mu2 = l2 - (l2 / 2 + l1 / 4 + s / 8 + s / 16 + s / 16)
    np.testing.assert_allclose(trials[1:3], [l1, l2], rtol=0, atol=1e-15)
    np.testing.assert_allclose(trials[3:7], l2 + mu2 + np.abs(mu2 - l1 + l2) * (2 * u3 - 1),
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(best, l2)


def test_batches_double_from_four_to_1024_and_a_success_discards_the_rest_of_its_batch():
    # Failures fill batches of 4, 8, ..., 512 (1020 trials), 1024 and 1024; the next trial,
    # the first of a batch capped at 1024, succeeds; the 1023 drawn after it are not used,
    # and the next batch (of 4) is drawn after them.
    last = 1 + 1020 + 2 * 1024 + 1
    J = lambda k, lam: [1.0, 1.0] if k == 1 else [0.5, 0.5] if k == last else [2.0, 2.0]
    start = np.array([1.0, 0.0])
    best, trials = arso_run(J, R=5000, F=5000)
    *failing, success, after = uniforms(0, *(2 ** np.arange(2, 10)), 1024, 1024, 1024, 4)
    np.testing.assert_allclose(trials[1:last - 1], start + SQRT3 * 0.1 * (2 * np.vstack(failing)
                                                                          - 1), rtol=0, atol=1e-15)
    np.testing.assert_allclose(trials[last - 1], start + SQRT3 * 0.1 * (2 * success[0] - 1),
                               rtol=0, atol=1e-15)
    l1 = trials[last - 1]
    mu = (l1 - start) / 2
    np.testing.assert_allclose(trials[last:last + 4], l1 + mu + np.abs(mu - start + l1) *
                               (2 * after - 1), rtol=0, atol=1e-15)


def test_only_a_dominating_trial_ends_a_batch_and_one_tie_is_allowed():
    # Trial 2 is better in J_1 only, trial 3 ties J*, trial 4 dominates with J_2 tied: the
    # first batch of four runs on to trial 4, which is accepted, and its J is the new J*,
    # which trial 5 does not dominate (it would trial 2's).
    J = lambda k, lam: {1: [1.0, 1.0], 2: [0.5, 2.0], 3: [1.0, 1.0], 4: [0.5, 1.0],
                        5: [0.5, 1.5]}.get(k, [2.0, 2.0])
    assert_first_batch_accepts(J, 3)


def test_a_partly_infinite_J_does_not_end_a_batch_after_an_aborted_start():
    # J = (inf, 0.5) dominates nothing (index.dominates), not even an aborted J*: the batch
    # runs on to trial 3, which is finite and accepted.
    inf = np.inf
    J = lambda k, lam: {1: [inf, inf], 2: [inf, 0.5], 3: [1.0, 1.0]}.get(k, [2.0, 2.0])
    assert_first_batch_accepts(J, 2)


def assert_first_batch_accepts(J, trial):
    """ARSO on the scripted J: the first batch's trials up to ``trial`` (counted after the
    start) are the generator's next uniforms about the start, and that trial is the best."""
    best, trials = arso_run(J, R=8, F=8)
    u, = uniforms(0, 4)
    start = np.array([1.0, 0.0])
    np.testing.assert_allclose(trials[1:trial + 1], start + SQRT3 * 0.1 * (2 * u[:trial] - 1),
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(best, trials[trial])


def test_score_rule_refuses_an_equal_score_at_the_end_of_a_batch():
    J = lambda k, lam: [1.0, 1.0] if k in (1, 5) else [2.0, 2.0]
    best, trials = arso_run(J, R=8, F=8, rule="score")
    np.testing.assert_array_equal(best, trials[0])


def test_score_rule_batch_ends_at_the_first_lower_score():
    # Trial 2 scores higher, trial 3 the same, trial 4 lower without dominating: accepted.
    J = lambda k, lam: {1: [1.0, 1.0], 2: [2.0, 2.0], 3: [1.0, 1.0], 4: [0.1, 1.5]}.get(
        k, [2.0, 2.0])
    start = np.array([1.0, 0.0])
    best, trials = arso_run(J, R=8, F=8, rule="score")
    u, = uniforms(0, 4)
    np.testing.assert_allclose(trials[1:4], start + SQRT3 * 0.1 * (2 * u[:3] - 1), rtol=0,
                               atol=1e-15)
    np.testing.assert_array_equal(best, trials[3])


@pytest.mark.parametrize("rule", ["vector", "score"])
def test_batches_on_the_real_objective_are_the_one_at_a_time_search(rule):
    # The objective evaluates a batch at once and charges it up to the first success: the
    # search is the one the same seed gives trial by trial, evaluation for evaluation.
    from arso_bench.objective import Objective

    p = get_problem("oscillator")
    objective = Objective(p, 2, budget=10_000, vector_rule=rule == "vector")
    arso = get_optimizer("arso", R=30, F=90, rule=rule)
    best = arso._run(objective, objective.start.copy(), np.random.default_rng(3))
    one_by_one = Scripted(lambda k, lam: performance_index(p, lam), bounds=objective.bounds)
    one_by_one.scale = objective.scale
    np.testing.assert_array_equal(
        arso._run(one_by_one, objective.start.copy(), np.random.default_rng(3)), best)
    assert objective.evaluations == len(one_by_one.trials) > 90
    assert not np.array_equal(best, objective.start)


def test_random_restarts_are_uniform_over_the_bounds():
    bounds = ((-1.0, 1.0), (2.0, 3.0))
    objective = Scripted(lambda k, lam: [1.0, 1.0], bounds=bounds, limit=11 * 60)
    with pytest.raises(BudgetExhausted):
        get_optimizer("arso", R=5, F=10, restart="random")._run(
            objective, np.array([1.0, 0.0]), np.random.default_rng(0))
    restarts = np.array(objective.trials[11::11])
    assert len(restarts) == 59
    lo, hi = np.array(bounds).T
    assert np.all(restarts.min(axis=0) < lo + 0.1 * (hi - lo))
    assert np.all(restarts.max(axis=0) > hi - 0.1 * (hi - lo))


def test_R_may_be_one_and_equal_to_F_but_not_below_one():
    get_optimizer("arso", R=1, F=1)
    with pytest.raises(OptionError, match="need 0 < R <= F"):
        get_optimizer("arso", R=-1, F=10)


# The paper's CI check: ARSO-2 on the sixth-order aircraft from forward difference finds
# (1.50358, -0.503), next to Adams-Bashforth 2 (Beale & Cook 1978, Table 1a, column ARSO-2).
# Successes come 1e4 to 2e5 trials apart in the valley along lambda_0 + lambda_1 = 1 (see
# problems/aircraft6.py), so the budget is 1e6 trials, 33 times the paper's 30,000, and the
# search runs the whole budget (F = budget) instead of stopping after 1e5 failures.
#
# Where a run ends is a distribution, not a point: the vector rule stops ARSO anywhere on the
# Pareto set of J along the valley, which reaches lambda_0 = 1.57. Forty runs of other seeds
# end with median lambda_0 = 1.517, 77 % within 0.05 of AB2, 93 % within 0.1, all consistent,
# the worst at lambda_0 = 1.30 (results/REPRODUCTION.md). So the check is on ten seeds: their
# median within 0.04 of AB2 (about 98 % of ten-seed sets of that distribution pass), at least
# 8 of 10 within 0.1 (binomial with p = 0.93: 97 %; "7 of 10 within 0.05", p = 0.77, would
# pass only 82 %), and every one consistent. A broken ARSO that ends at lambda_0 = 1.2 to
# 1.3 (as with F = 1e5) fails the first two.
SEEDS = range(10)
BUDGET = 1_000_000
AB2 = np.array([1.5, -0.5])


@pytest.fixture(scope="module")
def arso2_lambdas():
    results = [optimize("aircraft6", "arso", 2, seed=seed, budget=BUDGET,
                        options=dict(F=BUDGET)) for seed in SEEDS]
    assert all(r.status == "budget" for r in results), [r.message for r in results]
    return np.array([r.lambdas for r in results])


@pytest.mark.slow
def test_arso2_on_aircraft6_median_within_004_of_adams_bashforth_2(arso2_lambdas):
    median = np.median(arso2_lambdas, axis=0)
    assert np.max(np.abs(median - AB2)) <= 0.04, f"median {median.round(5).tolist()}"


@pytest.mark.slow
def test_arso2_on_aircraft6_eight_of_ten_within_01_of_adams_bashforth_2(arso2_lambdas):
    distance = np.max(np.abs(arso2_lambdas - AB2), axis=1)
    assert np.sum(distance <= 0.1) >= 8, f"final lambdas {arso2_lambdas.round(5).tolist()}"


@pytest.mark.slow
def test_arso2_on_aircraft6_ends_consistent_and_better_than_forward_difference(arso2_lambdas):
    # Consistency (sum of lambdas 1) is what keeps the range error from growing with t.
    assert np.all(np.abs(arso2_lambdas.sum(axis=1) - 1.0) < 1e-4)
    p = get_problem("aircraft6")
    fd = performance_index(p, np.array([1.0]))
    assert np.all(performance_index(p, arso2_lambdas) < fd)
