"""Houdini ``.chn`` channel blocks: the corpus files, the stored numbers, round trips and bad input.

Expected counts were made by hand from the file text, e.g.
``grep -c 'channel ' FILE`` and ``grep -o 'segment {' FILE | wc -l``; the
numbers checked against the channels are pulled out of the text by the small
regular expressions below, not by the reader under test.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import curveview as cv
from curveview.formats import chn
from curveview.houdini import HoudiniChannel, HoudiniKey, default_accel

HOUDINI = "houdini"

# file -> {channel: number of keys}; one key per `segment {` (awk '/channel /{n=$2} /segment \{/{c[n]++}').
CHN_COUNTS: dict[str, dict[str, int]] = {
    "sidefxlabs_splatter_sphere2.chn": {"tx": 2, "tz": 3},
    "sidefxlabs_dembones_sphere1.chn": {"tx": 6, "ty": 6, "tz": 6},
    "allhoudini_cloud_cloudnoise15_cubic.chn": {
        "noiseoffset1": 2,
        "noiseoffset2": 2,
        "noiseoffset3": 2,
    },
    "allhoudini_cloud_volumevop5_linear.chn": {
        "offset1": 2,
        "offset2": 2,
        "offset3": 2,
        "offset21": 2,
        "offset22": 2,
        "offset23": 2,
    },
    "cgru_distrib_pyro_save_slices_exprsegments.chn": {"f1": 1, "f2": 2, "sopoutput": 1},
    "cgru_pdg_uniformforce1_constant.chn": {"activation": 1, "forcex": 1},
}

# -- an independent look at the text ------------------------------------------------

_CHANNEL = re.compile(r"channel (\S+) \{(.*?)\n    \}", re.S)
_SEGMENT = re.compile(r"segment \{(.*?)\bexpr = (\S+) \}", re.S)


def _pair(body: str, name: str) -> tuple[float, float] | None:
    m = re.search(rf"\b{name} = (\S+) (\S+)", body)
    return (float(m.group(1)), float(m.group(2))) if m else None


def text_segments(text: str) -> dict[str, list[dict]]:
    """channel -> segments with their numbers as the text writes them."""
    out: dict[str, list[dict]] = {}
    for m in _CHANNEL.finditer(text):
        segments = []
        start = re.search(r"\bstart = (\S+)", m.group(2).split("segment", 1)[0])
        for s in _SEGMENT.finditer(m.group(2)):
            body = s.group(1)
            options = re.search(r"options = \{([^}]*)\}", body)
            segments.append(
                {
                    "length": float(re.search(r"\blength = (\S+)", body).group(1)),
                    "value": _pair(body, "value") or (0.0, 0.0),
                    "slope": _pair(body, "slope") or (0.0, 0.0),
                    "accel": _pair(body, "accel"),
                    "expr": s.group(2).replace('\\"', '"'),
                    "options": options.group(1).split() if options else [],
                }
            )
        out[m.group(1)] = segments
        out[m.group(1)].insert(0, {"start": float(start.group(1)) if start else 0.0})  # type: ignore[arg-type]
    return out


def key_tuples(channel: HoudiniChannel) -> list[tuple]:
    """What "the same keys" means: numbers with default accels resolved, and each key's function."""
    in_acc, out_acc = channel.accels
    return [
        (k.frame, k.value, k.entering_value, k.in_slope, k.out_slope, ia, oa, k.function)
        for k, ia, oa in zip(channel.keys, in_acc, out_acc, strict=True)
    ]


def assert_same_keys(a: HoudiniChannel, b: HoudiniChannel, tol: float = 1e-12) -> None:
    ka, kb = key_tuples(a), key_tuples(b)
    assert len(ka) == len(kb), (a.name, len(ka), len(kb))
    for x, y in zip(ka, kb, strict=True):
        assert x[-1] == y[-1]
        np.testing.assert_allclose(np.array(x[:-1]), np.array(y[:-1]), rtol=tol, atol=tol)
    assert (a.before, a.after, a.default) == (b.before, b.after, b.default)


