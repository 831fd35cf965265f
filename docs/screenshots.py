"""Make the screenshots in ``docs/`` again, the same way each time.

Each picture is the whole window at 1600 x 1000, rendered offscreen with the
default settings (nothing the user's window remembers), after the same steps:

- ``screenshot-demo.png``: the built-in demo, as ``curveview --screenshot`` shows it;
- ``screenshot-drag.png``: the demo while key 0's out-handle is dragged in the
  Maya plot (real mouse events, the button still down);
- ``screenshot-300keys.png``: a generated 300-key weighted curve
  (:func:`curveview.demo.long_curve`, seed 11), framed whole, key 150 selected;
- ``screenshot-corpus-hip.png``: a Houdini scene from the corpus
  (``sidefxlabs_simple_shapes.1.0.hip``) as it opens, on its first channel (``cuthole``, 30 keys);
- ``screenshot-corpus-anim.png``: a weighted Maya channel from the corpus
  (``ssbh_editor_try_gundam_support_1.anim``, ``MOMO_L.rotateZ``), key 1 selected.

The corpus pictures need ``../shared/corpus`` beside the project (or
``--corpus DIR``); without it they are left as they are and the script says so.

Run: ``python docs/screenshots.py`` (from the project root; ``--only NAME`` for one picture).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

import curveview as cv
from curveview.demo import long_curve
from curveview.gui.app import SCREENSHOT_SIZE, application
from curveview.gui.window import MainWindow

DOCS = Path(__file__).resolve().parent
DEFAULT_CORPUS = DOCS.parent.parent / "shared" / "corpus"


def _window() -> MainWindow:
    """A window with the default settings, shown offscreen at the screenshot size."""
    pg.setConfigOptions(mouseRateLimit=0)  # keep every synthetic move, as the window does
    app = application()
    window = MainWindow(settings=None)
    window.ask_unsaved = lambda: "discard"  # type: ignore[method-assign]
    window.resize(*SCREENSHOT_SIZE)
    window.show()
    for _ in range(3):
        app.processEvents()
    return window


def _settle(window: MainWindow) -> None:
    """Let every pending edit, redraw and paint happen."""
    app = QApplication.instance()
    window.model.flush()
    for _ in range(3):
        app.processEvents()


def _show(
    window: MainWindow, curve_name: str | None = None, selected: set[int] | None = None
) -> None:
    """Make a curve current (by name), frame it and select keys."""
    if curve_name is not None:
        names = [curve.name for curve in window.model.current_document().curves]
        if curve_name not in names:
            raise SystemExit(f"screenshots: no curve named {curve_name!r} (there are {len(names)})")
        window.model.set_current(names.index(curve_name))
    _settle(window)
    window.frame_all()
    if selected:
        window.model.set_selection(selected)
    _settle(window)


def _send(widget: object, kind: QEvent.Type, pos: QPoint, buttons: Qt.MouseButton) -> None:
    button = Qt.MouseButton.LeftButton if kind != QEvent.Type.MouseMove else Qt.MouseButton.NoButton
    event = QMouseEvent(
        kind,
        QPointF(pos),
        QPointF(widget.mapToGlobal(pos)),  # type: ignore[attr-defined]
        button,
        buttons,
        Qt.KeyboardModifier.NoModifier,
    )
    QApplication.sendEvent(widget, event)


def demo(window: MainWindow, corpus: Path) -> bool:
    _show(window)
    return True


def drag(window: MainWindow, corpus: Path) -> bool:
    """Key 0's out-handle dragged 72 px right and 96 px down in the Maya plot, not yet released."""
    _show(window, selected={0})
    plot = window.maya_plot
    handle = plot.handle_scene_pos(0, "out")
    if handle is None:
        raise SystemExit("screenshots: key 0's out-handle is not on screen")
    start = plot.mapFromScene(handle)
    viewport = plot.viewport()
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    _send(viewport, QEvent.Type.MouseMove, start, none)
    _send(viewport, QEvent.Type.MouseButtonPress, start, left)
    for step in range(1, 25):
        _send(viewport, QEvent.Type.MouseMove, start + QPoint(3 * step, 4 * step), left)
        QApplication.processEvents()
    QApplication.processEvents()
    return True


def keys_300(window: MainWindow, corpus: Path) -> bool:
    curve = long_curve(300, 11, name="synthetic.300keys")
    window.load_document(cv.Document(curves=[curve], fps=curve.fps, format="generated"), None)
    _show(window, selected={150})
    return True


def _corpus_file(corpus: Path, relative: str) -> Path | None:
    path = corpus / relative
    if not path.is_file():
        print(f"screenshots: {path} is missing; that picture is left as it is", file=sys.stderr)
        return None
    return path


def corpus_hip(window: MainWindow, corpus: Path) -> bool:
    path = _corpus_file(corpus, "houdini/sidefxlabs_simple_shapes.1.0.hip")
    if path is None or not window.open_path(path):
        return False
    _show(window)
    return True


def corpus_anim(window: MainWindow, corpus: Path) -> bool:
    path = _corpus_file(corpus, "maya/ssbh_editor_try_gundam_support_1.anim")
    if path is None or not window.open_path(path):
        return False
    _show(window, "MOMO_L.rotateZ", selected={1})
    return True


PICTURES: dict[str, Callable[[MainWindow, Path], bool]] = {
    "screenshot-demo.png": demo,
    "screenshot-drag.png": drag,
    "screenshot-300keys.png": keys_300,
    "screenshot-corpus-hip.png": corpus_hip,
    "screenshot-corpus-anim.png": corpus_anim,
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS, help="the corpus folder")
    parser.add_argument("--only", choices=sorted(PICTURES), help="make only this picture")
    parser.add_argument("--out", type=Path, default=DOCS, help="where to write (default docs/)")
    args = parser.parse_args(argv)
    status = 0
    for name, make in PICTURES.items():
        if args.only and name != args.only:
            continue
        window = _window()  # a fresh window each time: nothing carries over
        try:
            if make(window, args.corpus):
                if not window.export_png(args.out / name, whole_window=True):
                    status = 1
                else:
                    print(f"wrote {args.out / name}")
        finally:
            window.model.undo_stack.setClean()
            window.close()
            window.deleteLater()
            QApplication.processEvents()
    return status


if __name__ == "__main__":
    sys.exit(main())
