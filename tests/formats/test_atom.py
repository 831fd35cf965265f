"""Maya .atom reader: the corpus file, node blocks, skipped content, and bad input.

Counts pinned here were taken once from the corpus file's text with grep/awk
(``grep -c '^ *anim '``, ``grep -c '^ *static'``, the lines inside ``keys { }``),
not from this reader.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import curveview as cv
from curveview.formats import anim, atom
from curveview.maya import MayaCurve, MayaKey

HEADER = (
    "atomVersion 1.0;\nmayaVersion 2016;\nmayaSceneFile scene.ma;\ntimeUnit film;\nlinearUnit cm;\n"
    "angularUnit deg;\nstartTime 1;\nendTime 20;\n"
)

CURVE = (
    "  anim translate.translateX translateX 0;\n  animData {\n    input time;\n    output linear;\n"
    "    weighted 0;\n    preInfinity constant;\n    postInfinity linear;\n    keys {\n"
    "      1 0 auto auto 1 1 0;\n      10 2.5 linear linear 1 1 0;\n    }\n  }\n"
)


def write_atom(tmp_path: Path, body: str, name: str = "test.atom", header: str = HEADER) -> Path:
    path = tmp_path / name
    path.write_text(header + body, encoding="utf-8", newline="")
    return path


def read_error(path: Path) -> cv.FormatError:
    with pytest.raises(cv.FormatError) as info:
        cv.load(path)
    error = info.value
    assert error.path == str(path)
    assert str(error).startswith(f"{path}:")
    return error


def test_pixelrenderer_animation(corpus: Path) -> None:
    """PixelRenderer_animation.atom: ATOM 1.0, Maya 2016, film, a dagNode block, auto keys, static channels."""
    document = cv.load(corpus / "maya" / "PixelRenderer_animation.atom")
    assert document.format == "atom"
    assert document.fps == 24.0
    assert document.units == {"time": "film", "linear": "cm", "angular": "deg"}
    # By hand: 3 'anim' entries, 9 key lines, 7 static channels.
    assert document.names == ["pCube1.translateX", "pCube1.translateY", "pCube1.translateZ"]
    assert [len(c.keys) for c in document.curves] == [3, 3, 3]
    statics = [w for w in document.warnings if "static" in w]
    assert len(statics) == 1 and "7 static" in statics[0] and "pCube1.rotateX=0" in statics[0]
    curve = document.curve("pCube1.translateY")
    assert isinstance(curve, MayaCurve)
    assert not curve.weighted
    # "10 1.4452632 auto auto 1 1 0;"
    assert curve.keys[1] == MayaKey(10.0, 1.4452632, "auto", "auto")
    assert curve.frames.tolist() == [1.0, 10.0, 20.0]
    assert curve.metadata["weights_locked"] == [True, True, True]
    assert curve.metadata["atom"] == {
        "node": "pCube1",
        "block": "dagNode",
        "depth": "1",
        "children": "1",
    }
    assert curve.metadata["output"] == "linear"


def test_node_blocks_and_skipped_blocks(tmp_path: Path) -> None:
    body = (
        "offlineFile ;\n"
        "animLayers {   BaseAnimation  AnimLayer1 }\n"
        "animLayer {\n  BaseAnimation 0 0;\n  static mute mute 0;\n  { 0 }\n}\n"
        "dagNode {\n  pSphere1 1 1;\n" + CURVE + "}\n"
        "node {\n  blend1 0 0;\n"
        + CURVE.replace("translate.translateX translateX", "weight weight")
        + "}\n"
    )
    document = cv.load(write_atom(tmp_path, body))
    assert document.names == ["pSphere1.translateX", "blend1.weight"]
    first = document.curves[0]
    assert first.post_infinity == "linear"
    assert first.keys == (MayaKey(1.0, 0.0, "auto", "auto"), MayaKey(10.0, 2.5, "linear", "linear"))
    text = " ".join(document.warnings)
    assert "1 'animLayers' block(s) skipped" in text
    assert "1 'animLayer' block(s) skipped" in text


def test_anim_without_animdata_and_unknown_statements(tmp_path: Path) -> None:
    body = "dagNode {\n  a 1 0;\n  anim visibility visibility 0;\n  baked foo;\n" + CURVE + "}\n"
    document = cv.load(write_atom(tmp_path, body))
    assert document.names == ["a.translateX"]
    text = " ".join(document.warnings)
    assert "'anim' without animData" in text
    assert "'baked'" in text


def test_shares_the_anim_key_code(tmp_path: Path) -> None:
    """The .atom reader uses anim.py's key parsing: the same errors and the same unknown-word handling."""
    assert atom.parse_anim_data is anim.parse_anim_data
    body = (
        "dagNode {\n  a 1 0;\n"
        + CURVE.replace("10 2.5 linear linear", "10 2.5 slow wobbly")
        + "}\n"
    )
    curve = cv.load(write_atom(tmp_path, body)).curves[0]
    assert (curve.keys[1].in_type, curve.keys[1].out_type) == ("spline", "auto")
    assert curve.metadata["tangent_words"] == {"in": {1: "slow"}, "out": {1: "wobbly"}}


# -- bad input ---------------------------------------------------------------------------


def test_empty_binary_and_foreign_files(tmp_path: Path) -> None:
    path = tmp_path / "empty.atom"
    path.write_text("", encoding="utf-8")
    assert "empty" in read_error(path).message
    path.write_bytes(b"atomVersion 1.0;\n\x00\x01\x02")
    error = read_error(path)
    assert "binary" in error.message and error.line == 2
    path.write_text("animVersion 1.1;\ndagNode {\n}\n", encoding="utf-8")
    error = read_error(path)
    assert error.line == 1 and "atomVersion" in error.message


@pytest.mark.parametrize(
    ("body", "line", "fragment"),
    [
        ("dagNode {\n  a 1 0;\n" + CURVE, 9, "not closed"),  # truncated: the dagNode never closes
        ("dagNode {\n  a 1 0;\n" + CURVE.replace("10 2.5", "10 x2.5") + "}\n", 20, "found 'x2.5'"),
        ("dagNode {\n  a 1 0;\n" + CURVE.replace("10 2.5", "10 nan") + "}\n", 20, "NaN"),
        ("dagNode {\n  a 1 0;\n" + CURVE.replace("10 2.5", "10 inf") + "}\n", 20, "'inf'"),
        (
            "dagNode {\n  a 1 0;\n" + CURVE.replace("10 2.5", "0.5 2.5") + "}\n",
            20,
            "does not come after",
        ),
        (
            "dagNode {\n  a 1 0;\n" + CURVE.replace("translateX 0;", "translateX;") + "}\n",
            11,
            "fullAttr leafAttr attrIndex",
        ),
        ("dagNode {\n  a 1 0;\n  animData {\n  }\n}\n", 11, "without an 'anim' line"),
        ("dagNode {\n}\n", 9, "node's name first"),
    ],
)
def test_malformed_content(tmp_path: Path, body: str, line: int, fragment: str) -> None:
    error = read_error(write_atom(tmp_path, body))
    assert error.line == line, str(error)
    assert fragment in error.message, str(error)
