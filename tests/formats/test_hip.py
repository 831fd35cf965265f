"""Houdini ``.hip`` archives: the SideFX Labs scene, cpio validation and bad input.

Expected counts were made by hand from the archive's text: the ``.start``
record says ``fps 24``; in the ``obj/simple_shapes/simple_shapes.chn`` record,
``grep -c 'channel '`` gives 24 and ``grep -o 'segment {' | wc -l`` 451, all
``expr = bezier()``; per channel, ``awk '/channel /{n=$2} /segment \\{/{c[n]++}'``.
"""

from __future__ import annotations

import math
import re
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import curveview as cv
from curveview.formats import hip

HIP = "sidefxlabs_simple_shapes.1.0.hip"
NODE = "obj/simple_shapes/simple_shapes"
KEYS_PER_CHANNEL = {
    "cuthole": 30,
    "rotate": 32,
    "base": 5,
    "equilateral": 5,
    "useradius": 5,
    "roundcorners": 32,
    "rounddistance": 32,
    "rounddivisions": 32,
    "height": 4,
    "shear": 4,
    "top": 3,
    "sides": 27,
    "radius": 28,
    "holerelativescale": 17,
    "roundcornersconcave": 24,
    "rounddistanceconcave": 24,
    "startype": 24,
    "rounddivisionsconcave": 24,
    "radiusinner": 25,
    "radiusmiddle": 11,
    "roundcornersconvex": 11,
    "shape": 32,
    "rounddistanceconvex": 11,
    "rounddivisionsconvex": 9,
}


def record_data(data: bytes, name: str) -> tuple[int, bytes]:
    """(data offset, data) of a record, found by its name; independent of the reader."""
    at = data.index(name.encode() + b"\x00")
    header = data[at - 76 : at]
    assert header[:6] == b"070707"
    namesize, filesize = int(header[59:65], 8), int(header[65:76], 8)
    start = at + namesize
    return start, data[start : start + filesize]


def cpio(records: list[tuple[str, bytes]], trailer: bool = True) -> bytes:
    """An odc cpio archive of ``records`` (the way Houdini writes .hip files)."""
    out = bytearray()
    for name, payload in [*records, *([("TRAILER!!!", b"")] if trailer else [])]:
        raw = name.encode() + b"\x00"
        out += b"070707" + b"000001000000000666000000000000000001000000"
        out += b"%011o%06o%011o" % (0o14360357717, len(raw), len(payload))
        out += raw + payload
    return bytes(out)


_CHANNEL = re.compile(r"channel (\S+) \{(.*?)\n    \}", re.S)
_SEGMENT = re.compile(r"segment \{(.*?)\bexpr = (\S+) \}", re.S)


def _pair(body: str, name: str) -> tuple[float, float] | None:
    m = re.search(rf"\b{name} = (\S+) (\S+)", body)
    return (float(m.group(1)), float(m.group(2))) if m else None


@pytest.fixture(scope="module")
def scene(corpus: Path) -> tuple[cv.Document, str, bytes]:
    path = corpus / "houdini" / HIP
    data = path.read_bytes()
    return hip.read(path), record_data(data, f"{NODE}.chn")[1].decode(), data


