"""``docs/screenshots.py`` makes every picture in ``docs/`` again (run here into a temporary folder)."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QApplication

from curveview.gui.app import SCREENSHOT_SIZE

SCRIPT = Path(__file__).resolve().parents[2] / "docs" / "screenshots.py"
CORPUS_PICTURES = {"screenshot-corpus-hip.png", "screenshot-corpus-anim.png"}


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("docs_screenshots", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _pixels(path: Path) -> np.ndarray:
    image = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB32)
    # The window's size in device pixels (a 2x screen gives twice the pixels).
    ratio = QApplication.primaryScreen().devicePixelRatio()
    expected = tuple(round(side * ratio) for side in SCREENSHOT_SIZE)
    assert (image.width(), image.height()) == expected, path.name
    return np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), -1).copy()


def test_the_screenshots_script_makes_every_picture_the_docs_show(
    qtbot, tmp_path: Path, corpus: Path
) -> None:  # type: ignore[no-untyped-def]
    script = _script()
    assert script.main(["--out", str(tmp_path), "--corpus", str(corpus)]) == 0
    names = set(script.PICTURES)
    assert {p.name for p in tmp_path.glob("*.png")} == names
    docs_text = (SCRIPT.parent / "gui.md").read_text() + (
        SCRIPT.parents[1] / "README.md"
    ).read_text()
    for name in names:
        assert name in docs_text, f"{name} is made but no page shows it"
    pictures = {name: _pixels(tmp_path / name) for name in names}
    # Each picture shows something of its own: no two are the same window.
    for first in names:
        for second in names - {first}:
            assert not np.array_equal(pictures[first], pictures[second]), (first, second)


def test_without_the_corpus_its_pictures_are_left_as_they_are(
    qtbot, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:  # type: ignore[no-untyped-def]
    script = _script()
    assert script.main(["--out", str(tmp_path), "--corpus", str(tmp_path / "no-corpus")]) == 0
    assert {p.name for p in tmp_path.glob("*.png")} == set(script.PICTURES) - CORPUS_PICTURES
    err = capsys.readouterr().err
    for relative in ("sidefxlabs_simple_shapes.1.0.hip", "ssbh_editor_try_gundam_support_1.anim"):
        assert f"{relative} is missing" in err


def test_the_demo_picture_is_what_curveview_screenshot_writes(qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from curveview.gui.app import run

    script = _script()
    assert script.main(["--out", str(tmp_path), "--only", "screenshot-demo.png"]) == 0
    assert run(None, str(tmp_path / "cli.png")) == 0
    assert np.array_equal(_pixels(tmp_path / "screenshot-demo.png"), _pixels(tmp_path / "cli.png"))
