"""Mouse helpers for the window tests: real QMouseEvents sent to a plot's viewport."""

from __future__ import annotations

from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication


def send_mouse(
    widget,
    kind: QEvent.Type,
    pos: QPoint,
    button: Qt.MouseButton,
    buttons: Qt.MouseButton,  # type: ignore[no-untyped-def]
    modifiers: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier,
) -> None:
    """Send one real QMouseEvent to a widget (a plot's viewport)."""
    local = QPointF(pos)
    event = QMouseEvent(kind, local, QPointF(widget.mapToGlobal(pos)), button, buttons, modifiers)
    QApplication.sendEvent(widget, event)


def scene_to_viewport(plot, scene_pos: QPointF) -> QPoint:  # type: ignore[no-untyped-def]
    """Viewport pixel of a scene position (the GraphicsView's mapping)."""
    return plot.mapFromScene(scene_pos)


def data_to_viewport(plot, x: float, y: float) -> QPoint:  # type: ignore[no-untyped-def]
    """``view.mapFromScene(vb.mapViewToScene(QPointF(x, y)))``: data coordinates to a viewport pixel."""
    return plot.mapFromScene(plot.vb.mapViewToScene(QPointF(x, y)))


def viewport_to_data(plot, pos: QPoint) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """The data coordinates the plot sees at a viewport pixel."""
    p = plot.vb.mapSceneToView(plot.mapToScene(pos))
    return p.x(), p.y()


def drag(
    plot,
    start: QPoint,
    end: QPoint,
    steps: int = 8,  # type: ignore[no-untyped-def]
    modifiers: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier,
) -> None:
    """Press at ``start``, move in steps to ``end`` and release, with the left button."""
    viewport = plot.viewport()
    left = Qt.MouseButton.LeftButton
    none = Qt.MouseButton.NoButton
    send_mouse(viewport, QEvent.Type.MouseMove, start, none, none, modifiers)
    send_mouse(viewport, QEvent.Type.MouseButtonPress, start, left, left, modifiers)
    for i in range(1, steps + 1):
        p = QPoint(
            start.x() + (end.x() - start.x()) * i // steps,
            start.y() + (end.y() - start.y()) * i // steps,
        )
        send_mouse(viewport, QEvent.Type.MouseMove, p, none, left, modifiers)
        QApplication.processEvents()
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, end, left, none, modifiers)
    QApplication.processEvents()


def click(
    plot,
    pos: QPoint,
    modifiers: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier,
    double: bool = False,
) -> None:  # type: ignore[no-untyped-def]
    """A left click (or double-click) at a viewport pixel."""
    viewport = plot.viewport()
    left = Qt.MouseButton.LeftButton
    none = Qt.MouseButton.NoButton
    send_mouse(viewport, QEvent.Type.MouseMove, pos, none, none, modifiers)
    send_mouse(viewport, QEvent.Type.MouseButtonPress, pos, left, left, modifiers)
    send_mouse(viewport, QEvent.Type.MouseButtonRelease, pos, left, none, modifiers)
    if double:
        send_mouse(viewport, QEvent.Type.MouseButtonDblClick, pos, left, left, modifiers)
        send_mouse(viewport, QEvent.Type.MouseButtonRelease, pos, left, none, modifiers)
    QApplication.processEvents()
