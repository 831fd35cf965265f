"""The window's axes lay out and draw exactly what pyqtgraph's own AxisItem code does.

:class:`curveview.gui.axis.Axis` re-implements ``generateDrawSpecs`` with less
Python per tick and label, and draws the specs without a QPicture.  These
tests compare its specs with pyqtgraph's, field by field, over many view
ranges, for both orientations and for Houdini's seconds axis, and compare
the pixels of the two ways of painting.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QApplication

from curveview.gui.axis import Axis, axes
from curveview.gui.plots import HoudiniTimeAxis

RANGES = [
    (0.0, 1.0),
    (-3.25, 7.5),
    (1.0, 2001.0),
    (996.4, 1003.9),
    (-1e-4, 2e-4),
    (12345.0, 12346.5),
    (-250.0, -10.0),
]


def _plot(time_axis: bool, grid: bool) -> pg.PlotWidget:
    extra = {"bottom": HoudiniTimeAxis(fps=24.0)} if time_axis else {}
    widget = pg.PlotWidget(axisItems=axes(**extra))
    widget.getPlotItem().showGrid(x=grid, y=grid, alpha=0.3)
    widget.resize(640, 420)
    widget.show()
    QApplication.processEvents()
    return widget


def _plain(spec: object) -> object:
    """Specs as plain tuples: pens by colour, width and style; points and rects by their numbers."""
    from PySide6.QtCore import QPointF, QRectF
    from PySide6.QtGui import QPen

    if isinstance(spec, QPen):
        return (
            "pen",
            spec.color().rgba(),
            spec.widthF(),
            int(spec.style().value),
            spec.isCosmetic(),
        )
    if isinstance(spec, QPointF):
        return ("point", spec.x(), spec.y())
    if isinstance(spec, QRectF):
        return ("rect", spec.x(), spec.y(), spec.width(), spec.height())
    if isinstance(spec, tuple | list):
        return tuple(_plain(s) for s in spec)
    if hasattr(spec, "value"):
        return int(spec.value)  # type: ignore[attr-defined]
    return spec


@pytest.mark.parametrize("time_axis", [False, True])
@pytest.mark.parametrize("grid", [False, True])
def test_specs_equal_pyqtgraphs(qapp, time_axis: bool, grid: bool) -> None:  # type: ignore[no-untyped-def]
    widget = _plot(time_axis, grid)
    item = widget.getPlotItem()
    image = QImage(16, 16, QImage.Format.Format_ARGB32_Premultiplied)
    compared = 0
    for x_range in RANGES:
        for y_range in RANGES[::-1]:
            item.setRange(xRange=x_range, yRange=y_range, padding=0.0)
            QApplication.processEvents()
            for name in ("bottom", "left"):
                axis = item.getAxis(name)
                assert isinstance(axis, Axis)
                painter = QPainter(image)
                ours = axis.generateDrawSpecs(painter)
                theirs = pg.AxisItem.generateDrawSpecs(axis, painter)
                painter.end()
                assert _plain(ours) == _plain(theirs), (name, x_range, y_range)
                assert ours is not None and len(ours[1]) > 0
                compared += len(ours[2])
    assert compared > 100  # labels were compared, not only ticks


def _pyqtgraph_paint(axis: Axis, painter: QPainter, *args: object) -> None:
    """pyqtgraph's ``AxisItem.paint`` with its own spec and drawing code: a QPicture, recorded and replayed."""
    from PySide6.QtGui import QPicture

    picture = QPicture()
    recorder = QPainter(picture)
    if axis.style["tickFont"]:
        recorder.setFont(axis.style["tickFont"])
    specs = pg.AxisItem.generateDrawSpecs(axis, recorder)
    pg.AxisItem.drawPicture(axis, recorder, *specs)
    recorder.end()
    picture.play(painter)


def test_painted_pixels_equal_pyqtgraphs(qapp) -> None:  # type: ignore[no-untyped-def]
    """Drawing the specs directly gives the pixels of pyqtgraph's QPicture record and replay."""
    widget = _plot(time_axis=True, grid=True)
    item = widget.getPlotItem()
    for x_range in RANGES[:4]:
        item.setRange(xRange=x_range, yRange=(-2.0, 9.0), padding=0.0)
        QApplication.processEvents()
        for name in ("bottom", "left"):
            axis = item.getAxis(name)
            rect = axis.boundingRect().toAlignedRect()
            images = []
            for paint in (Axis.paint, _pyqtgraph_paint):
                image = QImage(
                    rect.width() + 4, rect.height() + 4, QImage.Format.Format_ARGB32_Premultiplied
                )
                image.fill(0)
                painter = QPainter(image)
                painter.translate(-rect.x() + 2, -rect.y() + 2)
                axis.picture = None
                paint(axis, painter, None, None)
                painter.end()
                images.append(np.frombuffer(image.constBits(), np.uint8).copy())
            assert np.count_nonzero(images[0]) > 1000, "the axis must have drawn something"
            np.testing.assert_array_equal(images[0], images[1], err_msg=f"{name} {x_range}")
