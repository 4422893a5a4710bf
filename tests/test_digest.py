"""The caches' digest: equal for equal values, different for any change a result depends on.

A collision would load another problem's kernels or values (a silent wrong answer); a digest
that changes with an identity rather than a value would only cost a compile. Both are pinned.
"""
import math

from math import cos as math_cos

import numba
import numpy as np
import pytest
from numpy import sin as np_sin

from arso_bench.engine.digest import Uncacheable, digest

OFFSET = 1.0


def uses_offset(x):
    return x + OFFSET


def uses_sin(x):
    return math.sin(x)


def uses_cos(x):
    return math.cos(x)


def in_generator(x):
    return sum(OFFSET * v for v in x)  # OFFSET is read by the generator's own code


def uses_imported(x):
    return np_sin(x) + math_cos(x)


def calls_helper(x):
    return uses_offset(x) * 2.0


def factorial(k):
    return 1 if k <= 1 else k * factorial(k - 1)


def closure(c):
    def f(x):
        return c * x
    return f


def with_keyword(x, *, a=1.0):
    return a * x


def test_equal_values_give_equal_digests():
    assert digest(np.arange(3.0)) == digest(np.arange(3.0).copy())
    assert digest((1, 2.5, "a", None)) == digest((1, 2.5, "a", None))
    assert digest(closure(2.0)) == digest(closure(2.0))  # two function objects, one meaning
    assert digest(factorial) == digest(factorial)  # recursion ends


@pytest.mark.parametrize("a, b", [
    (1, True), (1, 1.0), (1, "1"), ("a", b"a"), (None, "None"), (0, False),
    (0.1, float(np.nextafter(0.1, 1))), (0.0, -0.0), (1j, 1), (1 + 2j, 2 + 1j),
    ((1, 2), [1, 2]), (((1,), 2), ((1, 2),)), ((1, (2, 3)), ((1, 2), 3)), ((), ((),)),
    (np.arange(4.0), np.arange(4.0).reshape(2, 2)), (np.arange(4.0), np.arange(4)),
    (np.zeros(2), np.array([0.0, -0.0])), (np.float64(1), np.float32(1)),
    (np.float64(1), np.float64(2)),
    ("ab", ("a", "b")), (("ab", "c"), ("a", "bc")),
])
def test_different_values_give_different_digests(a, b):
    assert digest(a) != digest(b)


def test_a_digest_is_of_all_its_objects_in_order():
    assert digest(1, 2) != digest(2, 1) and digest(1, 2) != digest(1) != digest()
    assert digest(1, 2) == digest(1, 2)


def test_a_function_is_digested_with_everything_it_reads(monkeypatch):
    assert digest(uses_sin) != digest(uses_cos)  # library functions by name
    before = digest(uses_offset), digest(calls_helper), digest(in_generator)
    imported = digest(uses_imported)  # library functions imported by name, named
    monkeypatch.setattr(f"{__name__}.OFFSET", 2.0)  # a global, read by a callee or a genexpr
    assert digest(uses_offset) != before[0] and digest(calls_helper) != before[1]
    assert digest(in_generator) != before[2] and digest(uses_imported) == imported
    assert digest(closure(2.0)) != digest(closure(3.0))  # closure cells
    assert digest(_defaulted(1.0)) != digest(_defaulted(2.0))  # defaults
    keyword = digest(with_keyword)
    monkeypatch.setattr(with_keyword, "__kwdefaults__", {"a": 2.0})
    assert digest(with_keyword) != keyword
    code = digest(uses_offset)
    monkeypatch.setattr(uses_offset, "__code__", (lambda x: x - OFFSET).__code__)
    assert digest(uses_offset) != code


def _defaulted(a):
    def with_default(x, a=a):
        return a * x
    return with_default


def test_a_module_contributes_only_what_the_code_names():
    import types

    def model(K, unused):
        m = types.ModuleType("user_model")
        m.K, m.unused = K, unused
        return m

    def reads_K(module):
        def f(x):
            return module.K * x
        return f
    assert digest(reads_K(model(1.0, 1.0))) != digest(reads_K(model(2.0, 1.0)))
    assert digest(reads_K(model(1.0, 1.0))) == digest(reads_K(model(1.0, 9.0)))
    # a versioned library is named, not walked: numpy is digested as an empty module "numpy"
    assert digest(np) == digest(types.ModuleType("numpy"))
    lib1, lib2 = types.ModuleType("numpy.extra"), types.ModuleType("numpy.extra")
    lib1.K, lib2.K = 1.0, 2.0
    assert digest(reads_K(lib1)) == digest(reads_K(lib2))


def test_a_dispatcher_is_digested_with_its_options_and_function():
    plain = numba.njit(uses_offset)
    fastmath = numba.njit(fastmath=True)(uses_offset)
    assert digest(plain) != digest(fastmath) != digest(uses_offset)
    assert digest(plain) == digest(numba.njit(uses_offset))


def test_what_it_cannot_represent_is_refused():
    class Opaque:
        pass

    class Gain:
        def __call__(self, x):
            return 2.0 * x

    for value in (Opaque(), Gain(), {1: 2}, {1, 2}, object()):
        with pytest.raises(Uncacheable, match="cannot digest a"):
            digest(value)
    with pytest.raises(Uncacheable):
        digest((1, [2, Opaque()]))  # also inside a container
