"""``bench``'s yardstick: the compiled paths against a plain structure-of-arrays kernel.

The reference (:mod:`arso_bench.engine.soa_reference`) runs on one thread in the same
process as the project's kernels, on the same candidates and minutes apart at most, so that
the ratios below say how close those come to what the machine does with the plain layout.
The goals are ours.

- ``batched_over_soa``: the batched path on one thread, per candidate in the batch ``bench``
  times (1,024 candidates), over the reference per candidate in the same batch (goal at
  most 1.15);
- ``threads_speedup``: the batched path on one thread over the batched path on all of
  numba's threads, per candidate (goal at least 0.9 per thread: 1.8 on two);
- ``single_over_soa_one``: the single path (one candidate,
  :func:`arso_bench.engine.simulation.performance_index` on lambdas of shape (N,)) over
  the reference's time for one candidate, which is one call of it on a batch of one,
  lambdas of shape (1, N) (goal at most 1.3).
"""
from __future__ import annotations

import numpy as np

from ..engine.simulation import grid, performance_index
from ..harness.costs import timed_us

# The goals (ours): the batched path's layout costs at most 15% over the reference's, two
# threads give at least 1.8 times one, and the single path's fixed costs (the call from
# Python, its arrays) at most 30% over the reference's for one candidate.
BATCHED_OVER_SOA, SPEEDUP_PER_THREAD, SINGLE_OVER_SOA_ONE = 1.15, 0.9, 1.3
ROUNDS = 3


def layout_figures(problem, lam: np.ndarray, batch: np.ndarray) -> dict:
    """The reference's times, the single path's at ``lam``, the batched path's on one thread
    and on all, and the ratios. The reference is compiled here (seconds, never cached)."""
    import numba

    from ..engine.soa_reference import soa_J

    g = grid(problem)
    args = (g.x0, g.U, problem.T, g.ref, g.lo, g.hi)
    reference = soa_J(problem.rhs, problem.n)
    threads = numba.get_num_threads()
    B = len(batch)
    t = dict.fromkeys(("soa", "soa_one", "single", "one_thread", "threads"), np.inf)
    # Interleaved rounds, the best of each figure: a burst of other work on the machine then
    # slows one round of every figure, not every round of one (ours).
    for _ in range(ROUNDS):
        try:
            numba.set_num_threads(1)
            t["soa"] = min(t["soa"], timed_us(lambda: reference(batch, *args)) / B)
            t["soa_one"] = min(t["soa_one"], timed_us(lambda: reference(lam[None], *args)))
            t["single"] = min(t["single"], timed_us(lambda: performance_index(problem, lam)))
            t["one_thread"] = min(t["one_thread"],
                                  timed_us(lambda: performance_index(problem, batch)) / B)
        finally:
            numba.set_num_threads(threads)
        t["threads"] = min(t["threads"], timed_us(lambda: performance_index(problem, batch)) / B)
    soa_us, soa_one_us, single_us, one_thread_us, batched_us = t.values()
    identical = bool(np.array_equal(reference(batch, *args), performance_index(problem, batch))
                     and np.array_equal(reference(lam[None], *args)[0],
                                        performance_index(problem, lam)))
    return {"threads": threads, "threading_layer": numba.threading_layer(),
            "soa_us": soa_us, "soa_one_us": soa_one_us, "soa_identical": identical,
            "single_us": single_us,
            "batched_one_thread_us": one_thread_us, "batched_threads_us": batched_us,
            "batched_over_soa": one_thread_us / soa_us,
            "threads_speedup": one_thread_us / batched_us,
            "single_over_soa_one": single_us / soa_one_us}


def goals(threads: int) -> dict[str, str]:
    """The goals, as the JSON output states them."""
    return {"batched_over_soa": f"<= {BATCHED_OVER_SOA}",
            "threads_speedup": f">= {SPEEDUP_PER_THREAD * threads:.2f}",
            "single_over_soa_one": f"<= {SINGLE_OVER_SOA_ONE}"}


def met(figures: dict) -> dict[str, bool]:
    """Whether each goal is met by ``figures``."""
    return {"batched_over_soa": figures["batched_over_soa"] <= BATCHED_OVER_SOA,
            "threads_speedup": (figures["threads_speedup"]
                                >= SPEEDUP_PER_THREAD * figures["threads"]),
            "single_over_soa_one": figures["single_over_soa_one"] <= SINGLE_OVER_SOA_ONE}


def layout_lines(f: dict) -> list[str]:
    """The figures of :func:`layout_figures` as the lines ``bench`` prints."""
    ok = {k: "met" if v else "not met" for k, v in met(f).items()}
    goal = goals(f["threads"])
    return [
        f"structure-of-arrays reference (one thread): {f['soa_us']:.2f} us per candidate in "
        f"the batch, {f['soa_one_us']:.2f} us for a batch of one; its J equal to the "
        f"project's to the bit: {'yes' if f['soa_identical'] else 'NO'}",
        f"batched path on one thread: {f['batched_one_thread_us']:.2f} us per candidate, "
        f"{f['batched_over_soa']:.2f} times the reference (goal {goal['batched_over_soa']}: "
        f"{ok['batched_over_soa']})",
        f"batched path on {f['threads']} threads ({f['threading_layer']}): "
        f"{f['batched_threads_us']:.2f} us per candidate, {f['threads_speedup']:.2f} times "
        f"faster than on one (goal {goal['threads_speedup']}: {ok['threads_speedup']})",
        f"single path: {f['single_us']:.2f} us, {f['single_over_soa_one']:.2f} times the "
        f"reference's batch of one "
        f"(goal {goal['single_over_soa_one']}: {ok['single_over_soa_one']})"]
