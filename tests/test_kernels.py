"""The shared Bezier time solve: accurate, and the same through both evaluation paths."""

from __future__ import annotations

import numpy as np

import curveview as cv
from curveview import kernels


def test_solve_time_matches_dense_bisection() -> None:
    rng = np.random.default_rng(11)
    a = rng.uniform(0.0, 1.0, 2000)
    b = rng.uniform(0.0, 1.0, 2000)
    coeffs = kernels.bezier_time_coeffs(a, b)
    s = rng.uniform(0.0, 1.0, 2000)
    table = kernels.build_table(coeffs[0], coeffs[1], coeffs[2])
    guess = kernels._table_guess(table, s)
    u = kernels.solve_time(coeffs[0], coeffs[1], coeffs[2], s, guess)
    # Independent check: the Bezier time polynomial at u gives back s.
    x = 3 * (1 - u) ** 2 * u * a + 3 * (1 - u) * u**2 * b + u**3
    assert np.abs(x - s).max() < 1e-14


def test_sorted_and_gathered_paths_agree() -> None:
    rng = np.random.default_rng(5)
    keys = [
        cv.MayaKey(f, v, "fixed", "fixed", ia, iw, oa, ow)
        for f, v, ia, iw, oa, ow in zip(
            np.cumsum(rng.uniform(1, 5, 20)),
            rng.uniform(-5, 5, 20),
            rng.uniform(-70, 70, 20),
            rng.uniform(0.1, 3, 20),
            rng.uniform(-70, 70, 20),
            rng.uniform(0.1, 3, 20),
            strict=True,
        )
    ]
    curve = cv.MayaCurve(keys, fps=24, weighted=True)
    frames = np.linspace(curve.frames[0], curve.frames[-1], 50_000)  # sorted, many per span
    dense = curve.evaluate(frames)
    shuffled = rng.permutation(frames.size)
    gathered = curve.evaluate(frames[shuffled])  # unsorted: per-sample gathers
    np.testing.assert_allclose(gathered, dense[shuffled], rtol=0, atol=1e-12)
    channel = cv.to_houdini(curve)
    np.testing.assert_allclose(
        channel.evaluate(frames[shuffled]), channel.evaluate(frames)[shuffled], rtol=0, atol=1e-12
    )


def test_a_sample_does_not_depend_on_its_neighbours() -> None:
    """The window splices re-evaluated samples into old ones: each value must be the same bits
    whatever else is evaluated in the same call (a batch-wide early stop once broke this)."""
    rng = np.random.default_rng(8)
    keys = [
        cv.MayaKey(f, v, "fixed", "fixed", ia, iw, oa, ow)
        for f, v, ia, iw, oa, ow in zip(
            np.cumsum(rng.uniform(1, 4, 12)),
            rng.uniform(-5, 5, 12),
            rng.uniform(-80, 80, 12),
            rng.uniform(0.5, 6, 12),
            rng.uniform(-80, 80, 12),
            rng.uniform(0.5, 6, 12),
            strict=True,
        )
    ]
    curve = cv.MayaCurve(keys, fps=24, weighted=True)
    for evaluated in (curve, cv.to_houdini(curve)):
        frames = rng.uniform(curve.frames[0], curve.frames[-1], 400)
        together = evaluated.evaluate(frames)
        alone = np.array([float(evaluated.evaluate(np.array([f]))[0]) for f in frames[:60]])
        np.testing.assert_array_equal(alone, together[:60])
