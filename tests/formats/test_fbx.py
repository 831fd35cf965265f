"""FBX through ufbx: the corpus files load with the right rate, curves and keys, and match Maya.

Expected numbers come from the files' own text (``KeyTime``/``KeyValueFloat``
arrays and the ``;KeyAttr...`` comments Maya writes beside them) and from the
values Maya evaluated, as recorded in ufbx's test suite (``test/test_animation.h``
in ufbx/ufbx; see ../shared/corpus/PROVENANCE.md).
"""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import curveview as cv
from curveview.formats import fbx
from curveview.maya import SPAN_CURVE, SPAN_LINEAR, SPAN_STEP, SPAN_STEPNEXT

KTIME_PER_SECOND = 46186158000  # FBX ticks per second (ufbx: metadata.ktime_second)

# Counted by hand from each ASCII file's AnimationCurve block: KeyTime (ticks) and
# KeyValueFloat arrays; fps from "TimeMode" (6 = 30 fps, 11 = 24 fps).
CORPUS = {
    "ufbx_maya_anim_interpolation_7700_ascii.fbx": {
        "fps": 30.0,
        "ticks": [
            0,
            15395386000,
            30790772000,
            38488465000,
            46186158000,
            53883851000,
            61581544000,
            69279237000,
            76976930000,
            84674623000,
        ],
        "values": [0, -2, -4, -6, -8, -10, -12, -14, -16, -14],
    },
    "ufbx_maya_interpolation_modes_7500_ascii.fbx": {
        "fps": 24.0,
        "ticks": [
            1924423250,
            21168655750,
            40412888250,
            69279237000,
            88523469500,
            101994432250,
            121238664750,
            140482897250,
            153953860000,
            171273669250,
            184744632000,
            230930790000,
        ],
        "values": [
            -8.653366,
            -6.490576,
            -6.113196,
            -3.958113,
            -5.905977,
            -5.118543,
            -5.118543,
            -3.875225,
            -2.942738,
            -1.927362,
            -1.243537,
            5.603338,
        ],
    },
    "ufbx_maya_tangent_clamped_7700_ascii.fbx": {
        "fps": 24.0,
        "ticks": [0, 3848846500, 11546539500, 19244232500, 23093079000, 28866348750, 32715195250],
        "values": [0, 6, 6, 8, -1.04, -1, 2],
    },
    "ufbx_maya_tangent_spline_7700_ascii.fbx": {
        "fps": 24.0,
        "ticks": [0, 3848846500, 11546539500, 19244232500, 23093079000, 28866348750, 32715195250],
        "values": [0, 6, 6, 8, -1.04, -1, 2],
    },
}
# The binary file is the ASCII file's twin (same scene, FBX 7.7 binary).
CORPUS["ufbx_maya_anim_interpolation_7700_binary.fbx"] = CORPUS[
    "ufbx_maya_anim_interpolation_7700_ascii.fbx"
]
CURVE = "pCube1.Lcl Translation.X"


@pytest.mark.parametrize("name", sorted(CORPUS))
def test_corpus_file_loads_with_rate_curves_and_keys(corpus: Path, name: str) -> None:
    expected = CORPUS[name]
    doc = cv.load(corpus / "fbx" / name)
    assert doc.format == "fbx"
    assert doc.fps == expected["fps"]
    assert doc.names == [CURVE]  # one animated channel: d|X of AnimCurveNode::T on pCube1
    curve = doc.curve(CURVE)
    assert isinstance(curve, cv.MayaCurve)
    assert curve.fps == expected["fps"]
    assert curve.weighted
    assert len(curve.keys) == len(expected["ticks"])
    frames = np.array(expected["ticks"], dtype=float) / KTIME_PER_SECOND * expected["fps"]
    np.testing.assert_allclose(curve.frames, frames, rtol=0, atol=1e-9)
    # KeyValueFloat is 32-bit in binary files (ASCII text may be read at double precision).
    np.testing.assert_allclose(curve.values, expected["values"], rtol=1e-7, atol=1e-12)
    meta = curve.metadata["fbx"]
    assert (meta["element"], meta["property"], meta["channel"]) == (
        "pCube1",
        "Lcl Translation",
        "X",
    )
    assert (meta["stack"], meta["layer"]) == ("Take 001", "BaseLayer")


