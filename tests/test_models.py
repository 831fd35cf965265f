"""MayaKey / MayaCurve / HoudiniKey / HoudiniChannel: validation and evaluation rules."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import curveview as cv
from curveview.bridge import ConversionError, pair
from curveview.maya import KeyArrays


@pytest.mark.parametrize(
    ("make", "fragment"),
    [
        (lambda: cv.MayaKey(1, 0.0, "fixed", "fixed", 10.0, -1.0), "in_weight"),
        (lambda: cv.MayaKey(1, 0.0, out_weight=-0.1), "out_weight"),
        (lambda: cv.MayaKey(float("nan"), 0.0), "frame"),
        (lambda: cv.MayaKey(1, float("inf")), "value"),
        (lambda: cv.MayaKey(1, 0.0, in_angle=float("nan")), "in_angle"),
        (lambda: cv.MayaKey(1, 0.0, in_angle=120.0), "in_angle"),
        (lambda: cv.MayaKey(1, 0.0, "bogus"), "in tangent type"),
        (lambda: cv.MayaKey(1, 0.0, "auto", "smooth"), "out tangent type"),
        (lambda: cv.MayaCurve([cv.MayaKey(1, 0)], fps=0), "fps"),
        (lambda: cv.MayaCurve([cv.MayaKey(1, 0)], fps=-24), "fps"),
        (lambda: cv.MayaCurve([cv.MayaKey(1, 0)], fps=float("nan")), "fps"),
        (lambda: cv.MayaCurve([cv.MayaKey(5, 0), cv.MayaKey(2, 1)]), "out of time order"),
        (lambda: cv.MayaCurve([cv.MayaKey(5, 0), cv.MayaKey(5, 1)]), "out of time order"),
        (lambda: cv.MayaCurve([cv.MayaKey(1, 0)], pre_infinity="repeat"), "pre infinity"),
        (lambda: cv.MayaCurve([cv.MayaKey(1, 0)], post_infinity="bounce"), "post infinity"),
        (lambda: cv.HoudiniKey(1, 0.0, 0.0, 0.0, -1.0, 1.0), "in_accel"),
        (lambda: cv.HoudiniKey(1, 0.0, 0.0, 0.0, 1.0, -2.0), "out_accel"),
        (lambda: cv.HoudiniKey(1, 0.0, float("inf"), 0.0), "in_slope"),
        (lambda: cv.HoudiniKey(1, float("nan")), "value"),
        (
            lambda: cv.HoudiniChannel([cv.HoudiniKey(3, 0), cv.HoudiniKey(1, 0)]),
            "out of time order",
        ),
        (lambda: cv.HoudiniChannel([cv.HoudiniKey(1, 0)], fps=0), "fps"),
        (lambda: cv.HoudiniChannel([cv.HoudiniKey(1, 0)], before="wrap"), "before extrapolation"),
    ],
)
def test_bad_values_raise_value_error_naming_them(make, fragment: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=fragment):
        make()


#: Two frames a double tells apart (1.001e15 and the next-but-one double after it) whose
#: times in seconds, (F - 1) / 23.976, are the same double.
FAR_FRAMES = (1001000000000000.0, 1001000000000000.125)


def test_frames_whose_seconds_meet_make_no_channel() -> None:
    """Found by probing the window with extreme files: such a channel evaluated 0/0 in the
    span kernel, and an IndexError escaped to the window and the CLI."""
    f0, f1 = FAR_FRAMES
    assert f0 < f1 and (f0 - 1.0) / 23.976 == (f1 - 1.0) / 23.976  # the premise, in plain floats
    keys = [cv.HoudiniKey(f0, 0.0), cv.HoudiniKey(f1, 1.0)]
    with pytest.raises(ValueError, match=r"keys 0 and 1 .* fall on the same time"):
        cv.HoudiniChannel(keys, fps=23.976)
    # The Maya curve is valid (Maya counts frames), but it has no Houdini channel.
    curve = cv.MayaCurve([cv.MayaKey(f0, 0.0), cv.MayaKey(f1, 1.0)], fps=23.976, name="far")
    with pytest.raises(ConversionError, match=r"^far cannot be converted to Houdini: .*same time"):
        pair(curve)


def test_vertical_tangent_is_allowed_in_the_model() -> None:
    curve = cv.MayaCurve(
        [cv.MayaKey(0, 0.0, "fixed", "fixed", 90.0, 1.0, -90.0, 1.0), cv.MayaKey(10, 1.0)],
        fps=24,
        weighted=True,
    )
    assert np.all(np.isfinite(curve.evaluate(np.linspace(0, 10, 50))))


def test_key_value_rule_and_hold_outside() -> None:
    curve = cv.MayaCurve([cv.MayaKey(2, 1.0), cv.MayaKey(8, 3.0), cv.MayaKey(12, -1.0)], fps=24)
    np.testing.assert_array_equal(
        curve.evaluate([-100.0, 2.0, 8.0, 12.0, 500.0]), [1.0, 1.0, 3.0, -1.0, -1.0]
    )


def test_scalar_and_shape() -> None:
    curve = cv.MayaCurve([cv.MayaKey(0, 0.0), cv.MayaKey(10, 1.0)], fps=24)
    assert curve.evaluate(5.0).shape == ()
    assert curve.evaluate(np.zeros((3, 4))).shape == (3, 4)


def test_unsorted_samples_equal_sorted() -> None:
    curve = cv.MayaCurve(
        [cv.MayaKey(0, 0.0), cv.MayaKey(10, 5.0, "spline", "spline"), cv.MayaKey(20, 1.0)],
        fps=24,
        weighted=True,
    )
    frames = np.random.default_rng(3).uniform(-5, 25, 1000)
    order = np.argsort(frames)
    np.testing.assert_array_equal(curve.evaluate(frames)[order], curve.evaluate(frames[order]))


def _hermite(
    v0: float, v1: float, m0: float, m1: float, length: float, u: np.ndarray
) -> np.ndarray:
    s = u / length
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    return h00 * v0 + h10 * length * m0 + h01 * v1 + h11 * length * m1


def test_houdini_bezier_with_default_accels_is_the_hermite() -> None:
    fps = 30.0
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 2.0, 0.0, 12.0), cv.HoudiniKey(31, -1.0, -4.0, 0.0)], fps=fps
    )
    t = np.linspace(0, 1.0, 101)
    want = _hermite(2.0, -1.0, 12.0, -4.0, 1.0, t)
    np.testing.assert_allclose(channel.evaluate_seconds(t[:-1]), want[:-1], atol=1e-12)


def test_houdini_bezier_handles_from_accel() -> None:
    # P1 = P0 + A0 (1, S0)/sqrt(1+S0²): check the curve passes the Bezier point at u = 1/2.
    s0, a0, s1, a1 = 2.0, 0.4, -1.0, 0.2
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 0.0, 0.0, s0, 0.1, a0), cv.HoudiniKey(25, 1.0, s1, 0.0, a1, 0.1)], fps=24
    )
    p0, p3 = np.array([0.0, 0.0]), np.array([1.0, 1.0])
    p1 = p0 + a0 * np.array([1.0, s0]) / math.sqrt(1 + s0**2)
    p2 = p3 - a1 * np.array([1.0, s1]) / math.sqrt(1 + s1**2)
    for u in (0.1, 0.5, 0.83):
        point = (1 - u) ** 3 * p0 + 3 * (1 - u) ** 2 * u * p1 + 3 * (1 - u) * u**2 * p2 + u**3 * p3
        assert float(channel.evaluate_seconds(point[0])) == pytest.approx(point[1], abs=1e-12)


def test_houdini_functions_and_gaps() -> None:
    keys = [
        cv.HoudiniKey(1, 1.0, function="constant()"),
        cv.HoudiniKey(11, 2.0, function="linear()"),
        cv.HoudiniKey(21, 4.0, 0.0, 3.0, function="cubic()"),
        cv.HoudiniKey(31, 0.0, function="qlinear()"),
        cv.HoudiniKey(41, 5.0, function="ease()"),
        cv.HoudiniKey(51, 1.0),
    ]
    channel = cv.HoudiniChannel(keys, fps=10, name="obj/geo1/tx")
    assert len(channel.warnings) == 1 and "qlinear()" in channel.warnings[0]
    with pytest.warns(cv.UnevaluatedExpressionWarning, match="qlinear"):
        values = channel.evaluate([5.0, 16.0, 35.0, 46.0, 51.0, 60.0])
    assert values[0] == 1.0
    assert values[1] == pytest.approx(3.0)
    assert math.isnan(values[2])
    assert values[3] == pytest.approx(_hermite(5.0, 1.0, 0.0, 0.0, 1.0, np.array([0.5]))[0])
    assert values[4] == 1.0 and values[5] == 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cubic = channel.evaluate(np.array([26.0]))
    assert cubic[0] == pytest.approx(_hermite(4.0, 0.0, 3.0, 0.0, 1.0, np.array([0.5]))[0])


def test_houdini_time_is_frame_minus_one() -> None:
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 0.0, function="linear()"), cv.HoudiniKey(25, 24.0)], fps=24
    )
    assert float(channel.evaluate(13.0)) == pytest.approx(12.0)
    assert float(channel.evaluate_seconds(0.5)) == pytest.approx(12.0)


def test_houdini_slope_extrapolation() -> None:
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 0.0, 2.0, 2.0, function="linear()"), cv.HoudiniKey(25, 2.0, 2.0, 3.0)],
        fps=24,
        before="slope",
        after="slope",
    )
    assert float(channel.evaluate_seconds(-1.0)) == pytest.approx(-2.0)
    assert float(channel.evaluate_seconds(2.0)) == pytest.approx(5.0)


def test_maya_cycle_relative_offsets() -> None:
    curve = cv.MayaCurve(
        [cv.MayaKey(0, 0.0, "linear", "linear"), cv.MayaKey(24, 2.0, "linear", "linear")],
        fps=24,
        pre_infinity="cycle_relative",
        post_infinity="cycle_relative",
    )
    np.testing.assert_allclose(curve.evaluate([36.0, 60.0, -12.0]), [3.0, 5.0, -1.0], atol=1e-12)


def test_resolved_tangents_report_angle_and_weight() -> None:
    curve = cv.MayaCurve(
        [cv.MayaKey(0, 0.0, "fixed", "fixed", 30.0, 2.0, 30.0, 2.0), cv.MayaKey(12, 1.0)],
        fps=24,
        weighted=True,
    )
    tan = curve.tangents
    assert tan.out_angle[0] == pytest.approx(30.0)
    assert tan.out_weight[0] == pytest.approx(2.0)
    assert tan.out_x[0] == pytest.approx(3 * 2.0 * math.cos(math.radians(30)) / 24)
    assert tan.out_y[0] == pytest.approx(3 * 2.0 * math.sin(math.radians(30)))


@pytest.mark.parametrize("weight", [0.0, -0.0])
def test_a_zero_weight_keeps_its_angle(weight: float) -> None:
    """A fixed tangent of weight 0 has no direction to resolve: it reports the angle it was given.

    The handle sits on the key, so evaluation does not depend on the angle;
    its vector (0, 0) used to report 0° (and -180°, outside Maya's range, for
    a weight of -0.0), and an edit keeping the angle then failed.
    """
    keys = [
        cv.MayaKey(0, 0.0, "fixed", "fixed", 30.0, 2.0, 26.5, weight),
        cv.MayaKey(12, 1.0, "fixed", "fixed", -40.0, weight, 10.0, 1.0),
    ]
    curve = cv.MayaCurve(keys, fps=24, weighted=True)
    tan = curve.tangents
    assert tan.out_angle[0] == 26.5 and tan.in_angle[1] == -40.0
    assert tan.out_weight[0] == 0.0 and tan.in_weight[1] == 0.0
    assert tan.out_x[0] == 0.0 and tan.out_y[0] == 0.0
    assert tan.in_angle[0] == pytest.approx(30.0) and tan.out_angle[1] == pytest.approx(10.0)
    # Both handles on their keys: a straight line in value over a cubic in time.
    frames = np.linspace(0.0, 12.0, 7)
    values = curve.evaluate(frames)
    assert values[0] == 0.0 and values[-1] == 1.0 and np.all(np.diff(values) >= 0.0)


def test_expression_on_the_last_key_is_a_gap_from_there() -> None:
    channel = cv.HoudiniChannel(
        [cv.HoudiniKey(1, 0.0, function="linear()"), cv.HoudiniKey(11, 5.0, function="$FEND+1")],
        fps=24,
    )
    with pytest.warns(cv.UnevaluatedExpressionWarning, match=r"\$FEND\+1"):
        values = channel.evaluate([6.0, 11.0, 20.0])
    assert values[0] == pytest.approx(2.5)
    assert math.isnan(values[1]) and math.isnan(values[2])


def test_one_key_expression_channel_is_a_gap_everywhere() -> None:
    channel = cv.HoudiniChannel([cv.HoudiniKey(1, 3.0, function="$FSTART")], fps=24)
    with pytest.warns(cv.UnevaluatedExpressionWarning):
        assert np.isnan(channel.evaluate([-5.0, 1.0, 9.0])).all()


def _arrays_of(keys: list[cv.MayaKey]) -> KeyArrays:
    return KeyArrays.from_keys(keys)


def test_from_arrays_equals_the_key_built_curve() -> None:
    keys = [
        cv.MayaKey(1, 0.0, "fixed", "fixed", 10.0, 2.0, 20.0, 3.0),
        cv.MayaKey(7.5, 4.0, "auto", "step"),
        cv.MayaKey(12, -1.0, "spline", "linear", out_angle=-30.0),
    ]
    built = cv.MayaCurve(keys, fps=30, weighted=True, post_infinity="cycle", name="n.a")
    lazy = cv.MayaCurve.from_arrays(
        _arrays_of(keys), fps=30, weighted=True, post_infinity="cycle", name="n.a"
    )
    assert lazy == built and built == lazy
    assert list(lazy.keys) == keys and lazy.keys[1] == keys[1]
    assert list(lazy.keys[1:]) == keys[1:]
    frames = np.linspace(-5, 40, 451)
    np.testing.assert_array_equal(lazy.evaluate(frames), built.evaluate(frames))
    np.testing.assert_array_equal(lazy.tangents.out_angle, built.tangents.out_angle)
    assert lazy.replace(keys=lazy.keys[:2]).keys == keys[:2]


@pytest.mark.parametrize(
    ("field", "index", "bad", "fragment"),
    [
        ("values", 1, np.nan, "value must be finite"),
        ("frames", 2, np.inf, "frame must be finite"),
        ("in_weights", 0, -1.0, "in_weight"),
        ("out_angles", 1, 95.0, "out_angle"),
        ("frames", 2, 0.5, "out of time order"),
    ],
)
def test_from_arrays_names_the_bad_key(field: str, index: int, bad: float, fragment: str) -> None:
    arrays = _arrays_of([cv.MayaKey(1, 0.0), cv.MayaKey(2, 1.0), cv.MayaKey(3, 2.0)])
    getattr(arrays, field)[index] = bad
    with pytest.raises(ValueError, match=fragment):
        cv.MayaCurve.from_arrays(arrays, name="bad.curve")


def test_with_keys_moves_each_keys_file_flags_with_it() -> None:
    """Per-key metadata follows its key through an insertion and a deletion; a new key gets Maya's defaults."""
    keys = [cv.MayaKey(f, 0.0) for f in (1.0, 10.0, 20.0)]
    curve = cv.MayaCurve(
        keys,
        metadata={
            "tangents_locked": [False, True, None],
            "weights_locked": [True, False, False],
            "breakdown": [False, True, False],
            "tangent_words": {"in": {"2": "slow"}, "out": {0: "fast", 1: "global"}},
            "units": "cm",
        },
    )
    new = cv.MayaKey(15.0, 0.0)
    inserted = curve.with_keys([keys[0], keys[1], new, keys[2]], [0, 1, None, 2])
    meta = inserted.metadata
    assert meta["tangents_locked"] == [False, True, True, None]
    assert meta["weights_locked"] == [True, False, False, False]
    assert meta["breakdown"] == [False, True, False, False]
    assert meta["tangent_words"] == {"in": {3: "slow"}, "out": {0: "fast", 1: "global"}}
    assert meta["units"] == "cm"
    assert inserted.frames.tolist() == [1.0, 10.0, 15.0, 20.0]
    deleted = curve.with_keys([keys[0], keys[2]], [0, 2])
    assert deleted.metadata["tangents_locked"] == [False, None]
    assert deleted.metadata["breakdown"] == [False, False]
    assert deleted.metadata["tangent_words"] == {"in": {1: "slow"}, "out": {0: "fast"}}
    only_middle = curve.with_keys([keys[1]], [1])
    assert only_middle.metadata["tangent_words"] == {"out": {0: "global"}}
    assert curve.metadata["tangents_locked"] == [False, True, None]  # the original is untouched
    with pytest.raises(ValueError, match="origins for"):
        curve.with_keys([keys[0]], [0, 1])
    with pytest.raises(ValueError, match="outside"):
        curve.with_keys([keys[0]], [3])