# -- the corpus ----------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(CHN_COUNTS))
def test_corpus_chn_counts(corpus: Path, name: str) -> None:
    """sidefxlabs_splatter_sphere2.chn, sidefxlabs_dembones_sphere1.chn, allhoudini_cloud_cloudnoise15_cubic.chn,
    allhoudini_cloud_volumevop5_linear.chn, cgru_distrib_pyro_save_slices_exprsegments.chn,
    cgru_pdg_uniformforce1_constant.chn: channel names and key counts as counted by hand."""
    path = corpus / HOUDINI / name
    doc = chn.read(path)
    stem = path.stem
    assert doc.format == "chn"
    assert doc.fps == 24.0
    assert any("stores no frame rate" in w and "24 fps" in w for w in doc.warnings)
    assert doc.names == [f"{stem}/{c}" for c in CHN_COUNTS[name]]
    assert {c.name.split("/")[-1]: len(c.keys) for c in doc.curves} == CHN_COUNTS[name]
    # The registry reaches the same reader.
    assert cv.load(path).names == doc.names


@pytest.mark.filterwarnings("ignore::curveview.UnevaluatedExpressionWarning")
@pytest.mark.parametrize("name", sorted(CHN_COUNTS))
def test_corpus_chn_reproduces_stored_numbers(corpus: Path, name: str) -> None:
    """Every value, slope and accel the file stores (all six corpus .chn files), key by key,
    and the channel evaluates to each stored key value at the key's frame."""
    path = corpus / HOUDINI / name
    doc = chn.read(path)
    expected = text_segments(path.read_text())
    for channel in doc.curves:
        head, *segs = expected[channel.name.split("/")[-1]]
        assert len(segs) == len(channel.keys)
        t = head["start"] + np.cumsum([0.0] + [s["length"] for s in segs[:-1]])
        np.testing.assert_allclose(channel.seconds, t, rtol=0, atol=1e-12)
        np.testing.assert_allclose(channel.frames, t * 24.0 + 1.0, rtol=0, atol=1e-9)
        values = channel.evaluate(channel.frames)
        n = len(segs)
        for i, (key, seg) in enumerate(zip(channel.keys, segs, strict=True)):
            prev = segs[i - 1]
            assert key.value == seg["value"][0]
            assert key.entering_value == prev["value"][1]
            assert key.out_slope == seg["slope"][0]
            assert key.in_slope == prev["slope"][1]
            assert key.function == seg["expr"]
            if seg["accel"] is None:
                assert key.out_accel is None
            else:
                assert key.out_accel == seg["accel"][0]
            if prev["accel"] is not None:
                assert key.in_accel == prev["accel"][1]
            assert key.metadata["chn_options"] == seg["options"]
            # Houdini evaluates the last key's expression from that key on: a gap when curveview cannot.
            evaluable = (
                channel.functions[i] is not None
                if i < n - 1
                else not channel.last_expression_unevaluated
            )
            if evaluable:
                assert values[i] == pytest.approx(seg["value"][0], abs=1e-12)
            else:
                assert math.isnan(values[i])


def test_corpus_chn_accels_fit_default(corpus: Path) -> None:
    """Accels stored in the six corpus .chn files: those of `autoslope` segments (and the untied
    cubic()/linear() ones of the AllHoudini files) are Houdini's auto accel (L/3)*sqrt(1+S^2), L = 1
    for the closing zero-length segment; sidefxlabs_splatter_sphere2.chn's tx is hand-edited and is not.
    The channels resolve exactly the stored numbers, and the default where none is stored."""
    worst = 0.0
    auto_count = 0
    hand_edited = []
    for name in sorted(CHN_COUNTS):
        path = corpus / HOUDINI / name
        doc = chn.read(path)
        expected = text_segments(path.read_text())
        for channel in doc.curves:
            _, *segs = expected[channel.name.split("/")[-1]]
            in_acc, out_acc = channel.accels
            n = len(segs)
            for i, seg in enumerate(segs):
                length = seg["length"] if seg["length"] > 0 else 1.0
                if seg["accel"] is not None:
                    errors = [
                        abs(
                            seg["accel"][side]
                            - length / 3.0 * math.sqrt(1.0 + seg["slope"][side] ** 2)
                        )
                        for side in (0, 1)
                    ]
                    if channel.name == "sidefxlabs_splatter_sphere2/tx":
                        hand_edited.extend(errors)
                    else:
                        worst = max(worst, *errors)
                        auto_count += 2 if "autoslope" in seg["options"] else 0
                    assert out_acc[i] == seg["accel"][0]
                    assert in_acc[(i + 1) % n] == seg["accel"][1]
                else:
                    # No stored accel: the default, from this segment's length.
                    assert out_acc[i] == pytest.approx(
                        float(default_accel(length, seg["slope"][0])), abs=1e-15
                    )
    # grep -c autoslope: 3 (splatter tz) + 18 (dembones) + 1 (cgru sopoutput) segments.
    assert auto_count == 2 * 22
    assert worst <= 1e-12, worst
    assert len(hand_edited) == 4 and min(hand_edited) > 0.1