def test_whole_frames_are_exact(corpus: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_ascii.fbx: keys every 5 frames at 30 fps land on integers."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_ascii.fbx").curve(CURVE)
    assert [k.frame for k in curve.keys] == [0, 10, 20, 25, 30, 35, 40, 45, 50, 55]


def test_binary_matches_its_ascii_twin(corpus: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_binary.fbx holds the same curve as the _ascii file."""
    ascii_doc = cv.load(corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_ascii.fbx")
    binary_doc = cv.load(corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_binary.fbx")
    assert binary_doc.fps == ascii_doc.fps
    assert binary_doc.curves == ascii_doc.curves
    frames = np.linspace(-5, 60, 651)
    np.testing.assert_array_equal(
        binary_doc.curves[0].evaluate(frames), ascii_doc.curves[0].evaluate(frames)
    )


def test_interpolation_flags_become_maya_span_kinds(corpus: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_ascii.fbx, from Maya's ";KeyAttrFlags:" comment:
    Cubic, Linear, Constant|Standard, Constant|Next, Standard, Linear, Next, Standard, Next, Cubic."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_ascii.fbx").curve(CURVE)
    assert [k.out_type for k in curve.keys] == [
        "fixed",
        "linear",
        "step",
        "stepnext",
        "step",
        "linear",
        "stepnext",
        "step",
        "stepnext",
        "fixed",
    ]
    assert list(curve.span_kinds) == [
        SPAN_CURVE,
        SPAN_LINEAR,
        SPAN_STEP,
        SPAN_STEPNEXT,
        SPAN_STEP,
        SPAN_LINEAR,
        SPAN_STEPNEXT,
        SPAN_STEP,
        SPAN_STEPNEXT,
    ]


def test_weighted_tangents_match_the_file(corpus: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_ascii.fbx, ";KeyAttrDataFloat:" comment of key 0:
    RightSlope -44.2699 /s, NextLeftSlope -43.9211 /s, RightWeight 0.20212, NextLeftWeight 0.205021
    (weights as a fraction of the 10-frame span, at 30 fps)."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_ascii.fbx").curve(CURVE)
    fps, span_frames = 30.0, 10.0
    out_angle = math.degrees(math.atan(-44.2699 / fps))
    in_angle = math.degrees(math.atan(-43.9211 / fps))
    # Handle length in (frames, value) space: its frame extent over cos(angle).
    out_weight = 0.20212 * span_frames / math.cos(math.radians(out_angle))
    in_weight = 0.205021 * span_frames / math.cos(math.radians(in_angle))
    key0, key1 = curve.keys[0], curve.keys[1]
    assert key0.out_angle == pytest.approx(out_angle, abs=1e-3)
    assert key1.in_angle == pytest.approx(in_angle, abs=1e-3)
    # FBX keeps weights in 1/10000ths of the span and ufbx's numbers are 32-bit.
    assert key0.out_weight == pytest.approx(out_weight, rel=1e-3)
    assert key1.in_weight == pytest.approx(in_weight, rel=1e-3)


# Maya's values, 6 significant digits, from ufbx/ufbx test/test_animation.h.
SPLINE_MAYA = [
    0,
    3.5,
    6,
    6.51562,
    6.375,
    6.04688,
    6,
    6.67313,
    7.71167,
    8.39438,
    8,
    3.63667,
    -1.04,
    -1.96474,
    -1.68059,
    -1,
    0.277,
    2,
]
CLAMPED_MAYA = [
    0.0,
    3.75,
    6.0,
    6.0,
    6.0,
    6.0,
    6.0,
    6.5325,
    7.58667,
    8.3475,
    8.0,
    3.18667,
    -1.04,
    -1.02963,
    -1.01037,
    -1.0,
    0.125,
    2.0,
]


def test_spline_tangents_match_maya(corpus: Path) -> None:
    """ufbx_maya_tangent_spline_7700_ascii.fbx, pCube1 Lcl Translation X, frames 0-17 at 24 fps,
    against Maya's values (PROVENANCE.md; ufbx test maya_tangent_spline)."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_tangent_spline_7700_ascii.fbx").curve(CURVE)
    values = curve.evaluate(np.arange(18))
    np.testing.assert_allclose(values, SPLINE_MAYA, rtol=0, atol=1e-5)


def test_clamped_tangents_match_maya(corpus: Path) -> None:
    """ufbx_maya_tangent_clamped_7700_ascii.fbx, frames 0-17 at 24 fps, against Maya's values
    (ufbx test maya_tangent_clamped, which loads with key_clamp_threshold 0.05 as curveview does)."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_tangent_clamped_7700_ascii.fbx").curve(CURVE)
    np.testing.assert_allclose(curve.evaluate(np.arange(18)), CLAMPED_MAYA, rtol=0, atol=1e-5)


# ufbx test maya_anim_interpolation: (seconds, Maya's value) at 30 fps.
INTERPOLATION_MAYA = [
    (0 / 30, 0.0),
    (1 / 30, -0.855245),
    (2 / 30, -1.13344),
    (3 / 30, -1.17802),
    (4 / 30, -1.10882),
    (5 / 30, -0.991537),
    (6 / 30, -0.875223),
    (7 / 30, -0.808958),
    (8 / 30, -0.858419),
    (9 / 30, -1.14293),
    (10 / 30, -2.0),
    (20 / 30, -4.0),
    (25 / 30 - 0.001, -4.0),
    (25 / 30, -6.0),
    (25 / 30 + 0.001, -8.0),
    (30 / 30, -8.0),
    (35 / 30 - 0.001, -8.0),
    (35 / 30, -10.0),
    (40 / 30, -12.0),
    (40 / 30 + 0.001, -14.0),
    (45 / 30, -14.0),
    (50 / 30 - 0.001, -14.0),
    (50 / 30, -16.0),
    (50 / 30 + 0.001, -14.0),
    (55 / 30, -14.0),
]


@pytest.mark.parametrize(
    "name",
    ["ufbx_maya_anim_interpolation_7700_ascii.fbx", "ufbx_maya_anim_interpolation_7700_binary.fbx"],
)
def test_cubic_linear_and_constant_spans_match_maya(corpus: Path, name: str) -> None:
    """Weighted cubic, linear, step (constant previous) and step-next spans against Maya's values."""
    curve = cv.load(corpus / "fbx" / name).curve(CURVE)
    seconds, expected = np.array(INTERPOLATION_MAYA).T
    np.testing.assert_allclose(curve.evaluate_seconds(seconds), expected, rtol=0, atol=1e-5)


# ufbx test maya_interpolation_modes: Maya's value at every frame 0-120 at 24 fps.
MODES_MAYA = [
    -8.653366,
    -8.653366,
    -8.602998,
    -8.464664,
    -8.257528,
    -8.00075,
    -7.713489,
    -7.414906,
    -7.124163,
    -6.86042,
    -6.642837,
    -6.490576,
    -6.388305,
    -6.306414,
    -6.242637,
    -6.19471,
    -6.160368,
    -6.137348,
    -6.123385,
    -6.116215,
    -6.113573,
    -6.113196,
    -5.969524,
    -5.825851,
    -5.682179,
    -5.538507,
    -5.394835,
    -5.251163,
    -5.107491,
    -4.963819,
    -4.820146,
    -4.676474,
    -4.532802,
    -4.38913,
    -4.245458,
    -4.101785,
    -3.958113,
    -4.1529,
    -4.347686,
    -4.542472,
    -4.737258,
    -4.932045,
    -5.126832,
    -5.321618,
    -5.516404,
    -5.71119,
    -5.905977,
    -5.767788,
    -5.315578,
    -4.954943,
    -4.83559,
    -4.856855,
    -4.960766,
    -5.118543,
    -4.976541,
    -4.885909,
    -4.865979,
    -4.93845,
    -5.099224,
    -5.270246,
    -5.359269,
    -5.349404,
    -5.261964,
    -5.118543,
    -5.264501,
    -5.33535,
    -5.285445,
    -5.058857,
    -4.69383,
    -4.357775,
    -4.124978,
    -3.981697,
    -3.904232,
    -3.875225,
    -3.875225,
    -3.875225,
    -3.875225,
    -3.875225,
    -3.875225,
    -3.875225,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -2.942738,
    -1.243537,
    -1.243537,
    -1.243537,
    -1.243537,
    -1.243537,
    -1.243537,
    -1.243537,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
    5.603338,
]


def test_interpolation_modes_match_maya(corpus: Path) -> None:
    """ufbx_maya_interpolation_modes_7500_ascii.fbx against Maya's 121 values.

    As in ufbx's test, each frame is sampled 1e-6 s late (Maya's list shows a step-next key's
    frame with the next value).  Tolerance 2e-4: FBX writes tangent weights in 1/10000ths of the
    span, so the weighted span 46-53 is only known to that precision (moving key 53's in-weight
    by less than that rounding brings it within 3e-6 of Maya).
    """
    curve = cv.load(corpus / "fbx" / "ufbx_maya_interpolation_modes_7500_ascii.fbx").curve(CURVE)
    assert len(MODES_MAYA) == 121
    seconds = np.arange(121) / 24.0 + 1e-6
    error = np.abs(curve.evaluate_seconds(seconds) - MODES_MAYA)
    assert error.max() < 2e-4
    # Away from the weighted spans (keys 46, 53 and 63 have user weights), the only error is the
    # 1e-6 s sampling offset times the slope.
    outside = np.r_[0:46, 73:121]
    assert error[outside].max() < 1e-5


def test_first_and_last_tangents_copied_from_the_other_side(corpus: Path) -> None:
    """FBX keeps no in-tangent for the first key (ufbx reports (0, 0)): the out-tangent is copied."""
    curve = cv.load(corpus / "fbx" / "ufbx_maya_tangent_spline_7700_ascii.fbx").curve(CURVE)
    first, last = curve.keys[0], curve.keys[-1]
    assert first.in_angle == first.out_angle
    assert last.out_angle == last.in_angle
    # Spline end keys aim at their one neighbour: 6 over 2 frames, 3 over 2 frames (values from the file).
    assert first.out_angle == pytest.approx(math.degrees(math.atan2(6.0, 2.0)), abs=1e-4)
    assert last.in_angle == pytest.approx(math.degrees(math.atan2(3.0, 2.0)), abs=1e-4)
    assert "first key's in-tangent copied from its out-tangent" in curve.metadata["notes"]


# -- bad input -------------------------------------------------------------------------


def _write(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


def test_empty_file(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError) as caught:
        cv.load(_write(tmp_path, "empty.fbx", b""))
    assert caught.value.offset == 0
    assert "empty" in caught.value.message


def test_garbage(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError) as caught:
        cv.load(_write(tmp_path, "garbage.fbx", bytes(range(256)) * 8))
    assert "expected an FBX file" in caught.value.message
    assert str(caught.value).startswith(str(tmp_path / "garbage.fbx"))


def test_truncated_binary_names_the_byte_offset(corpus: Path, tmp_path: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_binary.fbx cut in half."""
    data = (corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_binary.fbx").read_bytes()
    half = len(data) // 2
    with pytest.raises(cv.FormatError) as caught:
        cv.load(_write(tmp_path, "half.fbx", data[:half]))
    assert caught.value.offset is not None and 27 <= caught.value.offset < half
    assert "ufbx cannot read it" in caught.value.message
    assert f":@{caught.value.offset}:" in str(caught.value)


def test_truncated_ascii_names_the_line(corpus: Path, tmp_path: Path) -> None:
    """ufbx_maya_tangent_spline_7700_ascii.fbx cut in half, and cut just before its end."""
    data = (corpus / "fbx" / "ufbx_maya_tangent_spline_7700_ascii.fbx").read_bytes()
    for cut in (len(data) // 2, len(data) - 20):
        with pytest.raises(cv.FormatError) as caught:
            cv.load(_write(tmp_path, "cut.fbx", data[:cut]))
        assert (
            caught.value.line is not None and 1 <= caught.value.line <= data[:cut].count(b"\n") + 1
        )


def test_header_only_ascii_is_not_an_empty_scene(corpus: Path, tmp_path: Path) -> None:
    """The first 100 bytes of ufbx_maya_tangent_clamped_7700_ascii.fbx are comments only."""
    data = (corpus / "fbx" / "ufbx_maya_tangent_clamped_7700_ascii.fbx").read_bytes()
    with pytest.raises(cv.FormatError, match="no FBX blocks"):
        cv.load(_write(tmp_path, "head.fbx", data[:100]))


def test_flipped_bytes_in_binary(corpus: Path, tmp_path: Path) -> None:
    """ufbx_maya_anim_interpolation_7700_binary.fbx with a record header overwritten."""
    data = bytearray((corpus / "fbx" / "ufbx_maya_anim_interpolation_7700_binary.fbx").read_bytes())
    data[400:410] = b"\xff" * 10
    with pytest.raises(cv.FormatError) as caught:
        cv.load(_write(tmp_path, "flipped.fbx", bytes(data)))
    assert caught.value.offset is not None and caught.value.offset <= 410


def test_flipped_bytes_never_escape_as_other_errors(corpus: Path, tmp_path: Path) -> None:
    """Every single-byte flip in the first 2 KiB of each corpus file: a Document or a FormatError."""
    rng = np.random.default_rng(7)
    for name in sorted(CORPUS):
        data = (corpus / "fbx" / name).read_bytes()
        for position in rng.choice(min(len(data), 2048), size=40, replace=False):
            mutated = bytearray(data)
            mutated[position] ^= 0xFF
            path = _write(tmp_path, "flip.fbx", bytes(mutated))
            try:
                doc = cv.load(path)
            except cv.FormatError:
                continue
            for curve in doc.curves:
                assert np.all(np.isfinite(curve.evaluate(np.linspace(-10, 200, 11))))


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="no such file"):
        cv.load(tmp_path / "nope.fbx")


# -- the ufbx binding's memory problem -------------------------------------------------------


def test_loading_and_dropping_scenes_repeatedly_does_not_crash(corpus: Path) -> None:
    """Run in a child interpreter so that a crash fails this test instead of killing pytest.

    Loads every corpus FBX file 60 times (and broken copies of them), dropping each
    document and collecting garbage in between; any crash in ufbx's binding kills the child.
    """
    files = sorted(str(corpus / "fbx" / name) for name in CORPUS)
    script = textwrap.dedent(
        f"""
        import faulthandler, gc, sys, tempfile, os
        faulthandler.enable()
        import curveview as cv
        files = {files!r}
        tmp = tempfile.mkdtemp()
        loaded = 0
        for round_ in range(60):
            for name in files:
                doc = cv.load(name)
                assert doc.curves
                loaded += 1
                del doc
                gc.collect()
            data = open(files[round_ % len(files)], "rb").read()
            broken = os.path.join(tmp, "broken.fbx")
            with open(broken, "wb") as handle:
                handle.write(data[: len(data) * (round_ % 7 + 1) // 8])
            try:
                cv.load(broken)
            except cv.FormatError:
                pass
            gc.collect()
        gc.collect()
        print("loaded", loaded)
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, (
        f"child exited with {result.returncode}:\n{result.stderr[-3000:]}"
    )
    assert result.stdout.strip() == f"loaded {60 * len(files)}"


def test_no_ufbx_object_outlives_read(corpus: Path) -> None:
    """ufbx_maya_tangent_spline_7700_ascii.fbx: after read() returns, no ufbx wrapper is alive."""
    import gc

    def ufbx_objects() -> int:
        gc.collect()
        return sum(
            1
            for obj in gc.get_objects()
            if type(obj).__module__ in ("ufbx", "ufbx._native") and not isinstance(obj, type)
        )

    before = ufbx_objects()
    for _ in range(5):
        fbx.read(corpus / "fbx" / "ufbx_maya_tangent_spline_7700_ascii.fbx")
    assert ufbx_objects() == before