def test_tangents_set_by_hand_lose_their_automatic_flags_only() -> None:
    key = cv.HoudiniKey(
        1.0,
        0.0,
        1.0,
        1.0,
        metadata={
            "chn_options": ["untie", "ia", "oa", "autoslope", "ai", "ao"],
            "auto": "mMv",
            "tie": "a",
        },
    )
    manual = cv.houdini.tangents_set_by_hand(key)
    assert manual.metadata == {"chn_options": ["untie", "ia", "oa"], "auto": "v", "tie": "a"}
    assert key.metadata["auto"] == "mMv"  # the original is untouched
    assert cv.houdini.tangents_set_by_hand(manual) is manual
    only_auto = cv.HoudiniKey(1.0, 0.0, metadata={"auto": "mMaA"})
    assert cv.houdini.tangents_set_by_hand(only_auto).metadata == {}


@pytest.mark.parametrize(
    ("metadata", "automatic"),
    [
        ({"chn_options": ["autoslope", "ai", "ao"]}, True),
        ({"chn_options": ["untie", "ao"]}, True),
        ({"auto": "mM"}, True),
        ({"auto": "A"}, True),
        ({}, False),
        ({"chn_options": ["untie", "is", "os"]}, False),
        ({"auto": "v"}, False),  # tied values are not tangents
        ({"chn_options": [["autoslope"], 3]}, False),  # a hand-edited document's odd words
    ],
)
def test_automatic_in_file_reads_either_formats_marks(
    metadata: dict[str, object], automatic: bool
) -> None:
    key = cv.HoudiniKey(1.0, 0.0, metadata=metadata)
    assert cv.houdini.automatic_in_file(key) is automatic
    # What tangents_set_by_hand leaves is never automatic.
    assert cv.houdini.automatic_in_file(cv.houdini.tangents_set_by_hand(key)) is False


def test_tangents_set_by_hand_survive_odd_option_words() -> None:
    """Options from a hand-edited JSON document may hold anything: only the automatic words go."""
    key = cv.HoudiniKey(1.0, 0.0, metadata={"chn_options": [["x"], "autoslope", 3, "ai"]})
    assert cv.houdini.tangents_set_by_hand(key).metadata == {"chn_options": [["x"], 3]}