def test_splatter_hand_edited_tangents(corpus: Path) -> None:
    """sidefxlabs_splatter_sphere2.chn: tx carries hand-edited slopes and accels that are not the defaults."""
    doc = chn.read(corpus / HOUDINI / "sidefxlabs_splatter_sphere2.chn")
    tx = doc.curve("sidefxlabs_splatter_sphere2/tx")
    first, last = tx.keys
    assert (first.out_slope, first.out_accel) == (7.7327548439622138, 1.7511221029917121)
    assert (last.in_slope, last.in_accel) == (11.026692052827704, 2.6762607033896137)
    assert tx.default == 9.513757539605324
    assert last.frame == pytest.approx(0.95833333333333337 * 24 + 1, abs=1e-12)
    assert last.frame == 24.0  # snapped to the whole frame it is
    # The curve's ends are the stored values; in between a real Bezier.
    mid = tx.evaluate([12.5])[0]
    assert -3.2334028482437134 < mid < 9.5850098732660509


def test_expression_segments_kept_as_warnings(corpus: Path) -> None:
    """cgru_distrib_pyro_save_slices_exprsegments.chn: $FSTART, $FEND+1, $FEND and chs() are kept,
    reported, and segments with them evaluate as NaN."""
    doc = chn.read(corpus / HOUDINI / "cgru_distrib_pyro_save_slices_exprsegments.chn")
    f1 = doc.curve("cgru_distrib_pyro_save_slices_exprsegments/f1")
    f2 = doc.curve("cgru_distrib_pyro_save_slices_exprsegments/f2")
    out = doc.curve("cgru_distrib_pyro_save_slices_exprsegments/sopoutput")
    assert f1.keys[0].function == "$FSTART"
    assert f1.keys[0].frame == pytest.approx(41.666666666666664 * 24 + 1)
    assert [k.function for k in f2.keys] == ["$FEND+1", "$FEND"]
    assert [k.value for k in f2.keys] == [0.0, 240.0]
    assert out.keys[0].function == 'chs("../loadslices/file")'
    assert out.metadata["defaultString"].startswith('\\"$CG_SHOT/RENDER/_CACHE/\\"')
    text = "\n".join(doc.warnings)
    for expression in ("$FSTART", "$FEND+1", "'$FEND'", 'chs("../loadslices/file")', "$CG_SHOT"):
        assert expression in text, expression
    with pytest.warns(cv.UnevaluatedExpressionWarning) as caught:
        inside = f2.evaluate([100.0, 500.0])
    said = [str(w.message) for w in caught]
    assert any("$FEND+1" in m for m in said), said
    assert any("the last key (frame 1001) uses expression '$FEND'" in m for m in said), said
    assert np.isnan(inside).all()


def test_options_and_string_defaults_written_back(corpus: Path, tmp_path: Path) -> None:
    """allhoudini_cloud_cloudnoise15_cubic.chn and cgru_distrib_pyro_save_slices_exprsegments.chn:
    segment options, flags and string defaults survive a write."""
    for name in (
        "allhoudini_cloud_cloudnoise15_cubic.chn",
        "cgru_distrib_pyro_save_slices_exprsegments.chn",
    ):
        doc = chn.read(corpus / HOUDINI / name)
        out = tmp_path / name
        chn.write(doc, out)
        text = out.read_text()
        original = (corpus / HOUDINI / name).read_text()
        for options in re.findall(r"options = \{([^}]*)\}", original):
            assert f"options = {{ {' '.join(options.split())} }}" in text
        assert text.count("flags = 0") == original.count("flags = 0")
        for default in re.findall(r"defaultString = (\S+)", original):
            assert f"defaultString = {default}" in text
        assert 'chs(\\"../loadslices/file\\")' in text or "chs" not in original


