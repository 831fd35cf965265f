"""glTF 2.0 through pygltflib: small files written here with pygltflib, expected values by hand.

There is no glTF file in the corpus, so each test writes its own with values it
chooses and computes the expected curve independently: linear interpolation,
the previous key for STEP, and the glTF specification's Hermite formula for
CUBICSPLINE (glTF 2.0, Appendix C).
"""

from __future__ import annotations

import base64
import json
import math
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pygltflib
import pytest

import curveview as cv
from curveview.formats import gltf as gltf_reader

F32 = 5126


def _build(
    tmp_path: Path,
    channels: list[dict[str, Any]],
    *,
    container: str = "datauri",
    name: str = "anim",
    nodes: list[str | None] | None = None,
    animations: int = 1,
) -> Path:
    """Write a glTF file with one sampler per channel.

    Each channel: ``times`` (seconds), ``output`` (array, one row per element),
    ``interpolation``, ``path``, ``node`` (index), optionally ``component_type``
    (default FLOAT; integers are stored as given), ``normalized``.
    """
    blob = bytearray()
    views: list[pygltflib.BufferView] = []
    accessors: list[pygltflib.Accessor] = []

    def add(array: np.ndarray, component_type: int, type_: str, normalized: bool = False) -> int:
        while len(blob) % 4:
            blob.append(0)
        data = array.tobytes()
        views.append(pygltflib.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data)))
        blob.extend(data)
        accessors.append(
            pygltflib.Accessor(
                bufferView=len(views) - 1,
                componentType=component_type,
                count=array.shape[0],
                type=type_,
                normalized=normalized,
            )
        )
        return len(accessors) - 1

    types = {1: "SCALAR", 3: "VEC3", 4: "VEC4"}
    dtypes = {F32: np.float32, 5122: np.int16, 5120: np.int8, 5121: np.uint8, 5123: np.uint16}
    anims = [pygltflib.Animation(name=f"{name}{a}" if a else name) for a in range(animations)]
    for channel in channels:
        times = np.asarray(channel["times"], dtype=np.float32)
        ctype = channel.get("component_type", F32)
        output = np.asarray(channel["output"], dtype=dtypes[ctype])
        if output.ndim == 1:
            output = output[:, None]
        inp = add(times[:, None], F32, "SCALAR")
        out = add(output, ctype, types[output.shape[1]], channel.get("normalized", False))
        anim = anims[channel.get("animation", 0)]
        anim.samplers.append(
            pygltflib.AnimationSampler(
                input=inp, output=out, interpolation=channel["interpolation"]
            )
        )
        anim.channels.append(
            pygltflib.AnimationChannel(
                sampler=len(anim.samplers) - 1,
                target=pygltflib.AnimationChannelTarget(
                    node=channel.get("node", 0), path=channel["path"]
                ),
            )
        )
    node_names = nodes if nodes is not None else ["Cube"]
    document = pygltflib.GLTF2(
        nodes=[pygltflib.Node(name=n) for n in node_names],
        buffers=[pygltflib.Buffer(byteLength=len(blob))],
        bufferViews=views,
        accessors=accessors,
        animations=anims,
    )
    if container == "glb":
        path = tmp_path / "test.glb"
        document.set_binary_blob(bytes(blob))
        document.save_binary(str(path))
    elif container == "bin":
        (tmp_path / "my data.bin").write_bytes(bytes(blob))
        document.buffers[0].uri = "my%20data.bin"
        path = tmp_path / "test.gltf"
        document.save_json(str(path))
    else:
        document.buffers[0].uri = (
            "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
        )
        path = tmp_path / "test.gltf"
        document.save_json(str(path))
    return path


def _hermite(
    t: np.ndarray, t0: float, t1: float, p0: float, m0: float, p1: float, m1: float
) -> np.ndarray:
    """glTF 2.0 Appendix C: cubic Hermite with tangents scaled by the interval."""
    dt = t1 - t0
    s = (t - t0) / dt
    return (
        (2 * s**3 - 3 * s**2 + 1) * p0
        + (s**3 - 2 * s**2 + s) * dt * m0
        + (-2 * s**3 + 3 * s**2) * p1
        + (s**3 - s**2) * dt * m1
    )


TIMES = [0.0, 0.5, 1.25, 2.0]  # whole frames at 24 fps: 0, 12, 30, 48
TRANSLATIONS = [[0.0, 1.0, -2.0], [3.0, 1.5, 0.0], [-1.0, 4.0, 2.5], [2.0, 0.0, 0.0]]


