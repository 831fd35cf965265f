"""``curveview render`` and :func:`curveview.gui.render.render_png`: a headless PNG of one curve.

The PNG is loaded back with ``QImage`` and its pixels are checked: the requested
size, more than one colour, and the Okabe–Ito colours of the Maya curve, the
Houdini curve and the difference really drawn.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6.QtGui")
pytest.importorskip("pyqtgraph")

from PySide6.QtGui import QColor, QImage

import curveview as cv
from curveview.cli import main
from curveview.demo import demo_document
from curveview.gui import render


def pixels(path: Path) -> np.ndarray:
    """The PNG as an (h, w, 3) uint8 RGB array."""
    image = QImage(str(path))
    assert not image.isNull(), f"{path} is not a readable image"
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    h, w, stride = image.height(), image.width(), image.bytesPerLine()
    data = np.frombuffer(image.constBits(), dtype=np.uint8, count=stride * h).reshape(h, stride)
    return data[:, : w * 3].reshape(h, w, 3).copy()


def count_near(rgb: np.ndarray, colour: str | tuple[int, int, int], tolerance: int = 12) -> int:
    c = QColor(colour) if isinstance(colour, str) else QColor(*colour)
    target = np.array([c.red(), c.green(), c.blue()], dtype=np.int16)
    return int(np.sum(np.all(np.abs(rgb.astype(np.int16) - target) <= tolerance, axis=-1)))


def blended(colour: tuple[int, int, int], alpha: int, background: str) -> tuple[int, int, int]:
    b = QColor(background)
    base = np.array([b.red(), b.green(), b.blue()], dtype=float)
    top = np.array(colour, dtype=float)
    mixed = base + (top - base) * alpha / 255.0
    return (round(mixed[0]), round(mixed[1]), round(mixed[2]))


#: The strip's shading of non-exact segments over the plot background.
STRIP_SHADE = blended(render.SHADE_COLOUR, 45, render.PLOT_BACKGROUND)


def test_cli_render_writes_a_png_of_the_requested_size(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "demo.png"
    status = main(["render", "-o", str(out), "--width", "960", "--height", "540"])
    stdout, stderr = capsys.readouterr()
    assert status == 0, stderr
    assert stdout.strip() == f"{out}: 960x540 PNG of demo.weighted"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rgb = pixels(out)
    assert rgb.shape == (540, 960, 3)
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 50, "the image is (nearly) one colour"
    # The curves and the difference are drawn in their colours.
    assert count_near(rgb, render.MAYA_COLOUR) > 300
    assert count_near(rgb, render.HOUDINI_COLOUR) > 300
    assert count_near(rgb, render.DIFFERENCE_COLOUR) > 40
    # The demo's stepnext, regressing-handle and cycle segments are shaded in the strip.
    assert count_near(rgb, STRIP_SHADE, tolerance=3) > 2000
    assert not list(tmp_path.glob(".*.tmp")), "the temporary file was left behind"


def test_render_png_of_an_exact_curve_has_no_shading(tmp_path: Path) -> None:
    out = tmp_path / "exact.png"
    render.render_png(demo_document(), out, curve_name="demo.nonweighted", width=800, height=450)
    rgb = pixels(out)
    assert rgb.shape == (450, 800, 3)
    assert count_near(rgb, render.MAYA_COLOUR) > 200
    assert count_near(rgb, STRIP_SHADE, tolerance=3) == 0


def test_render_png_of_a_houdini_channel(tmp_path: Path) -> None:
    channel = cv.HoudiniChannel(
        [
            cv.HoudiniKey(1, 0.0, out_slope=6.0),
            cv.HoudiniKey(13, 5.0, in_slope=0.0, out_slope=0.0, in_value=2.0),
            cv.HoudiniKey(25, 0.0),
        ],
        fps=24.0,
        name="geo1/ty",
    )
    document = cv.Document(curves=[channel], fps=24.0, format="chn")
    out = tmp_path / "untied.png"
    render.render_png(document, out, width=700, height=400)
    rgb = pixels(out)
    assert rgb.shape == (400, 700, 3)
    assert count_near(rgb, render.HOUDINI_COLOUR) > 150
    # The untied key makes segment 1 non-exact: shaded.
    assert count_near(rgb, STRIP_SHADE, tolerance=3) > 500


def test_render_png_of_keys_near_the_double_range(tmp_path: Path) -> None:
    """Keys at -1e308 and 1e308: their range, 2e308, is no double.  The picture is drawn on a
    range a view can hold, the overflowing segment is shaded and the title says why."""
    keys = [
        cv.MayaKey(f, v, in_type="flat", out_type="flat")
        for f, v in ((1, -1e308), (11, 1e308), (21, 0.0), (31, 1.0))
    ]
    document = cv.Document(curves=[cv.MayaCurve(keys, name="big")], fps=24.0, format="anim")
    out = tmp_path / "big.png"
    with np.errstate(over="ignore", invalid="ignore"):
        render.render_png(document, out, width=700, height=400)
        report = cv.compare(document.curves[0], cv.to_houdini(document.curves[0]))
    assert pixels(out).shape == (400, 700, 3)
    assert count_near(pixels(out), STRIP_SHADE, tolerance=3) > 500
    title = render._strip_title(report, 12)
    assert "values overflow on frames 1–11" in title


def test_render_replaces_an_existing_file_atomically(tmp_path: Path) -> None:
    out = tmp_path / "shot.png"
    out.write_bytes(b"old")
    render.render_png(demo_document(), out, width=400, height=300)
    assert pixels(out).shape == (300, 400, 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shot.png"]


def test_render_into_a_missing_folder_is_a_format_error(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="no-such-folder"):
        render.render_png(
            demo_document(), tmp_path / "no-such-folder" / "x.png", width=400, height=300
        )


def test_render_errors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with pytest.raises(KeyError, match="no curve named"):
        render.render_png(demo_document(), tmp_path / "x.png", curve_name="nope")
    with pytest.raises(ValueError, match="no curves"):
        render.render_png(cv.Document(curves=[]), tmp_path / "x.png")
    for args, expected in (
        (["render", "-o", str(tmp_path / "x.png"), "--curve", "nope"], "no curve named 'nope'"),
        (["render", "-o", str(tmp_path / "x.jpg")], "writes a PNG"),
        (["render", str(tmp_path / "missing.chn"), "-o", str(tmp_path / "x.png")], "no such file"),
    ):
        assert main(args) == 2
        _, err = capsys.readouterr()
        lines = err.splitlines()
        assert len(lines) == 1 and re.match(r"^curveview: ", lines[0]) and expected in lines[0], (
            lines
        )
    assert not (tmp_path / "x.png").exists()


def test_render_a_corpus_channel(
    capsys: pytest.CaptureFixture[str], corpus: Path, tmp_path: Path
) -> None:
    hip = corpus / "houdini" / "sidefxlabs_simple_shapes.1.0.hip"
    out = tmp_path / "rotate.png"
    name = "obj/simple_shapes/simple_shapes/rotate"
    status = main(
        ["render", str(hip), "--curve", name, "-o", str(out), "--width", "1200", "--height", "700"]
    )
    _, err = capsys.readouterr()
    assert status == 0, err
    rgb = pixels(out)
    assert rgb.shape == (700, 1200, 3)
    assert count_near(rgb, render.HOUDINI_COLOUR) > 300
    assert count_near(rgb, render.MAYA_COLOUR) > 300