@pytest.mark.parametrize("name", sorted(CHN_COUNTS))
def test_corpus_round_trip(corpus: Path, tmp_path: Path, name: str) -> None:
    """Each corpus .chn, written and read again, gives the same keys and evaluates the same."""
    doc = chn.read(corpus / HOUDINI / name)
    out = tmp_path / name
    cv.save(doc, out)
    again = chn.read(out)
    assert again.names == doc.names
    for a, b in zip(doc.curves, again.curves, strict=True):
        assert_same_keys(a, b)
        assert [k.metadata for k in a.keys] == [k.metadata for k in b.keys]
        if a.keys:
            grid = np.linspace(a.frames[0] - 5, a.frames[-1] + 5, 301)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", cv.UnevaluatedExpressionWarning)
                np.testing.assert_allclose(a.evaluate(grid), b.evaluate(grid), rtol=0, atol=1e-12)


def test_fps_from_the_caller(corpus: Path) -> None:
    """sidefxlabs_dembones_sphere1.chn read at 30 fps: same seconds, frames at 30 fps, no fps warning."""
    path = corpus / HOUDINI / "sidefxlabs_dembones_sphere1.chn"
    at24 = chn.read(path)
    at30 = chn.read(path, fps=30)
    assert at30.fps == 30.0
    assert not any("frame rate" in w for w in at30.warnings)
    np.testing.assert_allclose(at30.curves[2].seconds, at24.curves[2].seconds, atol=1e-12)
    np.testing.assert_allclose(at30.curves[2].frames, at24.curves[2].seconds * 30 + 1, atol=1e-9)


# -- writing --------------------------------------------------------------------------


def test_write_maya_curve_through_bridge(tmp_path: Path) -> None:
    """A weighted Maya curve is converted with bridge.to_houdini and reads back as that channel."""
    curve = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "fixed", "fixed", 10.0, 3.0, 20.0, 4.0),
            cv.MayaKey(12, 5.0, "linear", "linear"),
            cv.MayaKey(20, 2.0, "step", "step"),
            cv.MayaKey(30, -1.0, "fixed", "fixed", -45.0, 2.0, 30.0, 5.0),
        ],
        fps=24.0,
        weighted=True,
        name="pCube1_translateX",
    )
    doc = cv.Document(curves=[curve], fps=24.0)
    out = tmp_path / "cube.chn"
    cv.save(doc, out)
    again = chn.read(out, fps=24)
    expected = cv.to_houdini(curve)
    assert again.names == ["cube/pCube1_translateX"]
    assert_same_keys(expected, again.curves[0])
    frames = np.linspace(0, 35, 561)
    np.testing.assert_allclose(
        again.curves[0].evaluate(frames), expected.evaluate(frames), atol=1e-12
    )


def test_write_refuses_two_nodes(tmp_path: Path) -> None:
    keys = (HoudiniKey(1, 0.0), HoudiniKey(5, 1.0))
    doc = cv.Document(
        curves=[HoudiniChannel(keys, name="obj/a/tx"), HoudiniChannel(keys, name="obj/b/tx")]
    )
    with pytest.raises(cv.FormatError, match="one node"):
        cv.save(doc, tmp_path / "two.chn")
    assert not (tmp_path / "two.chn").exists()


def test_write_format_is_houdinis(tmp_path: Path) -> None:
    """The written text follows the grammar: start, length in seconds, closing zero-length segment."""
    keys = (
        HoudiniKey(9, 1.0, out_slope=2.0, in_slope=2.0, function="cubic()"),
        HoudiniKey(21, 3.0, in_value=2.5, function='ch("../tx") * 2'),
    )
    channel = HoudiniChannel(keys, name="obj/geo1/ty", before="slope", after="cycle", default=3.0)
    text = chn.format_chn([channel])
    assert text.startswith("{\n    channel ty {\n      lefttype = slope\n      righttype = cycle\n")
    assert "default = 3\n" in text
    assert "start = 0.3333333333333333\n" in text
    assert "length = 0.5 value = 1 2.5 slope = 2 0 " in text
    assert "length = 0 value = 3 1 " in text
    assert 'expr = "ch(\\"../tx\\") * 2"' in text
    assert "segment { options = { untie iv ov } length = 0 value = 3 1 " in text
    assert text.count("options") == 1


# -- property: written channels read back ------------------------------------------------

_finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
_expressions = st.sampled_from(
    [
        "bezier()",
        "linear()",
        "constant()",
        "cubic()",
        "ease()",
        "$F * 2",
        'ch("../tx")',
        "a b\\c",
        "qlinear()",
    ]
)