@pytest.mark.parametrize("container", ["datauri", "bin", "glb"])
def test_linear_translation(tmp_path: Path, container: str) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "LINEAR",
                "path": "translation",
            }
        ],
        container=container,
    )
    doc = cv.load(path)
    assert doc.names == ["Cube.translation.x", "Cube.translation.y", "Cube.translation.z"]
    assert doc.fps == 24.0
    assert any("no frame rate" in w and "24 fps" in w for w in doc.warnings)
    seconds = np.linspace(-0.5, 2.5, 121)
    for j, axis in enumerate("xyz"):
        curve = doc.curve(f"Cube.translation.{axis}")
        assert isinstance(curve, cv.MayaCurve)
        assert [k.frame for k in curve.keys] == [0, 12, 30, 48]
        expected = np.interp(seconds, TIMES, [row[j] for row in TRANSLATIONS])
        np.testing.assert_allclose(curve.evaluate_seconds(seconds), expected, rtol=0, atol=1e-12)


def test_step_holds_the_previous_key(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [{"times": TIMES, "output": TRANSLATIONS, "interpolation": "STEP", "path": "scale"}],
        container="glb",
    )
    curve = cv.load(path).curve("Cube.scale.y")
    seconds = np.array([0.0, 0.25, 0.4999, 0.5, 1.0, 1.3, 1.99, 2.0, 3.0])
    ys = [row[1] for row in TRANSLATIONS]
    previous = [ys[int(np.searchsorted(TIMES, s, side="right")) - 1] for s in seconds]
    np.testing.assert_array_equal(curve.evaluate_seconds(seconds), previous)


def test_cubicspline_is_the_hermite_of_the_spec(tmp_path: Path) -> None:
    times = [0.0, 0.5, 1.25]
    # Per key: in-tangent, value, out-tangent (value per second), for x, y, z.
    output = [
        [9.0, 0.0, 0.0],
        [0.0, 1.0, -1.0],
        [4.0, -2.0, 0.5],
        [1.0, 3.0, 0.0],
        [2.0, 0.5, 1.0],
        [-6.0, 1.0, 2.0],
        [0.0, 0.0, 5.0],
        [-1.0, 2.0, 0.0],
        [7.0, 7.0, 7.0],
    ]
    path = _build(
        tmp_path,
        [{"times": times, "output": output, "interpolation": "CUBICSPLINE", "path": "translation"}],
    )
    doc = cv.load(path)
    rows = np.float32(output).astype(float).reshape(3, 3, 3)  # key, (in, value, out), axis
    seconds = np.linspace(0.0, 1.25, 251)
    for j, axis in enumerate("xyz"):
        curve = doc.curve(f"Cube.translation.{axis}")
        assert not curve.weighted
        expected = np.where(
            seconds <= 0.5,
            _hermite(seconds, 0.0, 0.5, rows[0, 1, j], rows[0, 2, j], rows[1, 1, j], rows[1, 0, j]),
            _hermite(
                seconds, 0.5, 1.25, rows[1, 1, j], rows[1, 2, j], rows[2, 1, j], rows[2, 0, j]
            ),
        )
        np.testing.assert_allclose(curve.evaluate_seconds(seconds), expected, rtol=0, atol=1e-9)
        # angle = atan2(slope, fps): the out slope of key 0 is rows[0, 2, j] per second.
        assert curve.keys[0].out_angle == pytest.approx(
            math.degrees(math.atan2(rows[0, 2, j], 24.0))
        )
        assert curve.keys[1].in_angle == pytest.approx(
            math.degrees(math.atan2(rows[1, 0, j], 24.0))
        )


def test_rotation_normalized_shorts_are_dequantised(tmp_path: Path) -> None:
    shorts = [[0, 0, 0, 32767], [16384, -32767, 0, 23170], [-32768, 100, 5, 0]]
    path = _build(
        tmp_path,
        [
            {
                "times": [0.0, 1.0, 2.0],
                "output": shorts,
                "interpolation": "LINEAR",
                "path": "rotation",
                "component_type": 5122,
                "normalized": True,
            }
        ],
    )
    doc = cv.load(path)
    assert doc.names == [f"Cube.rotation.{c}" for c in "xyzw"]
    assert any("spherically" in w for w in doc.warnings)
    for j, c in enumerate("xyzw"):
        # glTF: a normalized SHORT c means max(c / 32767, -1).
        expected = [max(row[j] / 32767.0, -1.0) for row in shorts]
        np.testing.assert_allclose(
            doc.curve(f"Cube.rotation.{c}").values, expected, rtol=0, atol=1e-15
        )


