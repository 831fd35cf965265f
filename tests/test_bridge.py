"""to_houdini / to_maya / compare: exact where SEMANTICS §2 says so, with the right reason elsewhere."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import curveview as cv
from curveview.bridge import ConversionError, pair
from curveview.demo import demo_curves

FPS_CHOICES = [15.0, 23.976, 24.0, 25.0, 29.97, 30.0, 48.0, 50.0, 60.0, 120.0]


@st.composite
def fixed_curves(draw: st.DrawFn, weighted: bool) -> cv.MayaCurve:
    """Curves with fixed tangents whose handles stay inside their spans (no regression)."""
    n = draw(st.integers(2, 7))
    gaps = draw(st.lists(st.floats(0.5, 20.0), min_size=n - 1, max_size=n - 1))
    frames = np.concatenate([[draw(st.floats(-50, 50))], np.cumsum(gaps)])
    frames[1:] += frames[0]
    fps = draw(st.sampled_from(FPS_CHOICES))
    keys = []
    for i, frame in enumerate(frames):
        value = draw(st.floats(-100, 100))
        in_angle = draw(st.floats(-85, 85))
        out_angle = draw(st.floats(-85, 85))
        in_span = gaps[i - 1] if i > 0 else gaps[0]
        out_span = gaps[i] if i < n - 1 else gaps[-1]
        # Handle time extent W cos θ (frames) at most 0.95 of its span.
        in_weight = draw(st.floats(0.02, 0.95)) * in_span / math.cos(math.radians(in_angle))
        out_weight = draw(st.floats(0.02, 0.95)) * out_span / math.cos(math.radians(out_angle))
        keys.append(
            cv.MayaKey(frame, value, "fixed", "fixed", in_angle, in_weight, out_angle, out_weight)
        )
    return cv.MayaCurve(keys, fps=fps, weighted=weighted)


def _near_animx_linear_shortcut(curve: cv.MayaCurve) -> bool:
    """AnimX takes u = s when a handle pair is within 1e-6 of (1/3, 2/3); Houdini solves exactly."""
    a, b = curve.handle_normalised_times()
    near = (np.abs(a - 1 / 3) <= 1e-6) & (np.abs(b - 2 / 3) <= 1e-6)
    exact = (np.abs(a - 1 / 3) <= 1e-12) & (np.abs(b - 2 / 3) <= 1e-12)
    return bool(np.any(near & ~exact))


def test_animx_thirds_shortcut_is_explained() -> None:
    # Handles at 1/3 + 5e-7 of a 12-frame span: AnimX uses u = s, Houdini solves.
    third = 12.0 / 3.0 * (1.0 + 1.5e-6)
    curve = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "fixed", "fixed", 0.0, 1.0, 0.0, third),
            cv.MayaKey(13, 10.0, "fixed", "fixed", 0.0, third, 0.0, 1.0),
        ],
        fps=24,
        weighted=True,
    )
    report = cv.compare(curve, cv.to_houdini(curve))
    assert report.max_abs_error > 1e-9
    assert {r.code for r in report.reasons} == {"animx_thirds_shortcut"}


def test_a_very_long_span_is_compared_on_a_bounded_grid() -> None:
    """A span of a billion frames (a key typed far away) is sampled at most MAX_SPAN_SAMPLES times.

    Sixteen samples a frame would be 1.6e10 samples (120 GB); a span is one
    cubic, so a bounded grid still finds its largest difference.
    """
    from curveview.bridge import MAX_SPAN_SAMPLES

    curve = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "fixed", "fixed", 0.0, 1.0, 10.0, 3.0),
            cv.MayaKey(13, 2.0),
            cv.MayaKey(1e9, 5.0, "fixed", "fixed", -5.0, 1e7, 0.0, 1.0),
        ],
        fps=24,
        weighted=True,
        post_infinity="linear",
    )
    frames = cv.comparison_frames(curve)
    assert frames.size <= 12 * 16 + MAX_SPAN_SAMPLES + 1
    assert frames[0] == 1 and frames[-1] == 1e9 and 13.0 in frames
    assert np.all(np.diff(frames) > 0)
    assert np.count_nonzero(frames < 13.0) == 12 * 16  # the short span keeps 16 samples a frame
    report = cv.compare(curve, cv.to_houdini(curve))
    assert report.max_abs_error < 1e-6 * 5.0  # converts exactly (to the solve's precision)


def keyed_range(curve: cv.MayaCurve) -> np.ndarray:
    return cv.comparison_frames(curve)


@settings(max_examples=300, deadline=None)
@given(fixed_curves(weighted=True))
def test_weighted_fixed_curve_converts_exactly(curve: cv.MayaCurve) -> None:
    assume(not _near_animx_linear_shortcut(curve))
    assert not curve.regressing.any()
    channel = cv.to_houdini(curve)
    frames = keyed_range(curve)
    np.testing.assert_allclose(
        channel.evaluate(frames),
        curve.evaluate(frames),
        rtol=0,
        atol=1e-9 * max(1, np.abs(curve.values).max()),
    )
    report = cv.compare(curve, channel)
    assert report.max_abs_error <= 1e-9 * max(1.0, float(np.abs(curve.values).max()))
    assert report.reasons == ()


@settings(max_examples=300, deadline=None)
@given(fixed_curves(weighted=False))
def test_non_weighted_curve_converts_exactly_with_default_accels(curve: cv.MayaCurve) -> None:
    channel = cv.to_houdini(curve)
    frames = keyed_range(curve)
    scale = max(1.0, float(np.abs(curve.values).max()))
    np.testing.assert_allclose(
        channel.evaluate(frames), curve.evaluate(frames), rtol=0, atol=1e-9 * scale
    )
    report = cv.compare(curve, channel)
    assert report.max_abs_error <= 1e-9 * scale
    assert report.reasons == ()


def test_seed_literal_on_non_weighted_curve_is_reported() -> None:
    curve = demo_curves()[1]
    channel = cv.to_houdini(curve, non_weighted="seed")
    report = cv.compare(curve, channel)
    assert report.max_abs_error > 0.1
    assert {r.code for r in report.reasons} == {"non_weighted"}


def _codes(report: cv.Report, index: int) -> set[str]:
    return {
        r.code
        for s in report.segments
        if s.index == index and s.part == "segment"
        for r in s.reasons
    }


def test_demo_reasons_one_per_case() -> None:
    curve = demo_curves()[0]
    report = cv.compare(curve, cv.to_houdini(curve))
    assert _codes(report, 0) == set()
    assert _codes(report, 1) == {"regressing_handle"}
    assert _codes(report, 2) == {"step_span"}
    assert _codes(report, 3) == {"stepnext_span"}
    assert _codes(report, 4) == {"linear_span"}
    post = [s for s in report.segments if s.part == "post"]
    assert len(post) == 1 and {r.code for r in post[0].reasons} == {"infinity"}
    # The stepnext jump: Maya holds 4.5 at frame 25, Houdini already 1.0.
    seg3 = next(s for s in report.segments if s.index == 3 and s.part == "segment")
    assert seg3.max_abs_error == pytest.approx(3.5) and seg3.at_frame == 25.0
    exact_segment = next(s for s in report.segments if s.index == 0)
    assert exact_segment.max_abs_error < 1e-12


def test_step_and_linear_spans_map_to_constant_and_linear() -> None:
    curve = cv.MayaCurve(
        [
            cv.MayaKey(0, 1.0, "flat", "step"),
            cv.MayaKey(10, 4.0, "linear", "linear"),
            cv.MayaKey(20, -2.0, "linear", "linear"),
        ],
        fps=24,
    )
    channel = cv.to_houdini(curve)
    assert [k.function for k in channel.keys[:2]] == ["constant()", "linear()"]
    frames = np.linspace(-5, 25, 601)
    np.testing.assert_allclose(channel.evaluate(frames), curve.evaluate(frames), atol=1e-12)
    # Maya step holds 1 until frame 10 and is 4 at 10; linear from 4 to -2.
    np.testing.assert_allclose(curve.evaluate([9.99, 10, 15]), [1.0, 4.0, 1.0])


def test_stepnext_becomes_untied_constant() -> None:
    curve = cv.MayaCurve(
        [cv.MayaKey(1, 2.0, "flat", "stepnext"), cv.MayaKey(5, 7.0, "flat", "flat")], fps=24
    )
    channel = cv.to_houdini(curve)
    first = channel.keys[0]
    assert first.function == "constant()" and first.value == 7.0 and first.in_value == 2.0
    np.testing.assert_allclose(curve.evaluate([1.0, 1.5, 5.0]), [2.0, 7.0, 7.0])
    np.testing.assert_allclose(channel.evaluate([1.5, 5.0]), [7.0, 7.0])


def test_vertical_tangent_is_reported_not_divided() -> None:
    curve = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "fixed", "fixed", 0.0, 2.0, 90.0, 2.0),
            cv.MayaKey(10, 5.0, "fixed", "fixed", 0.0, 3.0, 0.0, 3.0),
        ],
        fps=24,
        weighted=True,
    )
    with np.errstate(divide="raise", invalid="raise"):
        channel = cv.to_houdini(curve)
    assert all(math.isfinite(k.out_slope) for k in channel.keys)
    report = cv.compare(curve, channel)
    assert "vertical_tangent" in _codes(report, 0)
    assert report.max_abs_error < 1e-6


def test_regressing_handle_is_reported() -> None:
    curve = demo_curves()[0]
    assert curve.regressing[1] and not curve.regressing[0]


def test_tangent_mismatch_names_the_key() -> None:
    curve = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "fixed", "fixed", 0.0, 2.0, 20.0, 2.0),
            cv.MayaKey(10, 5.0, "fixed", "fixed", 0.0, 3.0, 0.0, 3.0),
        ],
        fps=24,
        weighted=True,
    )
    channel = cv.to_houdini(curve)
    keys = list(channel.keys)
    keys[0] = cv.HoudiniKey(
        keys[0].frame,
        keys[0].value,
        keys[0].in_slope,
        keys[0].out_slope,
        keys[0].in_accel,
        2.0 * keys[0].out_accel,
    )
    report = cv.compare(curve, channel.replace(keys=keys))
    assert report.max_abs_error > 1e-3
    messages = [r.message for r in report.reasons if r.code == "tangent_mismatch"]
    assert messages and "frame 1" in messages[0] and "accel" in messages[0]


def test_infinity_modes_map_one_to_one() -> None:
    base = [cv.MayaKey(1, 0.0, "flat", "flat"), cv.MayaKey(11, 3.0, "flat", "flat")]
    pairs = {
        "constant": "hold",
        "linear": "slope",
        "cycle": "cycle",
        "cycle_relative": "cycleoffset",
        "oscillate": "oscillate",
    }
    for maya_mode, houdini_mode in pairs.items():
        channel = cv.to_houdini(
            cv.MayaCurve(base, fps=24, pre_infinity=maya_mode, post_infinity=maya_mode)
        )
        assert channel.before == houdini_mode and channel.after == houdini_mode
        back = cv.to_maya(channel)
        assert back.pre_infinity == maya_mode and back.post_infinity == maya_mode


@settings(max_examples=150, deadline=None)
@given(fixed_curves(weighted=True))
def test_to_maya_round_trip(curve: cv.MayaCurve) -> None:
    back = cv.to_maya(cv.to_houdini(curve))
    assert back.weighted
    for original, converted in zip(curve.keys, back.keys, strict=True):
        assert converted.frame == original.frame and converted.value == original.value
        assert converted.out_angle == pytest.approx(original.out_angle, rel=1e-9, abs=1e-9)
        assert converted.out_weight == pytest.approx(original.out_weight, rel=1e-9)
        assert converted.in_angle == pytest.approx(original.in_angle, rel=1e-9, abs=1e-9)


def test_to_maya_cubic_channel_is_non_weighted_and_exact() -> None:
    channel = cv.HoudiniChannel(
        [
            cv.HoudiniKey(1, 0.0, 0.0, 12.0, function="cubic()"),
            cv.HoudiniKey(13, 5.0, -6.0, 0.0, function="cubic()"),
            cv.HoudiniKey(25, 1.0),
        ],
        fps=24,
    )
    curve = cv.to_maya(channel)
    assert not curve.weighted
    frames = np.linspace(1, 25, 385)
    np.testing.assert_allclose(curve.evaluate(frames), channel.evaluate(frames), atol=1e-9)


def test_untied_value_is_reported_on_to_maya() -> None:
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 0.0), cv.HoudiniKey(10, 5.0, in_value=3.0), cv.HoudiniKey(20, 1.0)],
        fps=24,
    )
    curve = cv.to_maya(channel)
    assert any("untied" in w for w in curve.metadata["warnings"])


def test_report_json_and_table() -> None:
    curve = demo_curves()[0]
    report = cv.compare(curve, cv.to_houdini(curve))
    data = report.to_dict()
    assert data["segments"][3]["reasons"][0]["code"] == "stepnext_span"
    table = report.format_table()
    assert "stepnext_span" in table and "demo.weighted" in table


def test_one_key_expression_channel_has_a_reason() -> None:
    curve = cv.MayaCurve([cv.MayaKey(1, 0.0)], fps=24)
    channel = cv.HoudiniChannel([cv.HoudiniKey(1, 0.0, function="$FSTART")], fps=24)
    report = cv.compare(curve, channel)
    assert [r.code for r in report.reasons] == ["unevaluated_expression"]
    assert not report.within(1.0)


# -- values near the double range ---------------------------------------------------------


def _flat(frame: float, value: float) -> cv.MayaKey:
    return cv.MayaKey(frame, value, in_type="flat", out_type="flat")


def test_samples_that_overflow_are_not_compared() -> None:
    """Frames 1-11 rise from -1e308 to 1e308: 2e308 is beyond the largest double, so both
    packages give inf or NaN there.  That segment is not exact and the curve is within no
    tolerance; frames 21-31 (0 to 1) are compared as usual."""
    with np.errstate(over="ignore", invalid="ignore"):
        curve = cv.MayaCurve([_flat(1, -1e308), _flat(11, 1e308), _flat(21, 0.0), _flat(31, 1.0)])
        report = cv.compare(curve, cv.to_houdini(curve))
    first = report.segments[0]
    reasons = {r.code: r for r in first.reasons}
    assert "not_finite" in reasons and not first.exact
    # 16 samples a frame over frames 1-11 (the grid bridge.comparison_frames documents).
    assert "in Maya and" in reasons["not_finite"].message
    assert "of its 160 samples" in reasons["not_finite"].message
    assert report.segments[2].reasons == ()
    assert not report.within(math.inf)
    small = cv.MayaCurve([_flat(1, -1e300), _flat(11, 1e300), _flat(21, 0.0), _flat(31, 1.0)])
    assert "not_finite" not in [r.code for r in cv.compare(small, cv.to_houdini(small)).reasons]


def test_an_infinity_that_overflows_is_not_compared() -> None:
    """Cycle with offset from 0 to 1e308: the next cycle adds 1e308 to values up to 1e308,
    and 2e308 is beyond the largest double."""
    keys = [
        cv.MayaKey(1, 0.0, in_type="linear", out_type="linear"),
        cv.MayaKey(101, 1e308, in_type="linear", out_type="linear"),
    ]
    curve = cv.MayaCurve(keys, post_infinity="cycle_relative")
    with np.errstate(over="ignore", invalid="ignore"):
        report = cv.compare(curve, cv.to_houdini(curve))
    post = [s for s in report.segments if s.part == "post"]
    assert post and "not_finite" in [r.code for r in post[0].reasons]
    assert "in Maya" in next(r.message for r in post[0].reasons if r.code == "not_finite")
    assert all("not_finite" not in [r.code for r in s.reasons] for s in report.segments[:-1])


@pytest.mark.parametrize("last_function", ["sin($F)", "bezier()"])
@pytest.mark.parametrize("extrapolation", ["slope", "cycle", "oscillate"])
def test_a_gap_where_houdini_is_not_evaluated_is_no_overflow(
    extrapolation: str, last_function: str
) -> None:
    """Houdini values under an expression curveview does not evaluate are NaN by design
    (a gap): the reason is the expression, not an overflow.  So after an expression on the
    last key, and where a cycle folds the infinity into the gap."""
    channel = cv.HoudiniChannel(
        [
            cv.HoudiniKey(1, 0.0, function="$F * 2"),
            cv.HoudiniKey(10, 1.0),
            cv.HoudiniKey(20, 3.0, function=last_function),
        ],
        fps=24,
        before=extrapolation,
        after=extrapolation,
    )
    report = cv.compare(cv.to_maya(channel), channel)
    codes = [r.code for r in report.reasons]
    assert "unevaluated_expression" in codes
    assert "not_finite" not in codes
    assert not report.within(math.inf)


def test_pair_names_the_curve_that_cannot_be_converted() -> None:
    """A linear span from 1e308 to -1e308 has no finite slope: the key at frame 10 has no
    Houdini out-slope."""
    keys = [
        cv.MayaKey(f, v, in_type="linear", out_type="linear")
        for f, v in ((1, 0.0), (10, 1e308), (20, -1e308))
    ]
    for weighted, rule in itertools.product((False, True), ("default_accel", "seed")):
        curve = cv.MayaCurve(keys, name="arm.tx", weighted=weighted)
        with (
            np.errstate(over="ignore", invalid="ignore"),
            pytest.raises(ConversionError) as caught,
        ):
            pair(curve, rule)  # type: ignore[arg-type]
        message = str(caught.value)
        assert message.startswith("arm.tx cannot be converted to Houdini: key at frame 10:")
        assert "np.float64" not in message  # numbers as a user reads them
        assert isinstance(caught.value, ValueError)