@st.composite
def channels(draw: st.DrawFn) -> HoudiniChannel:
    n = draw(st.integers(0, 7))
    steps = draw(st.lists(st.integers(1, 400), min_size=n, max_size=n))
    first = draw(st.integers(-200, 200))
    frames = first + np.cumsum(steps) / draw(st.sampled_from([1, 2, 7]))
    keys = []
    for frame in frames:
        untied = draw(st.booleans())
        keys.append(
            HoudiniKey(
                frame=float(frame),
                value=draw(_finite),
                in_slope=draw(_finite),
                out_slope=draw(_finite),
                in_accel=draw(st.none() | st.floats(0, 1e3)),
                out_accel=draw(st.none() | st.floats(0, 1e3)),
                function=draw(_expressions),
                in_value=draw(_finite) if untied else None,
            )
        )
    modes = st.sampled_from(["hold", "slope", "cycle", "cycleoffset", "oscillate"])
    return HoudiniChannel(
        tuple(keys),
        fps=draw(st.sampled_from([24.0, 25.0, 30.0, 60.0])),
        before=draw(modes),
        after=draw(modes),
        name="obj/node/ch",
        default=draw(_finite),
    )


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(channel=channels())
def test_round_trip_property(tmp_path: Path, channel: HoudiniChannel) -> None:
    out = tmp_path / "node.chn"
    chn.write(cv.Document(curves=[channel], fps=channel.fps), out)
    again = chn.read(out, fps=channel.fps).curves[0]
    assert again.name == "node/ch"
    assert_same_keys(channel, again)


# -- bad input ------------------------------------------------------------------------------

SPLATTER = "sidefxlabs_splatter_sphere2.chn"


def _bad(tmp_path: Path, text: str | bytes, name: str = "bad.chn") -> cv.FormatError:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    with pytest.raises(cv.FormatError) as info:
        chn.read(path)
    error = info.value
    assert error.path == str(path)
    assert str(error).startswith(str(path))
    return error


@pytest.mark.parametrize(
    ("old", "new", "line", "expected"),
    [
        ("length = 0.95833333333333337", "length = abc", 7, "expected a number"),
        ("length = 0.95833333333333337", "length = nan", 7, "finite"),
        ("value = -3.2334028482437134", "value = inf", 7, "finite"),
        ("accel = 1.7511221029917121", "accel = -1.75", 7, "accel >= 0"),
        ("length = 0.95833333333333337", "length = -1", 7, "length >= 0"),
        ("length = 0.95833333333333337", "length = 0", 7, "length 0 but is not the last"),
        (
            "lefttype = extend\n      righttype",
            "lefttype = extend\n      = righttype",
            4,
            "field name",
        ),
        ("segment { length = 0.958", "segment { len = 0.958", 7, "without 'length = L'"),
        (
            "expr = bezier() }\n      segment { length = 0 ",
            'expr = "bezier() }\n      segment { length = 0 ',
            8,
            "unterminated",
        ),
        (
            "value = -3.2334028482437134 9.5850098732660509",
            "value = -3.2334028482437134",
            7,
            "two numbers",
        ),
        ("flags = 0\n      segment", "flags = 0\n      flags = 1\n      segment", 7, "duplicate"),
    ],
)
def test_bad_numbers_and_grammar(
    corpus: Path, tmp_path: Path, old: str, new: str, line: int, expected: str
) -> None:
    """sidefxlabs_splatter_sphere2.chn with one fault each: FormatError naming the line and what was expected."""
    text = (corpus / HOUDINI / SPLATTER).read_text()
    assert old in text
    error = _bad(tmp_path, text.replace(old, new, 1))
    assert error.line == line, str(error)
    assert expected in error.message, str(error)


def test_empty_and_truncated(corpus: Path, tmp_path: Path) -> None:
    """Empty file and sidefxlabs_splatter_sphere2.chn cut at every 37th character: always a FormatError."""
    error = _bad(tmp_path, "")
    assert error.line == 1 and "empty" in error.message
    text = (corpus / HOUDINI / SPLATTER).read_text()
    for cut in range(1, len(text.rstrip()) - 1, 37):
        error = _bad(tmp_path, text[:cut])
        assert error.line is not None and error.line >= 1
        assert "expected" in error.message


def test_not_utf8(tmp_path: Path) -> None:
    error = _bad(tmp_path, b"{ channel t\xff { } }")
    assert error.offset == 11


