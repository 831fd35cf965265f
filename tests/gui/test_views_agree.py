"""After any sequence of edits, undos, redos, curve switches and option changes, every view shows the model.

The views keep things of their own for speed: the sampler's samples, the
plots' drawn keys, the strip's shading and header, the Differences dock's
rows, the toolbar's controls, the table's cells.  Hypothesis draws sequences
of what a user does (the model's edits of ``test_model_fuzz``, plus undo,
redo, switching curves and the non-weighted rule, with or without a pause)
and after each step, once the edits have paused, checks each of those
against a fresh computation from the model's current state.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PySide6.QtWidgets import QApplication
from test_model_fuzz import DOCUMENTS, EDITS, _apply

from curveview.document import Document
from curveview.gui.docks import curve_list_label
from curveview.gui.model import EditError
from curveview.gui.state import reason_text
from curveview.gui.table import FIELDS, cell_text, column_of
from curveview.gui.window import MainWindow

#: The three fuzz curves in one document, so that switching curves is one of the steps.
DOCUMENT = Document(curves=[d.curves[0] for d in DOCUMENTS], fps=24.0, format="test")

STEPS = st.one_of(
    EDITS,
    st.tuples(st.just("undo")),
    st.tuples(st.just("redo")),
    st.tuples(st.just("curve"), st.integers(0, len(DOCUMENT.curves) - 1)),
    st.tuples(st.just("non_weighted"), st.sampled_from(["default_accel", "seed"])),
)


def _step(window: MainWindow, step: tuple) -> None:  # type: ignore[type-arg]
    model = window.model
    kind = step[0]
    if kind == "undo":
        model.undo_stack.undo()
    elif kind == "redo":
        model.undo_stack.redo()
    elif kind == "curve":
        model.set_current(step[1])
    elif kind == "non_weighted":
        model.set_non_weighted(step[1])
    else:
        try:
            _apply(model, step)
        except EditError:
            pass


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def check_views(window: MainWindow) -> None:
    """Every view against the model's current state (after a pause)."""
    model = window.model
    state = model.state()
    assert state is not None
    # The sampler: both packages, bit for bit as the state evaluates its frames now.
    sampler = window.sampler
    maya, houdini = state.evaluate(sampler.x)
    assert _same(sampler.maya, maya) and _same(sampler.houdini, houdini)
    for plot, own, other in (
        (window.maya_plot, sampler.maya, sampler.houdini),
        (window.houdini_plot, sampler.houdini, sampler.maya),
    ):
        x, y = plot.curve.data()
        assert _same(x, sampler.x) and _same(y, own), plot.package
        x, y = plot.overlay.data()
        assert _same(x, sampler.x) and _same(y, other), plot.package
        # The drawn keys are the state's keys, and every key inside the view is drawn.
        kx, ky = plot.keys.data()
        frames, values = state.frames, plot.key_values(state)
        drawn = set(zip(kx.tolist(), ky.tolist(), strict=True))
        keys = set(zip(frames.tolist(), values.tolist(), strict=True))
        if plot.package != "maya":
            keys |= set(zip(frames.tolist(), state.h_in_values.tolist(), strict=True))
        assert drawn <= keys, plot.package
        (x0, x1), (y0, y1) = plot.vb.viewRange()
        inside = (frames > x0) & (frames < x1) & (values > y0) & (values < y1)
        assert set(zip(frames[inside].tolist(), values[inside].tolist(), strict=True)) <= drawn
    # The strip's line is the difference of those samples.
    x, y = window.strip.drawn()
    assert _same(x, sampler.x) and _same(y, np.abs(maya - houdini))
    # The strip and the Differences dock: the state's own comparison.
    report = state.report
    shaded = [
        (s.start_frame, s.end_frame)
        for s in report.segments
        if not s.exact and math.isfinite(s.start_frame)
    ]
    assert window.strip.shaded == shaded
    header = window.strip.header.text()
    if math.isfinite(report.max_abs_error):
        assert f"<b>{report.max_abs_error:.4g}</b> at frame <b>{report.at_frame:g}</b>" in header
    rows = window.report_dock.report_model
    assert rows.rowCount() == len(report.segments)
    for r, segment in enumerate(report.segments):
        text = rows.index(r, 6).data()
        assert all(reason_text(reason) in text for reason in segment.reasons), (r, text)
    # The table: every cell as the state gives it.
    table = window.table.table_model
    assert table.rowCount() == state.n_keys
    for row in range(state.n_keys):
        for field in FIELDS:
            shown = table.index(row, column_of(field)).data()
            assert shown == cell_text(state, row, field), (row, field)
    # The controls and the curve list.
    assert window.fps_combo.currentData() == state.fps or state.fps not in [
        window.fps_combo.itemData(i) for i in range(window.fps_combo.count())
    ]
    if state.kind == "maya":
        assert window.weighted_box.isChecked() == state.maya.weighted
        assert window.pre_combo.currentText() == state.maya.pre_infinity
        assert window.post_combo.currentText() == state.maya.post_infinity
    else:
        assert window.pre_combo.currentText() == state.houdini.before
        assert window.post_combo.currentText() == state.houdini.after
    assert window.non_weighted_combo.currentData() == model.non_weighted
    label = curve_list_label(state.name, state.n_keys)
    assert window.curve_dock.list_model.row_of(model.current).data() == label


@pytest.fixture(scope="module")
def views_window(qapp):  # type: ignore[no-untyped-def]
    window = MainWindow()
    window.show_error = lambda title, message: None  # type: ignore[method-assign]
    window.ask_unsaved = lambda: "discard"  # type: ignore[method-assign]
    window.resize(1400, 900)
    window.show()
    QApplication.processEvents()
    yield window
    window.model.undo_stack.setClean()
    window.close()


@settings(
    max_examples=int(os.environ.get("CURVEVIEW_FUZZ_EXAMPLES", "40")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    steps=st.lists(st.tuples(STEPS, st.booleans()), min_size=1, max_size=10),
)
def test_every_view_shows_the_model_after_any_steps(views_window: MainWindow, steps: list) -> None:  # type: ignore[type-arg]
    window = views_window
    window.load_document(DOCUMENT, None)
    QApplication.processEvents()
    for step, pause in steps:
        _step(window, step)
        QApplication.processEvents()
        if pause:
            window.model.flush()
            QApplication.processEvents()
            check_views(window)
    window.model.flush()
    QApplication.processEvents()
    check_views(window)
