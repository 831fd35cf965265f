"""Light pyqtgraph items that draw in device pixels.

Qt's raster engine strokes a wide pen under pyqtgraph's large, non-uniform
view transform very slowly (about a second for 600 points at 300 px per
value unit, measured here).  These items map their points to device pixels
with numpy and draw with an identity transform: polylines as a QPainterPath of
one-pixel antialiased passes, markers as pixmap fragments in one call, shaded
x-ranges as rectangles over the full height.  Each item keeps its arrays in
view (data) coordinates; it never holds curve keys, only what to draw.
"""

# Qt and pyqtgraph names (mouseDragEvent, sigRangeChanged...) are camelCase.
# ruff: noqa: N802, N803

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPixmap, QPolygonF

FloatArray = NDArray[np.float64]
_LIMIT = 2.0**24  # device pixels: keeps far-off points from overflowing Qt's fixed-point rasteriser


def _to_device(painter: QPainter, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    tr = painter.transform()
    px = tr.m11() * x + tr.m21() * y + tr.dx()
    py = tr.m12() * x + tr.m22() * y + tr.dy()
    return np.clip(px, -_LIMIT, _LIMIT), np.clip(py, -_LIMIT, _LIMIT)


class _ViewItem(pg.GraphicsObject):
    """Base: the bounding rect is the visible view rect (the items draw anywhere in it)."""

    def __init__(self) -> None:
        super().__init__()
        self._rect = QRectF(0, 0, 1, 1)

    def viewRangeChanged(self) -> None:
        """Follow the view: the item's bounds are what is visible."""
        self.prepareGeometryChange()
        rect = self.viewRect()
        if rect is not None:
            self._rect = QRectF(rect)
        self.update()

    def boundingRect(self) -> QRectF:
        """The visible view rect."""
        rect = self.viewRect()
        return QRectF(rect) if rect is not None else self._rect

    def dataBounds(
        self, ax: int, frac: float = 1.0, orthoRange: object = None
    ) -> tuple[None, None]:
        """Not used for auto-range (the window frames curves itself)."""
        return (None, None)


class PixelCurve(_ViewItem):
    """A polyline (or separate segments) in one colour.

    Parameters
    ----------
    colour
        Line colour.
    width
        1 or 2: a 2-pixel line is drawn as three 1-pixel antialiased passes,
        which the raster engine draws about thirty times faster than a 2-pixel pen.
    dash
        Draw a dashed line (the other package's overlay).
    pairs
        Treat points as pairs of segment ends (handle lines).
    """

    def __init__(
        self, colour: QColor | str, width: int = 1, dash: bool = False, pairs: bool = False
    ) -> None:
        super().__init__()
        self._x: FloatArray = np.zeros(0)
        self._y: FloatArray = np.zeros(0)
        self._pairs = pairs
        self._width = width
        self._dash = dash
        self.set_colour(colour)

    def set_colour(self, colour: QColor | str) -> None:
        """Change the line colour."""
        pen = QPen(QColor(colour))
        pen.setCosmetic(True)
        pen.setWidthF(1.0)
        if self._dash:
            pen.setStyle(Qt.PenStyle.CustomDashLine)
            pen.setDashPattern([6.0, 4.0])
        self._pen = pen
        self.update()

    def setData(self, x: FloatArray, y: FloatArray) -> None:
        """Points in view coordinates (sorted by x unless ``pairs``); NaN breaks the line."""
        self._x = np.asarray(x, dtype=np.float64)
        self._y = np.asarray(y, dtype=np.float64)
        self.update()

    def data(self) -> tuple[FloatArray, FloatArray]:
        """The points drawn."""
        return self._x, self._y

    def paint(self, p: QPainter, *args: object) -> None:
        """Draw in device pixels."""
        x, y = self._x, self._y
        if x.size < 2:
            return
        if not self._pairs:
            rect = self.viewRect()
            if rect is not None:
                i0 = max(int(np.searchsorted(x, rect.left(), side="left")) - 1, 0)
                i1 = min(int(np.searchsorted(x, rect.right(), side="right")) + 1, x.size)
                x, y = x[i0:i1], y[i0:i1]
                if x.size < 2:
                    return
        px, py = _to_device(p, x, y)
        p.save()
        p.resetTransform()
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setPen(self._pen)
        path = pg.arrayToQPath(px, py, connect="pairs" if self._pairs else "finite")
        offsets = ((0.0, 0.0), (0.7, 0.0), (0.0, 0.7)) if self._width >= 2 else ((0.0, 0.0),)
        for dx, dy in offsets:
            if dx or dy:
                p.translate(dx, dy)
            p.drawPath(path)
            if dx or dy:
                p.translate(-dx, -dy)
        p.restore()


def _symbol_pixmap(symbol: str, size: int, fill: QColor, outline: QColor, dpr: float) -> QPixmap:
    side = int(np.ceil((size + 4) * dpr))
    pm = QPixmap(side, side)
    pm.fill(Qt.GlobalColor.transparent)
    painter = QPainter(pm)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.scale(dpr, dpr)
    c = (size + 4) / 2.0
    r = size / 2.0
    pen = QPen(outline)
    pen.setWidthF(1.5)
    painter.setPen(pen)
    painter.setBrush(QBrush(fill) if fill.alpha() else Qt.BrushStyle.NoBrush)
    if symbol == "s":
        painter.drawRect(QRectF(c - r, c - r, 2 * r, 2 * r))
    elif symbol == "d":
        painter.drawPolygon(
            QPolygonF(
                [
                    QPointF(c, c - r * 1.2),
                    QPointF(c + r * 1.2, c),
                    QPointF(c, c + r * 1.2),
                    QPointF(c - r * 1.2, c),
                ]
            )
        )
    else:
        painter.drawEllipse(QPointF(c, c), r, r)
    painter.end()
    pm.setDevicePixelRatio(dpr)
    return pm


class Markers(_ViewItem):
    """Markers of one style at points, drawn as pixmap fragments in one call.

    Parameters
    ----------
    symbol
        ``"s"`` square (Maya keys), ``"o"`` circle (Houdini keys, handles), ``"d"`` diamond.
    size
        Size in screen pixels.
    fill, outline
        Colours; a fully transparent fill draws a hollow marker.
    """

    def __init__(self, symbol: str, size: int, fill: QColor | str, outline: QColor | str) -> None:
        super().__init__()
        self._symbol = symbol
        self._size = size
        self._fill = QColor(fill)
        self._outline = QColor(outline)
        self._pixmap: QPixmap | None = None
        self._dpr = 0.0
        self._x: FloatArray = np.zeros(0)
        self._y: FloatArray = np.zeros(0)
        self._frags = pg.Qt.internals.PrimitiveArray(QPainter.PixmapFragment, 10)

    def setData(self, x: FloatArray, y: FloatArray) -> None:
        """Marker positions in view coordinates."""
        self._x = np.asarray(x, dtype=np.float64)
        self._y = np.asarray(y, dtype=np.float64)
        self.update()

    def data(self) -> tuple[FloatArray, FloatArray]:
        """The positions drawn."""
        return self._x, self._y

    def paint(self, p: QPainter, opt: object = None, widget: object = None) -> None:
        """Draw every marker with one drawPixmapFragments call."""
        ok = np.isfinite(self._x) & np.isfinite(self._y)
        if not np.any(ok):
            return
        dpr = (
            float(widget.devicePixelRatioF())
            if widget is not None and hasattr(widget, "devicePixelRatioF")
            else 1.0
        )
        if self._pixmap is None or dpr != self._dpr:
            self._pixmap = _symbol_pixmap(self._symbol, self._size, self._fill, self._outline, dpr)
            self._dpr = dpr
        px, py = _to_device(p, self._x[ok], self._y[ok])
        p.save()
        p.resetTransform()
        self._frags.resize(px.size)
        frags = self._frags.ndarray()
        side = float(self._pixmap.width())
        frags[:, 0] = px
        frags[:, 1] = py
        frags[:, 2:6] = [0.0, 0.0, side, side]
        frags[:, 6:10] = [1.0 / dpr, 1.0 / dpr, 0.0, 1.0]
        p.drawPixmapFragments(*self._frags.drawargs(), self._pixmap)
        p.restore()


class XRegions(_ViewItem):
    """Shaded frame ranges over the full height of the view (non-exact segments)."""

    def __init__(self, colour: QColor) -> None:
        super().__init__()
        self._brush = QBrush(colour)
        self._x0: FloatArray = np.zeros(0)
        self._x1: FloatArray = np.zeros(0)

    def setData(self, x0: FloatArray, x1: FloatArray) -> None:
        """Start and end frames of the ranges."""
        self._x0 = np.asarray(x0, dtype=np.float64)
        self._x1 = np.asarray(x1, dtype=np.float64)
        self.update()

    def data(self) -> tuple[FloatArray, FloatArray]:
        """The ranges drawn."""
        return self._x0, self._x1

    def paint(self, p: QPainter, *args: object) -> None:
        """Fill each range from the top to the bottom of the view."""
        rect = self.viewRect()
        if rect is None or self._x0.size == 0:
            return
        y = np.full(self._x0.shape, rect.center().y())
        d0, _ = _to_device(p, self._x0, y)
        d1, _ = _to_device(p, self._x1, y)
        top_left = p.transform().map(rect.topLeft())
        bottom_right = p.transform().map(rect.bottomRight())
        top, bottom = sorted((top_left.y(), bottom_right.y()))
        p.save()
        p.resetTransform()
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(self._brush)
        for a, b in zip(d0, d1, strict=True):
            lo, hi = (a, b) if a <= b else (b, a)
            p.drawRect(QRectF(lo, top, max(hi - lo, 1.0), bottom - top))
        p.restore()


def path_for(x: FloatArray, y: FloatArray) -> QPainterPath:
    """A QPainterPath through points (NaN breaks it)."""
    return pg.arrayToQPath(np.asarray(x, float), np.asarray(y, float), connect="finite")
