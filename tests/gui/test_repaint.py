"""Partial repaints during a drag leave exactly the pixels a full repaint draws.

Each move of a drag repaints only a rectangle of each view (the frames and
values the edit reaches).  These tests drag with real mouse events, read
the window's backing store (what is on screen after all those partial
repaints), repaint every view whole and read it again: the two must be the
same, pixel for pixel.  A control run shrinks the repainted rectangles on
purpose and must show stale pixels, which proves the comparison reads what
the partial repaints left rather than a fresh rendering.

The other package's dashed overlay is hidden during the drag: its dashes
restart at fixed screen columns (``items.dash_pieces``), so they no longer
shift at each repaint's edge, but an edit that changes the line's length
shifts the dashes of the rest of its column, right of the repainted rect,
until edits pause; then both plots repaint whole, which the last tests check
with the overlay shown.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from guihelpers import send_mouse
from PySide6.QtCore import QEvent, QPoint, QRect, Qt
from PySide6.QtWidgets import QApplication

import curveview as cv
from curveview.demo import long_curve
from curveview.gui.window import MainWindow


def _curve() -> cv.MayaCurve:
    return long_curve(400, seed=5, auto_every=4, max_angle=60.0, name="repaint")


def _screen(window: MainWindow, view) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The view's viewport as it is in the window's backing store (no new painting)."""
    viewport = view.viewport()
    top = viewport.mapTo(window, QPoint(0, 0))
    image = (
        window.windowHandle()
        .screen()
        .grabWindow(window.winId(), top.x(), top.y(), viewport.width(), viewport.height())
        .toImage()
    )
    bits = np.frombuffer(image.constBits(), np.uint8)
    return bits.reshape(image.height(), image.bytesPerLine()).copy()


def _stale_pixels(window: MainWindow) -> dict[str, int]:
    """Per view: bytes that differ between what is shown and a full repaint."""
    out = {}
    for name, view in (
        ("maya", window.maya_plot),
        ("houdini", window.houdini_plot),
        ("strip", window.strip.plot),
    ):
        shown = _screen(window, view)
        view.viewport().update()
        QApplication.processEvents()
        out[name] = int(np.count_nonzero(shown != _screen(window, view)))
    return out


def _stale_pixels_mid_drag(  # type: ignore[no-untyped-def]
    window: MainWindow, plot, key: int, radius: int = 25, pause: bool = False
) -> dict[str, int]:
    """Drag ``key``'s out-handle round a circle and count stale pixels before letting go.

    The comparison runs with the button still down: releasing ends the edit
    burst, and what follows (the comparison report, the readouts) may repaint
    whole views.  With ``pause``, the mouse rests first (what the model does
    150 ms after the last edit).
    """
    window.model.set_selection({key})
    QApplication.processEvents()
    handle = plot.handle_scene_pos(key, "out")
    assert handle is not None
    start = plot.mapFromScene(handle)
    viewport = plot.viewport()
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    send_mouse(viewport, QEvent.Type.MouseMove, start, none, none)
    send_mouse(viewport, QEvent.Type.MouseButtonPress, start, left, left)
    before = window.model.state()
    pos = start
    for i in range(30):
        phase = 2 * math.pi * i / 30
        pos = start + QPoint(
            int(radius * math.cos(phase)), int(-1.2 * radius * math.sin(phase) - 10)
        )
        send_mouse(viewport, QEvent.Type.MouseMove, pos, none, left)
        QApplication.processEvents()
    assert window.model.state() is not before, "the drag must have edited the curve"
    if pause:
        window.model.flush()
        QApplication.processEvents()
    else:
        # The mouse has not rested: no report may land between a view's two reads.  On a
        # slow machine the reads (4x the pixels at 2x) took more than the model's 150 ms
        # pause, the report came in mid-check, shaded the dragged segment and the strip's
        # reads differed (2,380 bytes at 2x, found by the high-density run).
        window.model._idle.stop()
    stale = _stale_pixels(window)
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, pos, left, none)
    QApplication.processEvents()
    return stale


@pytest.fixture()
def long_curve_window(window: MainWindow) -> MainWindow:
    window.load_document(cv.Document(curves=[_curve()], fps=24.0, format="test"), None)
    QApplication.processEvents()
    window.model.flush()
    for plot in (window.maya_plot, window.houdini_plot):
        plot.overlay.setVisible(False)
    QApplication.processEvents()
    return window


@pytest.mark.parametrize("package", ["maya", "houdini"])
@pytest.mark.parametrize("zoomed", [False, True])
def test_drag_leaves_what_a_full_repaint_draws(
    long_curve_window: MainWindow, package: str, zoomed: bool
) -> None:
    window = long_curve_window
    key = 203
    if zoomed:
        state = window.model.state()
        window.frame_range(float(state.frames[key - 15]), float(state.frames[key + 15]))
    else:
        window.frame_all()
    QApplication.processEvents()
    plot = window.maya_plot if package == "maya" else window.houdini_plot
    assert _stale_pixels_mid_drag(window, plot, key) == {"maya": 0, "houdini": 0, "strip": 0}


