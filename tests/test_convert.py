"""The seed's formulas (KeysToHoudini.txt), written out again here from the seed's text."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import curveview as cv


def seed_maya_to_houdini(angle_degrees: float, weight: float, fps: float) -> tuple[float, float]:
    # "S = FPS * tan(Angle)";  "A = sqrt( (Weight^2 * (S^2 + 1)) / (FPS^2 + S^2) )"
    s = fps * math.tan(math.radians(angle_degrees))
    a = math.sqrt((weight**2 * (s**2 + 1)) / (fps**2 + s**2))
    return s, a


def seed_houdini_to_maya(slope: float, accel: float, fps: float) -> tuple[float, float]:
    # "Angle = atan2(S, FPS)";  "Weight = sqrt( (A^2 * (FPS^2 + S^2)) / (S^2 + 1) )"
    angle = math.degrees(math.atan2(slope, fps))
    weight = math.sqrt((accel**2 * (fps**2 + slope**2)) / (slope**2 + 1))
    return angle, weight


angles = st.floats(min_value=-89.999, max_value=89.999, allow_nan=False)
weights = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False)
rates = st.floats(min_value=1.0, max_value=240.0, allow_nan=False)


@given(angles, weights, rates)
def test_maya_to_houdini_is_the_seed(angle: float, weight: float, fps: float) -> None:
    slope, accel = cv.maya_to_houdini(angle, weight, fps)
    want_slope, want_accel = seed_maya_to_houdini(angle, weight, fps)
    assert slope == pytest.approx(want_slope, rel=1e-14, abs=1e-300)
    assert accel == pytest.approx(want_accel, rel=1e-14)


@given(st.floats(min_value=-1e6, max_value=1e6), weights, rates)
def test_houdini_to_maya_is_the_seed(slope: float, accel: float, fps: float) -> None:
    angle, weight = cv.houdini_to_maya(slope, accel, fps)
    want_angle, want_weight = seed_houdini_to_maya(slope, accel, fps)
    assert angle == pytest.approx(want_angle, rel=1e-14, abs=1e-14)
    assert weight == pytest.approx(want_weight, rel=1e-14)


@settings(max_examples=500)
@given(
    st.floats(min_value=-90.0, max_value=90.0, exclude_min=True, exclude_max=True),
    st.floats(min_value=1e-9, max_value=1e9, exclude_min=True),
    rates,
)
def test_round_trip_maya_houdini_maya(angle: float, weight: float, fps: float) -> None:
    slope, accel = cv.maya_to_houdini(angle, weight, fps)
    angle_back, weight_back = cv.houdini_to_maya(slope, accel, fps)
    assert angle_back == pytest.approx(angle, rel=1e-12, abs=1e-12)
    assert weight_back == pytest.approx(weight, rel=1e-12)


def test_radians() -> None:
    slope, accel = cv.maya_to_houdini(math.pi / 6, 2.0, 24.0, degrees=False)
    assert slope == pytest.approx(24.0 * math.tan(math.pi / 6), rel=1e-15)
    angle, _ = cv.houdini_to_maya(slope, accel, 24.0, degrees=False)
    assert angle == pytest.approx(math.pi / 6, rel=1e-14)


def test_vectorised_matches_scalar() -> None:
    rng = np.random.default_rng(1)
    angle = rng.uniform(-89, 89, 1000)
    weight = rng.uniform(0.1, 50, 1000)
    slope, accel = cv.maya_to_houdini(angle, weight, 30.0)
    assert slope.shape == (1000,)
    for i in (0, 500, 999):
        s, a = seed_maya_to_houdini(angle[i], weight[i], 30.0)
        assert slope[i] == pytest.approx(s, rel=1e-14)
        assert accel[i] == pytest.approx(a, rel=1e-14)


def test_vertical_angle_never_divides_by_zero() -> None:
    with np.errstate(all="raise"):
        slope, accel = cv.maya_to_houdini(90.0, 3.0, 24.0)
    assert math.isinf(slope) and slope > 0
    assert accel == 3.0


def test_accel_ratios() -> None:
    # "A = AR * SEGLEN", "AR = A / SEGLEN"
    assert cv.accel_from_ratio(0.25, 2.0) == 0.5
    assert cv.ratio_from_accel(0.5, 2.0) == 0.25
    np.testing.assert_array_equal(
        cv.ratio_from_accel(np.array([1.0, 3.0]), np.array([2.0, 4.0])), [0.5, 0.75]
    )


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: cv.maya_to_houdini(10.0, -1.0, 24.0), "weight"),
        (lambda: cv.houdini_to_maya(1.0, -0.5, 24.0), "accel"),
        (lambda: cv.maya_to_houdini(10.0, 1.0, 0.0), "fps"),
        (lambda: cv.maya_to_houdini(10.0, 1.0, -24.0), "fps"),
        (lambda: cv.maya_to_houdini(float("nan"), 1.0, 24.0), "angle"),
        (lambda: cv.houdini_to_maya(float("inf"), 1.0, 24.0), "slope"),
        (lambda: cv.ratio_from_accel(1.0, 0.0), "segment length"),
        (lambda: cv.accel_from_ratio(0.5, 0.0), "segment length"),
        (lambda: cv.ratio_from_accel(-1.0, 1.0), "accel"),
        (lambda: cv.maya_to_houdini("x", 1.0, 24.0), "angle"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, fragment: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=fragment):
        call()
