"""The discrete Fréchet distance: known values, the compiled kernel against the plain recurrence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dualmotion.retrieval.frechet import frechet, frechet_reference, frechet_squared

A = np.array


@pytest.mark.parametrize("p, q, full, partial", [
    # identical curves
    (A([[0, 0], [1, 2], [3, 1]]), A([[0, 0], [1, 2], [3, 1]]), 0.0, 0.0),
    # parallel segments one apart
    (A([[0, 0], [1, 0], [2, 0]]), A([[0, 1], [1, 1], [2, 1]]), 1.0, 1.0),
    # reversed: Hausdorff 0, but the ends must pair first with first and last with last
    (A([[0, 0], [1, 0], [2, 0]]), A([[2, 0], [1, 0], [0, 0]]), 2.0, 2.0),
    # a coarse segment against a fine one: the middle point leashes to an end (continuous Fréchet: 0)
    (A([[0, 0], [2, 0]]), A([[0, 0], [1, 0], [2, 0]]), 1.0, 1.0),
    # worked by hand: D = [[.5, 2.06], [1.118, 1.118], [2.06, 1.118]]
    (A([[0, 0], [1, 1], [2, 0]]), A([[0, 0.5], [2, 0.5]]), math.sqrt(5) / 2, math.sqrt(5) / 2),
    # a stroke that is the first half of the trajectory: only the partial distance vanishes
    (A([[0, 0], [1, 0]]), A([[0, 0], [1, 0], [2, 0], [3, 0]]), 2.0, 0.0),
    # one point against a curve: its farthest point (a prefix still starts at the first)
    (A([[0, 0]]), A([[3, 4], [0, 1]]), 5.0, 5.0),
])
def test_known_values(p, q, full, partial):
    for fn in (frechet, frechet_reference):
        assert fn(p, q) == pytest.approx(full, abs=1e-12)
        assert fn(p, q, partial=True) == pytest.approx(partial, abs=1e-12)


curves = st.integers(1, 12).flatmap(lambda n: arrays(np.float64, (n, 2), elements=st.floats(-100, 100)))


@settings(max_examples=200, deadline=None)
@given(curves, curves, st.booleans())
def test_kernel_equals_plain_recurrence(p, q, partial):
    assert frechet(p, q, partial) == pytest.approx(frechet_reference(p, q, partial), rel=1e-12, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(curves, curves)
def test_metric_facts(p, q):
    d = frechet(p, q)
    assert d == pytest.approx(frechet(q, p), rel=1e-12, abs=1e-12)
    assert frechet(p, q, partial=True) <= d
    assert d >= np.linalg.norm(p[0] - q[0]) - 1e-9
    assert d >= np.linalg.norm(p[-1] - q[-1]) - 1e-9


@settings(max_examples=100, deadline=None)
@given(curves, curves, st.booleans(), st.floats(0, 2))
def test_abandoning_is_exact_below_the_limit_and_infinite_above(p, q, partial, fraction):
    exact = frechet_squared(p, q, np.inf, partial)
    limit = exact * fraction
    got = frechet_squared(p, q, limit, partial)
    assert got == (exact if exact <= limit else np.inf)


def test_diagonal_coupling_bounds_it_from_above():
    rng = np.random.default_rng(0)
    for _ in range(50):
        p, q = rng.normal(size=(2, 20, 2))
        assert frechet(p, q) <= np.linalg.norm(p - q, axis=1).max() + 1e-12


def test_limit_on_long_similar_curves():
    """Near-identical curves, where only a band along the diagonal lies within the limit."""
    rng = np.random.default_rng(1)
    for _ in range(30):
        p = np.cumsum(rng.normal(size=(64, 2)), axis=0)
        q = p + rng.normal(0, 0.1, p.shape)
        for partial in (False, True):
            exact = frechet_squared(p, q, np.inf, partial)
            assert exact == pytest.approx(frechet_reference(p, q, partial) ** 2, rel=1e-12)
            for scale in (0.5, 0.999, 1.0, 1.001, 4.0):
                expected = exact if exact <= exact * scale else np.inf
                assert frechet_squared(p, q, exact * scale, partial) == expected