def test_morph_weights_one_curve_per_target(tmp_path: Path) -> None:
    weights = [0.0, 1.0, 0.25, 0.5, 1.0, 0.0]  # 3 keys x 2 targets, key-major
    path = _build(
        tmp_path,
        [
            {
                "times": [0.0, 1.0, 2.0],
                "output": weights,
                "interpolation": "LINEAR",
                "path": "weights",
            }
        ],
    )
    doc = cv.load(path)
    assert doc.names == ["Cube.weights.0", "Cube.weights.1"]
    np.testing.assert_array_equal(doc.curve("Cube.weights.0").values, [0.0, 0.25, 1.0])
    np.testing.assert_array_equal(doc.curve("Cube.weights.1").values, [1.0, 0.5, 0.0])


def test_names_unnamed_nodes_and_second_animation(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "LINEAR",
                "path": "translation",
                "node": 1,
            },
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "STEP",
                "path": "translation",
                "node": 1,
                "animation": 1,
            },
        ],
        nodes=["Root", None],
        animations=2,
    )
    doc = cv.load(path)
    assert doc.names[:3] == ["node1.translation.x", "node1.translation.y", "node1.translation.z"]
    assert doc.names[3:] == [
        "anim1:node1.translation.x",
        "anim1:node1.translation.y",
        "anim1:node1.translation.z",
    ]


def test_fps_is_chosen_from_the_key_times(tmp_path: Path) -> None:
    thirtieths = [0.0, 1 / 30, 7 / 30, 1.0]
    path = _build(
        tmp_path,
        [
            {
                "times": thirtieths,
                "output": [0.0, 1.0, 2.0, 3.0],
                "interpolation": "LINEAR",
                "path": "weights",
            }
        ],
    )
    doc = cv.load(path)
    assert doc.fps == 30.0
    assert [k.frame for k in doc.curves[0].keys] == [0, 1, 7, 30]
    odd = [0.0, 0.013, 0.5]
    path = _build(
        tmp_path,
        [{"times": odd, "output": [0.0, 1.0, 2.0], "interpolation": "LINEAR", "path": "weights"}],
    )
    doc = cv.load(path)
    assert doc.fps == gltf_reader.DEFAULT_FPS
    assert any("fit none" in w for w in doc.warnings)
    assert gltf_reader.read(path, fps=100.0).fps == 100.0


def test_sparse_accessor_substitutes_values(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": [0.0, 1.0, 2.0],
                "output": [1.0, 2.0, 3.0],
                "interpolation": "LINEAR",
                "path": "weights",
            }
        ],
    )
    document = json.loads(path.read_text())
    buffer = base64.b64decode(document["buffers"][0]["uri"].split(",", 1)[1])
    extra = struct.pack("<H", 1) + b"\x00\x00" + struct.pack("<f", 9.5)
    offset = len(buffer)
    buffer += extra
    document["buffers"][0] = {
        "byteLength": len(buffer),
        "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode(),
    }
    document["bufferViews"] += [
        {"buffer": 0, "byteOffset": offset, "byteLength": 2},
        {"buffer": 0, "byteOffset": offset + 4, "byteLength": 4},
    ]
    n = len(document["bufferViews"])
    document["accessors"][1]["sparse"] = {
        "count": 1,
        "indices": {"bufferView": n - 2, "componentType": 5123},
        "values": {"bufferView": n - 1},
    }
    path.write_text(json.dumps(document))
    np.testing.assert_array_equal(cv.load(path).curves[0].values, [1.0, 9.5, 3.0])


# -- bad input -------------------------------------------------------------------------


def _edit(path: Path, change: Any) -> Path:
    document = json.loads(path.read_text())
    change(document)
    path.write_text(json.dumps(document, indent=1))
    return path