def test_simple_shapes_counts(scene: tuple[cv.Document, str, bytes], corpus: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip: fps 24, 24 keyed channels, 451 bezier() segments."""
    doc, _, data = scene
    assert b"\nfps 24\n" in record_data(data, ".start")[1]
    assert doc.format == "hip"
    assert doc.fps == 24.0
    assert doc.warnings == []
    assert len(doc.curves) == 24
    assert {c.name: len(c.keys) for c in doc.curves} == {
        f"{NODE}/{k}": v for k, v in KEYS_PER_CHANNEL.items()
    }
    assert sum(len(c.keys) for c in doc.curves) == 451
    assert all(k.function == "bezier()" for c in doc.curves for k in c.keys)
    assert all(c.fps == 24.0 for c in doc.curves)
    assert cv.load(corpus / "houdini" / HIP).names == doc.names


def test_simple_shapes_key_values(scene: tuple[cv.Document, str, bytes]) -> None:
    """sidefxlabs_simple_shapes.1.0.hip: each channel evaluates to the value text of every key at its frame,
    enters each key with the stored end value, and the frames are the stored times at 24 fps."""
    doc, text, _ = scene
    checked = 0
    for m in _CHANNEL.finditer(text):
        channel = doc.curve(f"{NODE}/{m.group(1)}")
        start = re.search(r"\bstart = (\S+)", m.group(2).split("segment", 1)[0])
        segs = [
            (
                float(re.search(r"\blength = (\S+)", s.group(1)).group(1)),
                _pair(s.group(1), "value") or (0.0, 0.0),
            )
            for s in _SEGMENT.finditer(m.group(2))
        ]
        t = (float(start.group(1)) if start else 0.0) + np.cumsum(
            [0.0] + [length for length, _ in segs[:-1]]
        )
        np.testing.assert_allclose(channel.frames, t * 24 + 1, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(
            channel.frames, np.round(channel.frames)
        )  # all on whole frames
        values = channel.evaluate(channel.frames)
        np.testing.assert_allclose(values, [v[0] for _, v in segs], rtol=0, atol=1e-12)
        entering = [segs[i - 1][1][1] for i in range(len(segs))]
        np.testing.assert_array_equal(channel.in_values, entering)
        checked += len(segs)
    assert checked == 451


def test_simple_shapes_auto_accels(scene: tuple[cv.Document, str, bytes]) -> None:
    """sidefxlabs_simple_shapes.1.0.hip: the 854 accels of the 427 non-closing segments, and the 48 of the
    closing ones (L = 1), are (L/3)*sqrt(1+S^2) to 1e-12; the channels resolve exactly these numbers."""
    doc, text, _ = scene
    inner, closing, worst = 0, 0, 0.0
    autoslope = 0
    for m in _CHANNEL.finditer(text):
        channel = doc.curve(f"{NODE}/{m.group(1)}")
        in_acc, out_acc = channel.accels
        segs = list(_SEGMENT.finditer(m.group(2)))
        for i, s in enumerate(segs):
            body = s.group(1)
            length = float(re.search(r"\blength = (\S+)", body).group(1))
            slope = _pair(body, "slope") or (0.0, 0.0)
            accel = _pair(body, "accel")
            assert accel is not None
            autoslope += "autoslope" in body
            for side in (0, 1):
                auto = (length if length > 0 else 1.0) / 3.0 * math.sqrt(1.0 + slope[side] ** 2)
                worst = max(worst, abs(accel[side] - auto))
            if length > 0:
                inner += 2
            else:
                closing += 2
            assert out_acc[i] == accel[0]
            assert in_acc[(i + 1) % len(segs)] == accel[1]
    assert (inner, closing) == (854, 48)
    assert autoslope == 425  # grep -c autoslope
    assert worst <= 1e-12, worst


def test_frame_rate_from_start_record(tmp_path: Path) -> None:
    """A .start record with fps 30 gives frames at 30 fps; no .start gives 24 and a warning."""
    block = (
        b"{\n    channel tx {\n      lefttype = extend\n      righttype = extend\n      flags = 0\n"
        b"      start = 0.5\n      segment { length = 1 value = 1 2 expr = linear() }\n"
        b"      segment { length = 0 value = 2 1 expr = linear() }\n    }\n  }\n"
    )
    path = tmp_path / "scene.hip"
    path.write_bytes(
        cpio([(".start", b"fps 30\ntset 0 2\nfrange 1 60\n"), ("obj/geo1.chn", block)])
    )
    doc = hip.read(path)
    assert doc.fps == 30.0 and doc.warnings == []
    tx = doc.curve("obj/geo1/tx")
    assert list(tx.frames) == [16.0, 46.0]
    assert tx.evaluate([31.0])[0] == pytest.approx(1.5, abs=1e-12)
    path.write_bytes(cpio([("obj/geo1.chn", block)]))
    doc = hip.read(path)
    assert doc.fps == 24.0
    assert any("no .start record" in w for w in doc.warnings)
    assert list(doc.curve("obj/geo1/tx").frames) == [13.0, 37.0]


# -- bad input --------------------------------------------------------------------------------


def _bad(tmp_path: Path, data: bytes, name: str = "bad.hip") -> cv.FormatError:
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(cv.FormatError) as info:
        hip.read(path)
    error = info.value
    assert error.path == str(path) and str(error).startswith(str(path))
    assert error.offset is not None
    return error


def test_encoded_hipnc(tmp_path: Path) -> None:
    """A .hipnc-style encoded file (first bytes not 070707) is refused, naming hipnc."""
    for name in ("scene.hipnc", "scene.hiplc", "scene.hip"):
        error = _bad(tmp_path, b"HouNC\x1a\x02\x00" + bytes(range(256)) * 4, name)
        assert error.offset == 0
        assert "070707" in error.message and ".hipnc" in error.message
        with pytest.raises(cv.FormatError, match="hipnc"):
            cv.load(tmp_path / name)
    error = _bad(tmp_path, b"\x1f\x8b\x08\x00" + b"\x00" * 100)
    assert "gzip" in error.message


def test_empty(tmp_path: Path) -> None:
    error = _bad(tmp_path, b"")
    assert error.offset == 0 and "empty" in error.message


def test_wrong_magic_later(scene: tuple[cv.Document, str, bytes], tmp_path: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip with the second header's magic broken: the error gives its offset, 274."""
    data = bytearray(scene[2])
    assert data[274:280] == b"070707"
    data[274:280] = b"070708"
    error = _bad(tmp_path, bytes(data))
    assert error.offset == 274 and "magic" in error.message and "070707" in error.message


def test_non_octal_field(scene: tuple[cv.Document, str, bytes], tmp_path: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip with a '9' in the first record's c_filesize."""
    data = bytearray(scene[2])
    data[70] = ord("9")
    error = _bad(tmp_path, bytes(data))
    assert error.offset == 65 and "c_filesize" in error.message and "octal" in error.message


def test_one_gigabyte_claim_fails_fast(tmp_path: Path) -> None:
    """A header claiming 1 GB of data in a 200-byte file fails at once, without allocating it."""
    archive = bytearray(cpio([(".start", b"fps 24\n"), ("obj/a.chn", b"{ }")]))
    at = archive.index(b"obj/a.chn") - 76
    archive[at + 65 : at + 76] = b"%011o" % (1 << 30)
    begin = time.perf_counter()
    error = _bad(tmp_path, bytes(archive))
    assert time.perf_counter() - begin < 0.5
    assert error.offset == at + 65
    assert "1073741824" in error.message and "obj/a.chn" in error.message


def test_truncated(scene: tuple[cv.Document, str, bytes], tmp_path: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip cut inside a header, inside a record and just before the trailer."""
    data = scene[2]
    for cut, words in (
        (40, "truncated cpio header"),
        (200, "claims 191 bytes"),
        (274, "without the TRAILER"),
        (len(data) - 87, "without the TRAILER"),
        (len(data) - 50, "truncated cpio header"),
    ):
        error = _bad(tmp_path, data[:cut])
        assert words in error.message, (cut, str(error))


def test_missing_trailer(tmp_path: Path) -> None:
    error = _bad(tmp_path, cpio([(".start", b"fps 24\n")], trailer=False))
    assert "TRAILER!!!" in error.message


def test_bad_start_record(tmp_path: Path) -> None:
    for text in (b"fps abc\n", b"fps 0\n", b"fps nan\n", b"frange 1\n"):
        data = cpio([(".start", b"tcur 0\n" + text)])
        error = _bad(tmp_path, data)
        assert error.offset == 76 + 7 + 7  # the bad line, after `tcur 0\n`
        assert "expected" in error.message


def test_broken_channel_record(scene: tuple[cv.Document, str, bytes], tmp_path: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip with garbage and NaN in its channel record: the error points at the byte."""
    data = scene[2]
    start, block = record_data(data, f"{NODE}.chn")
    target = b"length = 0.125 "
    at = start + block.index(target) + len(b"length = ")
    for junk, words in (
        (b"0.1x5", "expected a number"),
        (b"nan  ", "finite"),
        (b"-0.12", "length >= 0"),
    ):
        broken = data[:at] + junk + data[at + 5 :]
        error = _bad(tmp_path, broken)
        assert error.offset == at, str(error)
        assert (
            words in error.message and f"{NODE}.chn" in error.message and "line 8" in error.message
        )


def test_flipped_bytes_never_crash(scene: tuple[cv.Document, str, bytes], tmp_path: Path) -> None:
    """sidefxlabs_simple_shapes.1.0.hip with bytes flipped in headers and in the channel record."""
    data = scene[2]
    start, _ = record_data(data, f"{NODE}.chn")
    positions = list(range(0, 2400, 41)) + list(range(start, start + 4000, 83))
    errors = 0
    path = tmp_path / "flip.hip"
    for pos in positions:
        mutated = bytearray(data)
        mutated[pos] ^= 0x5A
        path.write_bytes(bytes(mutated))
        try:
            hip.read(path)
        except cv.FormatError as error:
            errors += 1
            assert error.offset is not None
    assert errors > len(positions) // 3


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(cut=st.integers(0, 3000), junk=st.binary(min_size=1, max_size=8))
def test_fuzzed_archives_only_format_errors(tmp_path: Path, cut: int, junk: bytes) -> None:
    block = (
        b"{ channel tx { flags = 0 segment { length = 1 value = 1 2 expr = linear() }"
        b" segment { length = 0 value = 2 1 expr = linear() } } }"
    )
    data = bytearray(cpio([(".start", b"fps 24\n"), ("obj/a.chn", block)]))
    cut %= len(data)
    data[cut : cut + len(junk)] = junk
    path = tmp_path / "fuzz.hip"
    path.write_bytes(bytes(data))
    try:
        hip.read(path)
    except cv.FormatError as error:
        assert error.offset is not None


def test_bad_names_and_padding(tmp_path: Path) -> None:
    """A zero c_namesize, a name without its NUL; NUL padding after the trailer is fine."""
    archive = bytearray(cpio([(".start", b"fps 25\n")]))
    zero = bytearray(archive)
    zero[59:65] = b"000000"
    error = _bad(tmp_path, bytes(zero))
    assert error.offset == 59 and "c_namesize" in error.message
    no_nul = bytearray(archive)
    no_nul[76 + 6] = ord("x")  # the NUL ending ".start"
    error = _bad(tmp_path, bytes(no_nul))
    assert error.offset == 76 and "NUL" in error.message
    path = tmp_path / "padded.hip"
    path.write_bytes(bytes(archive) + b"\x00" * 400)
    doc = hip.read(path)
    assert doc.fps == 25.0 and doc.curves == []
    assert any("no animated channels" in w for w in doc.warnings)
