"""curveview's JSON document: round trips, field-by-field validation with JSON paths and lines, schema."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import curveview as cv
from curveview.formats import json_doc
from curveview.houdini import EXTRAPOLATIONS
from curveview.maya import INFINITY_MODES, TANGENT_TYPES

SCHEMA = Path(__file__).resolve().parents[2] / "resources" / "curveview-document.schema.json"


def _sample_document() -> cv.Document:
    maya = cv.MayaCurve(
        [
            cv.MayaKey(1, 0.0, "linear", "fixed", out_angle=30.0, out_weight=4.5),
            cv.MayaKey(7.5, 2.25, "fixed", "step", in_angle=-89.5, in_weight=0.0),
            cv.MayaKey(12, -1.0, "spline", "stepnext"),
            cv.MayaKey(20, 3.0, "auto", "plateau", in_angle=None, out_weight=2.0),
        ],
        fps=30.0,
        weighted=True,
        pre_infinity="cycle_relative",
        post_infinity="oscillate",
        name="pCube1.translateX",
        metadata={"units": {"time": "ntsc"}, "codes": [1, 2, 18], "nested": {"a": None}},
    )
    plain = cv.MayaCurve([cv.MayaKey(0, 1.0)], name="single")
    houdini = cv.HoudiniChannel(
        [
            cv.HoudiniKey(1, 0.0, 0.5, 1.5, None, 0.25, "bezier()", None, {"autoslope": "mM"}),
            cv.HoudiniKey(10, 2.0, -3.0, 0.0, 1.0, None, "$F * 2", 1.75),
            cv.HoudiniKey(24, 5.0, function="constant()"),
        ],
        fps=24.0,
        before="slope",
        after="cycleoffset",
        name="/obj/geo1/tx",
        default=-2.5,
        metadata={"node": "/obj/geo1"},
    )
    return cv.Document(
        curves=[maya, plain, houdini],
        fps=30.0,
        format="ma",
        units={"time": "ntsc", "linear": "cm", "angular": "deg"},
        warnings=["something the reader kept"],
    )


def _roundtrip(tmp_path: Path, document: cv.Document, name: str = "doc.json") -> cv.Document:
    path = tmp_path / name
    json_doc.write(document, path)
    return json_doc.read(path)


@pytest.mark.filterwarnings("ignore::curveview.UnevaluatedExpressionWarning")
def test_roundtrip_gives_identical_curves(tmp_path: Path) -> None:
    original = _sample_document()
    back = _roundtrip(tmp_path, original)
    assert back.curves == original.curves
    assert [c.metadata for c in back.curves] == [c.metadata for c in original.curves]
    assert [k.metadata for k in back.curves[2].keys] == [
        k.metadata for k in original.curves[2].keys
    ]
    assert (back.fps, back.units, back.warnings, back.format) == (
        30.0,
        original.units,
        original.warnings,
        "json",
    )
    frames = np.linspace(-30, 60, 901)
    for a, b in zip(back.curves, original.curves, strict=True):
        np.testing.assert_array_equal(a.evaluate(frames), b.evaluate(frames))


def test_null_tangents_stay_null(tmp_path: Path) -> None:
    path = tmp_path / "doc.json"
    json_doc.write(_sample_document(), path)
    data = json.loads(path.read_text())
    key = data["curves"][0]["keys"][2]
    assert (key["in_angle"], key["in_weight"], key["out_angle"], key["out_weight"]) == (
        None,
        None,
        None,
        None,
    )
    assert data["curves"][2]["keys"][0]["in_accel"] is None
    assert data["curves"][2]["keys"][1]["in_value"] == 1.75
    assert (data["format"], data["version"]) == ("curveview-document", 1)


def test_save_and_load_through_the_registry(tmp_path: Path) -> None:
    original = _sample_document()
    for suffix in (".json", ".curveview"):
        path = tmp_path / f"doc{suffix}"
        cv.save(original, path)
        assert cv.load(path).curves == original.curves


def test_roundtrip_of_a_corpus_fbx(corpus: Path, tmp_path: Path) -> None:
    """ufbx_maya_interpolation_modes_7500_ascii.fbx, weighted, every span kind, via JSON and back."""
    original = cv.load(corpus / "fbx" / "ufbx_maya_interpolation_modes_7500_ascii.fbx")
    back = _roundtrip(tmp_path, original)
    assert back.curves == original.curves
    frames = np.linspace(0, 130, 1301)
    np.testing.assert_array_equal(
        back.curves[0].evaluate(frames), original.curves[0].evaluate(frames)
    )


finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
lengths = st.one_of(st.none(), st.floats(min_value=0, max_value=1e4, allow_nan=False))
angles = st.one_of(st.none(), st.floats(min_value=-90, max_value=90, allow_nan=False))


@st.composite
def maya_curves(draw: st.DrawFn) -> cv.MayaCurve:
    frames = sorted(
        draw(
            st.sets(
                st.floats(min_value=-1e4, max_value=1e4, allow_nan=False), min_size=1, max_size=8
            )
        )
    )
    keys = [
        cv.MayaKey(
            f,
            draw(finite),
            draw(st.sampled_from(TANGENT_TYPES)),
            draw(st.sampled_from(TANGENT_TYPES)),
            draw(angles),
            draw(lengths),
            draw(angles),
            draw(lengths),
        )
        for f in frames
    ]
    return cv.MayaCurve(
        keys,
        fps=draw(st.floats(min_value=1, max_value=240)),
        weighted=draw(st.booleans()),
        pre_infinity=draw(st.sampled_from(INFINITY_MODES)),
        post_infinity=draw(st.sampled_from(INFINITY_MODES)),
        name=draw(st.text(max_size=12)),
    )


@st.composite
def houdini_channels(draw: st.DrawFn) -> cv.HoudiniChannel:
    fps = draw(st.floats(min_value=1, max_value=240))
    frames = sorted(
        draw(
            st.sets(
                st.floats(min_value=-1e4, max_value=1e4, allow_nan=False), min_size=1, max_size=8
            )
        )
    )
    # Distinct frames can meet in seconds, (F - 1) / fps (0 and 1e-52 both give -1 / fps):
    # no Houdini channel holds those keys.
    seconds = [(f - 1.0) / fps for f in frames]
    assume(all(b > a for a, b in itertools.pairwise(seconds)))
    keys = [
        cv.HoudiniKey(
            f,
            draw(finite),
            draw(finite),
            draw(finite),
            draw(lengths),
            draw(lengths),
            draw(
                st.sampled_from(
                    ["bezier()", "linear()", "constant()", "cubic()", "$F*2", 'ch("../tx")']
                )
            ),
            draw(st.one_of(st.none(), finite)),
        )
        for f in frames
    ]
    return cv.HoudiniChannel(
        keys,
        fps=fps,
        before=draw(st.sampled_from(EXTRAPOLATIONS)),
        after=draw(st.sampled_from(EXTRAPOLATIONS)),
        name=draw(st.text(max_size=12)),
        default=draw(finite),
    )


@settings(max_examples=150, deadline=None)
@given(st.lists(st.one_of(maya_curves(), houdini_channels()), max_size=4))
def test_roundtrip_property(tmp_path_factory: pytest.TempPathFactory, curves: list[Any]) -> None:
    path = tmp_path_factory.mktemp("prop") / "doc.json"
    document = cv.Document(curves=curves, fps=25.0)
    json_doc.write(document, path)
    assert json_doc.read(path).curves == curves


def test_write_refuses_foreign_curves(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="expected a MayaCurve or HoudiniChannel"):
        json_doc.write(cv.Document(curves=["not a curve"]), tmp_path / "x.json")  # type: ignore[list-item]


# -- validation ------------------------------------------------------------------------


def _written(tmp_path: Path) -> tuple[Path, str]:
    path = tmp_path / "doc.json"
    json_doc.write(_sample_document(), path)
    return path, path.read_text()


def _line_containing(text: str, needle: str) -> int:
    for number, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return number
    raise AssertionError(f"{needle!r} not in the text")


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            '"in_weight": 0.0',
            '"in_weight": -1',
            "curves[0].keys[1].in_weight: expected a number >= 0 or null, got -1",
        ),
        (
            '"in_angle": -89.5',
            '"in_angle": 91',
            "curves[0].keys[1].in_angle: expected an angle in [-90, 90]",
        ),
        ('"frame": 7.5', '"frame": "7.5"', 'curves[0].keys[1].frame: expected a number, got "7.5"'),
        (
            '"frame": 12.0',
            '"frame": 7.0',
            "curves[0].keys[2].frame: expected a frame after the previous key's 7.5",
        ),
        (
            '"out_type": "step"',
            '"out_type": "stepped"',
            "curves[0].keys[1].out_type: expected one of fixed",
        ),
        (
            '"value": 2.25',
            '"value": NaN',
            "curves[0].keys[1].value: expected a finite number, got NaN",
        ),
        ('"value": 2.25', '"value": 1e999', "curves[0].keys[1].value: expected a finite number"),
        ('"weighted": true', '"weighted": 1', "curves[0].weighted: expected true or false, got 1"),
        (
            '"post_infinity": "oscillate"',
            '"post_infinity": "bounce"',
            "curves[0].post_infinity: expected one of",
        ),
        (
            '"in_accel": 1.0',
            '"in_accel": -0.5',
            "curves[2].keys[1].in_accel: expected a number >= 0 or null",
        ),
        (
            '"function": "constant()"',
            '"function": 3',
            "curves[2].keys[2].function: expected a string, got 3",
        ),
        ('"after": "cycleoffset"', '"after": "wrap"', "curves[2].after: expected one of hold"),
        (
            '"kind": "houdini"',
            '"kind": "blender"',
            'curves[2].kind: expected "maya" or "houdini", got "blender"',
        ),
        ('"in_value": 1.75', '"in_valeu": 1.75', "curves[2].keys[1].in_valeu: unknown field"),
        ('"fps": 30.0,\n  "units"', '"fps": 0,\n  "units"', "fps: expected a number > 0, got 0"),
    ],
)
def test_bad_fields_name_their_json_path_and_line(
    tmp_path: Path, old: str, new: str, message: str
) -> None:
    path, text = _written(tmp_path)
    assert text.count(old) >= 1
    bad = text.replace(old, new, 1)
    path.write_text(bad)
    with pytest.raises(cv.FormatError) as caught:
        json_doc.read(path)
    assert message in caught.value.message
    assert caught.value.line == _line_containing(bad, new.split("\n")[0])


def test_newer_version_is_refused_clearly(tmp_path: Path) -> None:
    path, text = _written(tmp_path)
    path.write_text(text.replace('"version": 1,', '"version": 2,'))
    with pytest.raises(
        cv.FormatError,
        match="version 2, written by a newer curveview; this curveview reads version 1",
    ):
        json_doc.read(path)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (
            '{"format": "otio", "version": 1, "curves": []}',
            'format: expected "curveview-document", got "otio"',
        ),
        ('{"format": "curveview-document", "curves": []}', 'required field "version" is missing'),
        ('{"format": "curveview-document", "version": 1}', 'required field "curves" is missing'),
        (
            '{"format": "curveview-document", "version": 0.5, "curves": []}',
            "version: expected a whole number >= 1",
        ),
        (
            '{"format": "curveview-document", "version": 1, "curves": {}}',
            "curves: expected an array of curves",
        ),
        (
            '{"format": "curveview-document", "version": 1, "curves": [], "extra": 1}',
            "extra: unknown field",
        ),
        (
            '{"format": "curveview-document", "version": 1, "curves": [{"kind": "maya"}]}',
            'curves[0]: required field "keys"',
        ),
        (
            '{"format": "curveview-document", "version": 1, "curves": [{"kind": "maya", "keys": [{"frame": 1}]}]}',
            'curves[0].keys[0]: required field "value" is missing',
        ),
        ("[]", "expected a JSON object"),
    ],
)
def test_bad_documents(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(cv.FormatError) as caught:
        json_doc.read(path)
    assert message in caught.value.message


def test_syntax_error_line_and_non_utf8(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text(
        '{\n "format": "curveview-document",\n "version": 1,\n "curves": [\n  {"kind": "maya" "keys": []}\n ]\n}\n'
    )
    with pytest.raises(cv.FormatError) as caught:
        json_doc.read(path)
    assert caught.value.line == 5
    path.write_bytes(b'{"format": "\xff"}')
    with pytest.raises(cv.FormatError) as caught:
        json_doc.read(path)
    assert caught.value.offset == 12


def test_minimal_hand_written_document_uses_defaults(tmp_path: Path) -> None:
    path = tmp_path / "hand.json"
    path.write_text(
        json.dumps(
            {
                "format": "curveview-document",
                "version": 1,
                "fps": 48,
                "curves": [
                    {"kind": "maya", "keys": [{"frame": 1, "value": 2}, {"frame": 3, "value": 4}]},
                    {"kind": "houdini", "keys": [{"frame": 1, "value": 0}]},
                ],
            }
        )
    )
    doc = json_doc.read(path)
    maya, houdini = doc.curves
    assert maya == cv.MayaCurve([cv.MayaKey(1, 2.0), cv.MayaKey(3, 4.0)], fps=48.0)
    assert houdini == cv.HoudiniChannel([cv.HoudiniKey(1, 0.0)], fps=48.0)


# -- the JSON Schema file ------------------------------------------------------------------


def test_schema_describes_the_same_fields_as_the_module() -> None:
    schema = json.loads(SCHEMA.read_text())
    assert schema["properties"]["version"]["const"] == json_doc.VERSION
    assert schema["properties"]["format"]["const"] == json_doc.FORMAT_NAME
    defs = schema["$defs"]
    assert tuple(schema["properties"]) == json_doc._TOP_FIELDS
    assert tuple(defs["maya_curve"]["properties"]) == json_doc._MAYA_CURVE_FIELDS
    assert tuple(defs["maya_key"]["properties"]) == json_doc._MAYA_KEY_FIELDS
    assert tuple(defs["houdini_channel"]["properties"]) == json_doc._HOUDINI_CURVE_FIELDS
    assert tuple(defs["houdini_key"]["properties"]) == json_doc._HOUDINI_KEY_FIELDS
    assert defs["maya_key"]["properties"]["in_type"]["enum"] == list(TANGENT_TYPES)
    assert defs["maya_curve"]["properties"]["pre_infinity"]["enum"] == list(INFINITY_MODES)
    assert defs["houdini_channel"]["properties"]["before"]["enum"] == list(EXTRAPOLATIONS)


def _validate(instance: Any, schema: dict[str, Any], root: dict[str, Any]) -> list[str]:
    """A small validator for the JSON Schema keywords the curveview schema uses."""
    if "$ref" in schema:
        return _validate(instance, root["$defs"][schema["$ref"].rsplit("/", 1)[1]], root)
    if "oneOf" in schema:
        matches = [s for s in schema["oneOf"] if not _validate(instance, s, root)]
        return [] if len(matches) == 1 else [f"{instance!r} matches {len(matches)} of oneOf"]
    errors: list[str] = []
    if "const" in schema and instance != schema["const"]:
        errors.append(f"{instance!r} != {schema['const']!r}")
    if "enum" in schema and instance not in schema["enum"]:
        errors.append(f"{instance!r} not in enum")
    kinds = schema.get("type")
    if kinds is not None:
        kinds = [kinds] if isinstance(kinds, str) else kinds
        checks = {
            "object": lambda v: isinstance(v, dict),
            "array": lambda v: isinstance(v, list),
            "string": lambda v: isinstance(v, str),
            "boolean": lambda v: isinstance(v, bool),
            "null": lambda v: v is None,
            "number": lambda v: (
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            ),
        }
        if not any(checks[k](instance) for k in kinds):
            return [f"{instance!r} is not {kinds}"]
    if isinstance(instance, (int, float)) and not isinstance(instance, bool):
        if "minimum" in schema and instance < schema["minimum"]:
            errors.append(f"{instance} < {schema['minimum']}")
        if "maximum" in schema and instance > schema["maximum"]:
            errors.append(f"{instance} > {schema['maximum']}")
        if "exclusiveMinimum" in schema and instance <= schema["exclusiveMinimum"]:
            errors.append(f"{instance} <= {schema['exclusiveMinimum']}")
    if isinstance(instance, dict):
        for name in schema.get("required", []):
            if name not in instance:
                errors.append(f"missing {name}")
        properties = schema.get("properties", {})
        for name, value in instance.items():
            if name in properties:
                errors.extend(_validate(value, properties[name], root))
            elif schema.get("additionalProperties") is False:
                errors.append(f"unexpected {name}")
            elif isinstance(schema.get("additionalProperties"), dict):
                errors.extend(_validate(value, schema["additionalProperties"], root))
    if isinstance(instance, list) and "items" in schema:
        for item in instance:
            errors.extend(_validate(item, schema["items"], root))
    return errors


def test_written_documents_satisfy_the_schema(tmp_path: Path) -> None:
    schema = json.loads(SCHEMA.read_text())
    _path, text = _written(tmp_path)
    assert _validate(json.loads(text), schema, schema) == []
    bad = json.loads(text.replace('"in_weight": 0.0', '"in_weight": -1', 1))
    assert _validate(bad, schema, schema)  # the schema rejects what the reader rejects
    bad = json.loads(text.replace('"version": 1,', '"version": 2,'))
    assert _validate(bad, schema, schema)


@pytest.mark.parametrize("depth", [50, 900, 5000])
def test_deeply_nested_metadata(tmp_path: Path, depth: int) -> None:
    path = tmp_path / "deep.json"
    nested = "[" * depth + "]" * depth
    path.write_text(
        '{"format": "curveview-document", "version": 1, "curves": [{"kind": "maya", "keys": [], '
        f'"metadata": {{"deep": {nested}}}}}]}}'
    )
    try:
        doc = json_doc.read(path)
    except cv.FormatError as error:
        assert depth > 50
        assert "nested too deeply" in error.message
    else:
        assert doc.curves[0].metadata["deep"] is not None