def test_flipped_bytes_never_crash(corpus: Path, tmp_path: Path) -> None:
    """sidefxlabs_dembones_sphere1.chn with one byte changed at a time: a Document or a FormatError, nothing else."""
    data = bytearray((corpus / HOUDINI / "sidefxlabs_dembones_sphere1.chn").read_bytes())
    path = tmp_path / "flip.chn"
    failures = 0
    for pos in range(0, len(data), 7):
        for replacement in (b"}", b"x", b"\x00", b"="):
            mutated = bytearray(data)
            mutated[pos : pos + 1] = replacement
            path.write_bytes(bytes(mutated))
            try:
                chn.read(path)
            except cv.FormatError as error:
                failures += 1
                assert error.line is not None or error.offset is not None
    assert failures > 100


@settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(junk=st.text(alphabet='{}= \n"\\abc0123.-egmnst', max_size=80))
def test_fuzzed_text_only_format_errors(tmp_path: Path, junk: str) -> None:
    path = tmp_path / "fuzz.chn"
    path.write_text("{ channel tx { " + junk)
    try:
        chn.read(path)
    except cv.FormatError as error:
        assert error.line is not None


def test_unknown_content_kept_and_written_back(tmp_path: Path) -> None:
    """Unknown fields, options, languages and extrapolations are kept, reported, and written back;
    a channel whose last segment is not zero-length ends in a key at its end."""
    text = (
        "{\n"
        "    channel tx {\n"
        "      lefttype = weird\n"
        "      righttype = cycle\n"
        "      flags = 4\n"
        "      bar = { x y }\n"
        "      segment { options = { untie is zap } length = 0.5 value = 1 2 expr = hou.frame() "
        "language = python foo = 1 2 }\n"
        "      segment { length = 0.25 value = 2 3 slope = 0 4 accel = 0.1 0.2 expr = bezier() }\n"
        "    }\n"
        "  }\n"
    )
    path = tmp_path / "odd.chn"
    path.write_text(text)
    doc = chn.read(path, fps=24)
    tx = doc.curve("odd/tx")
    assert list(tx.frames) == [1.0, 13.0, 19.0]
    assert (tx.before, tx.after) == ("hold", "cycle")
    assert tx.keys[-1].value == 3.0 and tx.keys[-1].in_slope == 4.0 and tx.keys[-1].in_accel == 0.2
    assert tx.keys[0].metadata == {
        "chn_options": ["untie", "is", "zap"],
        "language": "python",
        "chn_extra": [["foo", ["1", "2"]]],
    }
    warned = "\n".join(doc.warnings)
    for words in ("'weird'", "'zap'", "'foo'", "'bar'", "instead of 0", "hou.frame()"):
        assert words in warned, words
    out = tmp_path / "again.chn"
    chn.write(doc, out)
    written = out.read_text()
    for words in (
        "lefttype = weird",
        "flags = 4",
        "bar = { x y }",
        "language = python",
        "foo = 1 2",
    ):
        assert words in written, words
    assert written.count("segment") == 2  # still no closing zero-length segment
    again = chn.read(out, fps=24)
    assert_same_keys(tx, again.curve("again/tx"))
    assert [k.metadata for k in again.curves[0].keys] == [k.metadata for k in tx.keys]
    assert again.curves[0].metadata["lefttype"] == "weird"


def test_bezier_without_accel_warns(tmp_path: Path) -> None:
    path = tmp_path / "noaccel.chn"
    path.write_text(
        "{ channel ty { segment { length = 1 value = 0 1 expr = bezier() }"
        " segment { length = 0 value = 1 0 expr = bezier() } } }"
    )
    doc = chn.read(path, fps=24)
    ty = doc.curves[0]
    assert ty.keys[0].out_accel is None and ty.keys[1].in_accel is None
    # Default accels give the Hermite cubic, symmetric about the middle.
    assert ty.evaluate([13.0])[0] == pytest.approx(0.5, abs=1e-12)
    assert any("store no accel" in w for w in doc.warnings)


@given(
    st.text(alphabet="ab\n", max_size=200),
    st.lists(st.integers(min_value=0, max_value=200), max_size=30),
)
def test_line_numbers_are_right_whatever_order_they_are_asked_in(
    text: str, positions: list[int]
) -> None:
    source = chn.TextSource("<test>", text)
    for pos in positions:
        pos = min(pos, len(text))
        assert source.line_of(pos) == text.count("\n", 0, pos) + 1


