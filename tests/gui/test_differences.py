"""The Differences dock: the comparison segment by segment, its reasons in words, double-click to frame."""

from __future__ import annotations

from itertools import pairwise

from guihelpers import send_mouse
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QApplication

from curveview.demo import demo_curves
from curveview.gui import theme
from curveview.gui.window import MainWindow

REASONS = 6  # the Reasons column


def _rows(window: MainWindow) -> list[list[str]]:
    model = window.report_dock.report_model
    return [
        [model.index(r, c).data() for c in range(model.columnCount())]
        for r in range(model.rowCount())
    ]


def _row_of(window: MainWindow, maya_kind: str) -> int:
    return next(i for i, row in enumerate(_rows(window)) if row[2] == maya_kind)


def test_every_segment_is_listed_with_its_reasons_in_words(window: MainWindow) -> None:
    keys = demo_curves()[0].keys
    rows = _rows(window)
    # One row per span of the demo's weighted curve, and its post-infinity (cycle).
    assert [row[0] for row in rows] == [str(i) for i in range(len(keys) - 1)] + ["post-infinity"]
    assert [row[1] for row in rows[:-1]] == [
        f"{a.frame:g} – {b.frame:g}" for a, b in pairwise(keys)
    ]
    stepnext = rows[_row_of(window, "stepnext")]
    i = _row_of(window, "stepnext")
    # Maya holds the next key's value after a stepnext key; Houdini's constant() jumps at it.
    assert float(stepnext[4]) == abs(keys[i].value - keys[i + 1].value)
    assert stepnext[5] == f"{keys[i].frame:g}"
    assert stepnext[REASONS].startswith("[NOT exact] stepnext_span: ")
    assert "Houdini's constant() with an untied value jumps at the key itself" in stepnext[REASONS]
    step = rows[_row_of(window, "step")]
    assert step[REASONS].startswith("[exact] step_span: ") and float(step[4]) == 0.0
    assert rows[0][REASONS] == "exact: the seed's conversion gives the same curve"
    assert rows[-1][REASONS].startswith("[NOT exact, reconstructed] infinity: ")
    regressing = [row for row in rows if "regressing_handle" in row[REASONS]]
    assert regressing and regressing[0][REASONS].startswith("[NOT exact, reconstructed]")


def test_non_exact_rows_are_coloured_and_every_cell_explains_its_segment(
    window: MainWindow,
) -> None:
    model = window.report_dock.report_model
    report = window.model.state().report
    for r, segment in enumerate(report.segments):
        colour = model.index(r, 0).data(Qt.ItemDataRole.ForegroundRole)
        assert (colour == QColor(theme.DIFF_TEXT)) == (not segment.exact), r
        tips = {model.index(r, c).data(Qt.ItemDataRole.ToolTipRole) for c in range(7)}
        assert len(tips) == 1  # the same text on every cell
        (tip,) = tips
        # The strip says the same of the segment when hovered.
        assert tip == window.strip.tooltip_at(0.5 * (segment.start_frame + segment.end_frame))
    i = _row_of(window, "stepnext")
    tip = model.index(i, 2).data(Qt.ItemDataRole.ToolTipRole)
    assert "largest |Maya − Houdini| = 3.5 at frame 25" in tip and "[NOT exact]" in tip


def test_double_clicking_a_row_frames_that_segment(window: MainWindow) -> None:
    dock = window.report_dock
    dock.show()
    dock.raise_()
    QApplication.processEvents()
    view = dock.view
    i = _row_of(window, "stepnext")
    keys = demo_curves()[0].keys
    first, last = keys[i].frame, keys[i + 1].frame
    x0, x1 = window.maya_plot.vb.viewRange()[0]
    assert x1 - x0 > 3 * (last - first)  # the whole demo in view before
    centre = view.visualRect(view.model().index(i, 1)).center()
    viewport = view.viewport()
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    send_mouse(viewport, QEvent.Type.MouseButtonPress, centre, left, left)
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, centre, left, none)
    send_mouse(viewport, QEvent.Type.MouseButtonDblClick, centre, left, left)
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, centre, left, none)
    QApplication.processEvents()
    for plot in (window.maya_plot, window.houdini_plot):
        x0, x1 = plot.vb.viewRange()[0]
        assert x0 < first and last < x1, (plot, x0, x1)
        assert x1 - x0 < 1.5 * (last - first)


def _shown(window: MainWindow) -> tuple[str, list[tuple[float, float]], list[list[str]]]:
    """What the strip's header and shading and the dock show now."""
    return window.strip.header.text(), list(window.strip.shaded), _rows(window)


def _expected(window: MainWindow) -> tuple[float, list[tuple[float, float]], int]:
    """The current state's own comparison: largest difference, non-exact spans, segments."""
    report = window.model.state().report
    shaded = [(s.start_frame, s.end_frame) for s in report.segments if not s.exact]
    return report.max_abs_error, shaded, len(report.segments)


def _agrees(window: MainWindow) -> None:
    header, shaded, rows = _shown(window)
    largest, expected_shaded, n_segments = _expected(window)
    assert f"<b>{largest:.4g}</b>" in header, header
    assert shaded == expected_shaded
    assert len(rows) == n_segments


def test_the_dock_and_the_strip_follow_an_edit_and_its_undo_at_once(window: MainWindow) -> None:
    i = _row_of(window, "stepnext")
    keys = demo_curves()[0].keys
    assert window.model.set_tangent_type([i], "out", "step")
    window.model.flush()
    QApplication.processEvents()
    row = _rows(window)[i]
    assert row[2] == "step" and row[REASONS].startswith("[exact] step_span: ")
    _agrees(window)
    assert (keys[i].frame, keys[i + 1].frame) not in window.strip.shaded
    # Undo comes back to a state whose comparison is known: shown without waiting for a pause.
    window.model.undo_stack.undo()
    QApplication.processEvents()
    assert _rows(window)[i][REASONS].startswith("[NOT exact] stepnext_span: ")
    assert (keys[i].frame, keys[i + 1].frame) in window.strip.shaded
    _agrees(window)
    window.model.undo_stack.redo()
    QApplication.processEvents()
    assert _rows(window)[i][REASONS].startswith("[exact] step_span: ")
    _agrees(window)


def test_a_curve_shown_again_shows_its_own_comparison(window: MainWindow) -> None:
    first = _shown(window)
    window.model.set_current(1)
    window.model.flush()
    QApplication.processEvents()
    _agrees(window)
    assert _shown(window) != first
    window.model.set_current(0)  # its comparison was computed before
    QApplication.processEvents()
    assert _shown(window) == first
    _agrees(window)


def test_each_state_shown_is_announced_once(window: MainWindow) -> None:
    """A load, a curve switch and an undo each give the views the comparison once, not twice."""
    from curveview.demo import demo_document

    announced: list[int] = []
    window.model.reportReady.connect(announced.append)
    steps = (
        lambda: window.load_document(demo_document(), None),
        lambda: window.model.set_current(1),
        lambda: window.model.set_current(0),
        lambda: window.model.set_tangent_type([3], "out", "step"),
        lambda: window.model.undo_stack.undo(),
    )
    for step in steps:
        announced.clear()
        step()
        QApplication.processEvents()
        window.model.flush()
        QApplication.processEvents()
        assert announced == [window.model.current], step
        _agrees(window)