def test_the_check_sees_a_repaint_that_is_too_small(
    long_curve_window: MainWindow, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Control: repaint 12 pixels less on each side than asked, and the stale pixels show."""
    window = long_curve_window
    window.frame_all()
    QApplication.processEvents()
    viewport = window.maya_plot.viewport()
    update: Callable[..., None] = viewport.update

    def shrunk(*args: object) -> None:
        if args and isinstance(args[0], QRect):
            update(args[0].adjusted(12, 12, -12, -12))
        else:
            update(*args)

    monkeypatch.setattr(viewport, "update", shrunk)
    stale = _stale_pixels_mid_drag(window, window.maya_plot, 203)
    assert stale["maya"] > 0


def test_a_drag_on_a_dense_curve_leaves_what_a_full_repaint_draws(window: MainWindow) -> None:
    """4,000 keys in view: several samples a pixel column, so the lines are decimated.

    The strip's repaints are a few pixels wide and hold few samples; they
    must still decimate as the whole line does.
    """
    curve = long_curve(4000, seed=11, auto_every=5, max_angle=50.0, name="dense")
    window.load_document(cv.Document(curves=[curve], fps=24.0, format="test"), None)
    QApplication.processEvents()
    window.model.flush()
    for plot in (window.maya_plot, window.houdini_plot):
        plot.overlay.setVisible(False)
    window.frame_all()
    QApplication.processEvents()
    line = window.strip.line
    view = line.viewRect()
    in_view = np.count_nonzero((line._x >= view.left()) & (line._x <= view.right()))
    assert in_view > 2.5 * window.strip.vb.width(), (
        "the strip's line must be dense enough to decimate"
    )
    stale = _stale_pixels_mid_drag(window, window.maya_plot, 2003)
    assert stale == {"maya": 0, "houdini": 0, "strip": 0}


@pytest.mark.parametrize("package", ["maya", "houdini"])
def test_once_edits_pause_the_dashed_overlay_is_whole_again(
    window: MainWindow, package: str
) -> None:
    """After a drag, the plots equal a full repaint with the other package's dashed overlay shown.

    A steep curve (tangents up to 85 degrees), so the overlay shows beside
    the curve where the two are drawn at different widths.
    """
    curve = long_curve(400, seed=5, auto_every=4, max_angle=85.0, name="steep")
    window.load_document(cv.Document(curves=[curve], fps=24.0, format="test"), None)
    QApplication.processEvents()
    window.model.flush()
    window.frame_all()
    QApplication.processEvents()
    assert window.maya_plot.overlay.isVisible() and window.houdini_plot.overlay.isVisible()
    plot = window.maya_plot if package == "maya" else window.houdini_plot
    before = window.model.state()
    _stale_pixels_mid_drag(window, plot, 203)  # the drag, released
    assert window.model.state() is not before
    window.model.flush()  # what the 150 ms pause after the last edit does
    QApplication.processEvents()
    assert _stale_pixels(window) == {"maya": 0, "houdini": 0, "strip": 0}


@pytest.mark.filterwarnings("ignore::curveview.UnevaluatedExpressionWarning")
def test_once_a_drag_on_a_houdini_channel_pauses_the_overlay_is_whole_again(
    window: MainWindow,
) -> None:
    """A Houdini channel with expression gaps, dragged in the Houdini plot and held still.

    The Maya overlay differs from the Houdini curve there, and its dashes right of the
    edit shift with it: at 1400 x 900, 58 and 199 bytes of the two plots are stale just
    before the pause; the pause repaints them.
    """
    rng = np.random.default_rng(3)
    keys = [
        cv.HoudiniKey(
            1 + 6 * i,
            float(rng.uniform(0, 10)),
            float(rng.uniform(-30, 30)),
            float(rng.uniform(-30, 30)),
            0.1,
            0.1,
            function="$F * 0.1" if i % 7 == 3 else ("constant()" if i % 11 == 5 else "bezier()"),
        )
        for i in range(60)
    ]
    channel = cv.HoudiniChannel(keys, fps=24.0, name="expressions")
    window.load_document(cv.Document(curves=[channel], fps=24.0, format="test"), None)
    QApplication.processEvents()
    window.model.flush()
    window.frame_all()
    QApplication.processEvents()
    stale = _stale_pixels_mid_drag(window, window.houdini_plot, 20, radius=20, pause=True)
    assert stale == {"maya": 0, "houdini": 0, "strip": 0}