def test_a_late_error_in_a_big_file_names_its_line(tmp_path: Path) -> None:
    channels = [
        cv.to_houdini(
            cv.MayaCurve([cv.MayaKey(1.0 + k, float(k)) for k in range(40)], name=f"c{i}")
        )
        for i in range(60)
    ]
    text = chn.format_chn(channels)
    lines = text.splitlines(keepends=True)
    # Break the accel of a segment in the last channel, found by its line.
    bad_line = max(i for i, line in enumerate(lines) if "accel = " in line) - 3
    lines[bad_line] = re.sub(r"accel = \S+", "accel = -1", lines[bad_line], count=1)
    path = tmp_path / "big.chn"
    path.write_text("".join(lines))
    with pytest.raises(cv.FormatError) as caught:
        chn.read(path)
    assert caught.value.line == bad_line + 1, str(caught.value)


def test_segment_lengths_that_add_up_past_a_float_are_refused_at_their_line(
    tmp_path: Path,
) -> None:
    path = tmp_path / "overflow.chn"
    path.write_text(
        "{\n    channel tx {\n      lefttype = extend\n      righttype = extend\n"
        "      segment { length = 1e308 value = 0 1 expr = bezier() }\n"
        "      segment { length = 1e308 value = 1 2 expr = bezier() }\n"
        "      segment { length = 0 value = 2 2 expr = bezier() }\n    }\n}\n"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning on the way
        with pytest.raises(cv.FormatError) as caught:
            chn.read(path)
    assert caught.value.line == 6
    assert "add up past what a float holds" in str(caught.value)


def test_a_start_whose_frame_overflows_is_named_at_its_line(tmp_path: Path) -> None:
    """start = 1e308 s is a double, but at 24 fps its frame is not (a .chn has no rate of its own).

    Before, the error pointed at the first segment and its length ('got 0').
    """
    path = tmp_path / "far.chn"
    path.write_text(
        "{\n    channel tx {\n      lefttype = extend\n      righttype = extend\n"
        "      start = 1e+308\n"
        "      segment { length = 0 value = 2 2 expr = bezier() }\n    }\n}\n"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(cv.FormatError) as caught:
            chn.read(path, fps=24.0)
    assert caught.value.line == 5
    assert "start = 1e+308 s: at 24 fps" in str(caught.value)
    assert len(chn.read(path, fps=1.0).curves[0].keys) == 1  # at 1 fps it is a frame


def test_options_gain_the_untie_letters_the_numbers_need(tmp_path: Path) -> None:
    """A key tied in the file whose slopes differ now is written untied; a key as read keeps its words."""
    tied_then_edited = HoudiniKey(
        1.0, 0.0, 1.0, 2.0, 0.5, 0.5, metadata={"chn_options": ["autoslope", "ai", "ao"]}
    )
    as_read = HoudiniKey(
        13.0, 1.0, 3.0, 3.0, 0.5, 0.5, metadata={"chn_options": ["untie", "ia", "oa"]}
    )
    untied_value = HoudiniKey(25.0, 2.0, 0.0, 0.0, in_value=1.5, metadata={"chn_options": []})
    channel = HoudiniChannel([tied_then_edited, as_read, untied_value], fps=24.0, name="n/tx")
    out = tmp_path / "n.chn"
    cv.save(cv.Document(curves=[channel], fps=24.0), out)
    options = re.findall(r"options = \{ ([^}]*) \}", out.read_text())
    assert options == ["untie is os autoslope ai ao", "untie ia oa", "untie iv ov"]
    back = cv.load(out).curves[0]
    assert [(k.in_slope, k.out_slope) for k in back.keys] == [(1.0, 2.0), (3.0, 3.0), (0.0, 0.0)]
    assert back.keys[2].in_value == 1.5


def test_option_words_that_cannot_be_read_back_are_not_written(tmp_path: Path) -> None:
    """Key metadata from a hand-edited JSON document: only words the reader reads back are written."""
    key = HoudiniKey(1.0, 0.0, metadata={"chn_options": ["autoslope", ["x"], "a b", "}", 3, "ai"]})
    channel = HoudiniChannel([key, HoudiniKey(13.0, 1.0)], fps=24.0, name="n/tx")
    out = tmp_path / "n.chn"
    cv.save(cv.Document(curves=[channel], fps=24.0), out)
    assert re.findall(r"options = \{ ([^}]*) \}", out.read_text()) == ["autoslope ai"]
    assert cv.load(out).curves[0].keys[0].metadata["chn_options"] == ["autoslope", "ai"]
