"""The shared Bezier time solve: accurate, and the same through both evaluation paths."""

from __future__ import annotations

import numpy as np
import pytest

import curveview as cv
from curveview import bridge, kernels
from curveview.maya import TANGENT_TYPES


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


def _random_curve(rng: np.random.Generator, n: int) -> cv.MayaCurve:
    """Every tangent type, weighted or not, weights long enough for regressing handles."""
    keys = []
    frame = float(rng.uniform(-20, 20))
    for _ in range(n):
        in_type, out_type = (str(t) for t in rng.choice(TANGENT_TYPES, 2))
        kw: dict[str, float] = {}
        for side, kind in (("in", in_type), ("out", out_type)):
            if kind == "fixed":
                kw[f"{side}_angle"] = float(rng.uniform(-85, 85))
                kw[f"{side}_weight"] = float(rng.uniform(0.05, 8.0))
        keys.append(cv.MayaKey(frame, float(rng.normal(0, 4)), in_type, out_type, **kw))
        frame += float(rng.choice([rng.uniform(0.05, 0.5), rng.uniform(0.5, 8.0)]))
    return cv.MayaCurve(
        keys, fps=float(rng.choice([24.0, 25.0, 29.97, 60.0])), weighted=bool(rng.integers(2))
    )


def test_both_packages_solved_together_give_the_same_bits() -> None:
    """bridge.evaluate_both (one kernel pass for both packages) is each package's evaluate, bit for bit.

    Few frames inside the keys take the fused path; key frames themselves are
    among them (each package's own value at a key).  The fused path must be
    the one taken, or the comparison would only check the fallback.
    """
    rng = np.random.default_rng(21)
    fused = 0
    for _ in range(300):
        curve = _random_curve(rng, int(rng.integers(2, 12)))
        channel = cv.to_houdini(curve)
        keys = curve.frames
        inside = rng.uniform(keys[0], keys[-1], int(rng.integers(1, 10)))
        frames = np.sort(np.concatenate([inside, rng.choice(keys, int(rng.integers(0, 3)))]))
        jobs = (curve.kernel_job(frames), channel.kernel_job(frames))
        fused += None not in jobs
        maya_values, houdini_values = bridge.evaluate_both(curve, channel, frames)
        np.testing.assert_array_equal(maya_values, curve.evaluate(frames))
        np.testing.assert_array_equal(houdini_values, channel.evaluate(frames))
    assert fused == 300


def test_evaluating_together_falls_back_where_the_kernel_does_not_apply() -> None:
    """Frames outside the keys, many frames, or an unevaluated expression: each package evaluates as usual."""
    rng = np.random.default_rng(4)
    curve = _random_curve(rng, 6)
    channel = cv.to_houdini(curve)
    outside = np.array([curve.frames[0] - 3.0, curve.frames[1]])
    many = np.linspace(curve.frames[0], curve.frames[-1], 20_000)
    for frames in (outside, many):
        assert curve.kernel_job(frames) is None
        m, h = bridge.evaluate_both(curve, channel, frames)
        np.testing.assert_array_equal(m, curve.evaluate(frames))
        np.testing.assert_array_equal(h, channel.evaluate(frames))
    keys = [
        cv.HoudiniKey(1, 0.0, 0.0, 10.0, 0.2, 0.2),
        cv.HoudiniKey(7, 2.0, 3.0, 3.0, 0.1, 0.1, function="$F * 2"),
        cv.HoudiniKey(13, 1.0, 0.0, 0.0),
    ]
    with_expression = cv.HoudiniChannel(keys, fps=24.0, name="h")
    frames = np.array([3.0, 9.0])
    assert with_expression.kernel_job(frames) is None
    with pytest.warns(cv.UnevaluatedExpressionWarning):
        _, h = bridge.evaluate_both(cv.to_maya(with_expression), with_expression, frames)
    assert np.isfinite(h[0]) and np.isnan(h[1])  # the expression's segment is a gap