def _linear(tmp_path: Path) -> Path:
    return _build(
        tmp_path,
        [
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "LINEAR",
                "path": "translation",
            }
        ],
    )


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (
            lambda d: d["accessors"][1].update(count=5),
            r"accessors\[1\].*needs 60 bytes of bufferViews\[1\]",
        ),
        (
            lambda d: d["accessors"][1].update(count=3),
            r"has 3 elements; expected a multiple of 4 \(4 keys\)",
        ),
        (
            lambda d: d["accessors"][1].update(componentType=5123),
            r"expected VEC3 of FLOAT for translation",
        ),
        (lambda d: d["accessors"][0].update(type="VEC2"), r"expected SCALAR FLOAT"),
        (
            lambda d: d["accessors"][1].update(componentType=7),
            r"accessors\[1\]\.componentType: expected one of",
        ),
        (lambda d: d["accessors"][1].update(byteOffset=2), r"expected a multiple of 4"),
        (lambda d: d["bufferViews"][1].update(byteOffset=10_000), r"bufferViews\[1\] spans bytes"),
        (
            lambda d: d["animations"][0]["samplers"][0].update(input=9),
            r"samplers\[0\]\.input: expected an index below 2",
        ),
        (
            lambda d: d["animations"][0]["samplers"][0].update(interpolation="BOUNCY"),
            r"expected one of LINEAR",
        ),
        (
            lambda d: d["animations"][0]["channels"][0]["target"].update(node=4),
            r"target\.node: expected an index below 1",
        ),
        (
            lambda d: d["buffers"][0].update(uri="data:application/octet-stream;base64,@@@"),
            r"bad base64",
        ),
        (lambda d: d["buffers"][0].update(uri="missing.bin"), r"cannot read .*missing\.bin"),
        (
            lambda d: d["buffers"][0].update(byteLength=10_000),
            r"byteLength 10000, but its data has only",
        ),
        (lambda d: d["asset"].update(version="1.0"), r'asset\.version: expected glTF "2\.x"'),
        (
            lambda d: d["accessors"][1].update(count=True),
            r"accessors\[1\]\.count: expected an integer >= 1",
        ),
        (lambda d: d.update(animations={}), r"animations: expected an array"),
    ],
)
def test_bad_accessors_and_fields(tmp_path: Path, change: Any, expected: str) -> None:
    path = _edit(_linear(tmp_path), change)
    with pytest.raises(cv.FormatError, match=expected):
        cv.load(path)


def test_times_must_increase(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": [0.0, 1.0, 1.0],
                "output": [0.0, 1.0, 2.0],
                "interpolation": "LINEAR",
                "path": "weights",
            }
        ],
    )
    with pytest.raises(cv.FormatError, match=r"time 2 \(1\.0 s\) does not come after time 1"):
        cv.load(path)


def test_json_syntax_error_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "broken.gltf"
    path.write_text('{\n  "asset": {"version": "2.0"},\n  "nodes": [,]\n}\n')
    with pytest.raises(cv.FormatError) as caught:
        cv.load(path)
    assert caught.value.line == 3


def test_glb_container_errors_name_the_offset(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "LINEAR",
                "path": "translation",
            }
        ],
        container="glb",
    )
    data = path.read_bytes()
    cases = {
        data[:30]: 8,  # header length no longer matches the file
        b"glTX" + data[4:]: 0,
        data[:8] + struct.pack("<I", 12): 12,  # a valid header and no chunk at all
    }
    truncated_chunk = bytearray(data)
    struct.pack_into("<I", truncated_chunk, 12, len(data))  # JSON chunk longer than the file
    cases[bytes(truncated_chunk)] = 12
    for bad, offset in cases.items():
        path.write_bytes(bad)
        with pytest.raises(cv.FormatError) as caught:
            cv.load(path)
        assert caught.value.offset == offset, str(caught.value)


def test_glb_byte_bounds_error_has_file_offset(tmp_path: Path) -> None:
    path = _build(
        tmp_path,
        [
            {
                "times": TIMES,
                "output": TRANSLATIONS,
                "interpolation": "LINEAR",
                "path": "translation",
            }
        ],
        container="glb",
    )
    data = bytearray(path.read_bytes())
    json_length = struct.unpack_from("<I", data, 12)[0]
    text = data[20 : 20 + json_length].decode()
    document = json.loads(text)
    document["accessors"][1]["count"] = 50
    new_text = json.dumps(document).encode()
    new_text += b" " * ((4 - len(new_text) % 4) % 4)
    rest = data[20 + json_length :]
    rebuilt = data[:12] + struct.pack("<I", len(new_text)) + data[16:20] + new_text + rest
    struct.pack_into("<I", rebuilt, 8, len(rebuilt))
    path.write_bytes(bytes(rebuilt))
    with pytest.raises(cv.FormatError) as caught:
        cv.load(path)
    bin_data_start = 20 + len(new_text) + 8
    assert caught.value.offset == bin_data_start + document["bufferViews"][1]["byteOffset"]


@pytest.mark.parametrize("content", [b"", b"\xff\xfe\x00garbage", b"[1, 2, 3]", b'{"asset": 5}'])
def test_not_gltf(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "bad.gltf"
    path.write_bytes(content)
    with pytest.raises(cv.FormatError):
        cv.load(path)
