"""Docks: the curve list (with a filter, for files with hundreds of curves) and the segment report."""

# Qt and pyqtgraph names (mouseDragEvent, sigRangeChanged...) are camelCase.
# ruff: noqa: N802, N815

from __future__ import annotations

import math
from typing import Any

from PySide6.QtCore import (
    QAbstractListModel,
    QAbstractTableModel,
    QModelIndex,
    QPersistentModelIndex,
    QSortFilterProxyModel,
    Qt,
    Signal,
)
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDockWidget,
    QHeaderView,
    QLabel,
    QLineEdit,
    QListView,
    QTableView,
    QVBoxLayout,
    QWidget,
)

from curveview.gui import theme
from curveview.gui.model import EditorModel
from curveview.gui.state import RECONSTRUCTED_CODES, source_kind

_ROOT = QModelIndex()  # the invisible root, as Qt's default parent


def curve_list_label(name: str, n_keys: int) -> str:
    """The curve list's text: the attribute or parameter first, then its node, then the key count.

    Eliding a narrow list then keeps what tells curves apart (``translateX`` vs
    ``translateY`` of one node, ``tx`` vs ``ty`` of one Houdini node).  The
    package is the text's colour, and the tooltip has the full name.
    """
    name = name or "(unnamed)"
    count = f"{n_keys} key{'s' if n_keys != 1 else ''}"
    node, sep, leaf = name.rpartition("/")
    if not sep:
        node, sep, leaf = name.partition(".")  # Maya node.attr (an attr may hold dots itself)
    if sep and node and leaf:
        return f"{leaf}  —  {node}  ({count})"
    return f"{name}  ({count})"


class CurveListModel(QAbstractListModel):
    """The document's curves: name, package and key count."""

    def __init__(self, model: EditorModel, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.model = model
        model.documentReset.connect(self._reset)

    def _reset(self) -> None:
        self.beginResetModel()
        self.endResetModel()

    def rowCount(self, parent: QModelIndex | QPersistentModelIndex = _ROOT) -> int:
        """One row per curve."""
        return 0 if parent.isValid() else len(self.model.sources)

    def data(
        self, index: QModelIndex | QPersistentModelIndex, role: int = Qt.ItemDataRole.DisplayRole
    ) -> Any:
        """See :func:`curve_list_label`."""
        if not index.isValid():
            return None
        curve = self.model.sources[index.row()]
        if role == Qt.ItemDataRole.DisplayRole:
            return curve_list_label(curve.name, len(curve.keys))
        if role == Qt.ItemDataRole.ForegroundRole:
            return QColor(theme.package_colour(source_kind(curve)))
        if role == Qt.ItemDataRole.ToolTipRole:
            return f"{curve.name}\n{len(curve.keys)} keys, {curve.fps:g} fps, {source_kind(curve)} source"
        if role == Qt.ItemDataRole.UserRole:
            return curve.name
        return None


class CurveListDock(QDockWidget):
    """A dock listing the document's curves, with a filter box; choosing one shows it."""

    def __init__(self, model: EditorModel, parent: QWidget | None = None) -> None:
        super().__init__("Curves", parent)
        self.setObjectName("curves")
        self.model = model
        self.list_model = CurveListModel(model, self)
        self.proxy = QSortFilterProxyModel(self)
        self.proxy.setSourceModel(self.list_model)
        self.proxy.setFilterCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
        self.proxy.setFilterRole(Qt.ItemDataRole.UserRole)
        self.filter = QLineEdit()
        self.filter.setPlaceholderText("Filter curves (e.g. rotate, *.tx)")
        self.filter.setClearButtonEnabled(True)
        self.filter.textChanged.connect(self._filter)
        self.view = QListView()
        self.view.setModel(self.proxy)
        self.view.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.view.setUniformItemSizes(True)
        self.view.setTextElideMode(Qt.TextElideMode.ElideMiddle)
        self.view.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.view.setWordWrap(False)
        self.view.selectionModel().currentChanged.connect(self._chosen)
        self.count = QLabel()
        self.count.setStyleSheet("color: #9A9A9A; padding: 2px;")
        body = QWidget()
        layout = QVBoxLayout(body)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.filter)
        layout.addWidget(self.view, 1)
        layout.addWidget(self.count)
        self.setWidget(body)
        model.documentReset.connect(self._update_count)
        model.currentChanged.connect(self._show_current)
        self.proxy.modelReset.connect(self._update_count)

    def _filter(self, text: str) -> None:
        pattern = text.strip()
        if any(c in pattern for c in "*?["):
            self.proxy.setFilterWildcard(pattern)
        else:
            self.proxy.setFilterFixedString(pattern)
        self._update_count()

    def _update_count(self, *args: object) -> None:
        total = len(self.model.sources)
        shown = self.proxy.rowCount()
        self.count.setText(
            f"{shown} of {total} curves"
            if shown != total
            else f"{total} curve{'s' if total != 1 else ''}"
        )

    def _chosen(self, current: QModelIndex, previous: QModelIndex) -> None:
        if current.isValid():
            self.model.set_current(self.proxy.mapToSource(current).row())

    def _show_current(self, index: int) -> None:
        if index < 0:
            return
        proxy_index = self.proxy.mapFromSource(self.list_model.index(index, 0))
        if proxy_index.isValid() and self.view.currentIndex() != proxy_index:
            self.view.setCurrentIndex(proxy_index)

    def names(self) -> list[str]:
        """Names of the curves the list shows (after the filter)."""
        return [
            self.proxy.index(r, 0).data(Qt.ItemDataRole.UserRole)
            for r in range(self.proxy.rowCount())
        ]


_REPORT_COLUMNS = ("Segment", "Frames", "Maya", "Houdini", "Max |Δ|", "At frame", "Reasons")


class ReportModel(QAbstractTableModel):
    """The comparison report of the current curve, one row per segment."""

    def __init__(self, model: EditorModel, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.model = model
        self.segments: list[Any] = []

    def refresh(self) -> None:
        """Read the current curve's report."""
        self.beginResetModel()
        state = self.model.state()
        self.segments = list(state.report.segments) if state is not None else []
        self.endResetModel()

    def rowCount(self, parent: QModelIndex | QPersistentModelIndex = _ROOT) -> int:
        """One row per segment."""
        return 0 if parent.isValid() else len(self.segments)

    def columnCount(self, parent: QModelIndex | QPersistentModelIndex = _ROOT) -> int:
        """Seven columns."""
        return 0 if parent.isValid() else len(_REPORT_COLUMNS)

    def headerData(
        self, section: int, orientation: Qt.Orientation, role: int = Qt.ItemDataRole.DisplayRole
    ) -> Any:
        """Column names."""
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Horizontal:
            return _REPORT_COLUMNS[section]
        return None

    def data(
        self, index: QModelIndex | QPersistentModelIndex, role: int = Qt.ItemDataRole.DisplayRole
    ) -> Any:
        """Segment fields; non-exact rows in the difference colour."""
        if not index.isValid():
            return None
        seg = self.segments[index.row()]
        col = index.column()
        if role == Qt.ItemDataRole.DisplayRole:
            if col == 0:
                return {"pre": "pre-infinity", "post": "post-infinity"}.get(
                    seg.part, str(seg.index)
                )
            if col == 1:
                return f"{seg.start_frame:g} – {seg.end_frame:g}"
            if col == 2:
                return seg.maya_kind
            if col == 3:
                return seg.houdini_function
            if col == 4:
                return "n/a" if not math.isfinite(seg.max_abs_error) else f"{seg.max_abs_error:.3g}"
            if col == 5:
                return f"{seg.at_frame:g}"
            return "; ".join(_reason_label(r) for r in seg.reasons) or "exact"
        if role == Qt.ItemDataRole.ForegroundRole and not seg.exact:
            return QColor("#F08A4B")
        if role == Qt.ItemDataRole.ToolTipRole and col == 6:
            return "\n".join(f"{_reason_label(r)}: {r.message}" for r in seg.reasons) or "exact"
        if role == Qt.ItemDataRole.UserRole:
            return seg
        return None


def _reason_label(reason: Any) -> str:
    tag = "" if not reason.exact else " (exact)"
    if reason.code in RECONSTRUCTED_CODES or "reconstructed" in reason.message:
        tag += " [reconstructed]"
    return f"{reason.code}{tag}"


class ReportDock(QDockWidget):
    """A dock with the segment-by-segment comparison; double-click a row to frame that segment."""

    segmentChosen = Signal(float, float)

    def __init__(self, model: EditorModel, parent: QWidget | None = None) -> None:
        super().__init__("Differences", parent)
        self.setObjectName("differences")
        self.report_model = ReportModel(model, self)
        self.view = QTableView()
        self.view.setModel(self.report_model)
        self.view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.view.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.view.verticalHeader().hide()
        self.view.horizontalHeader().setStretchLastSection(True)
        self.view.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Interactive)
        for col, width in enumerate((84, 90, 70, 88, 70, 70)):
            self.view.setColumnWidth(col, width)
        self.view.doubleClicked.connect(self._chosen)
        self.setWidget(self.view)

    def refresh(self) -> None:
        """Show the current report."""
        self.report_model.refresh()

    def _chosen(self, index: QModelIndex) -> None:
        seg = self.report_model.data(index, Qt.ItemDataRole.UserRole)
        if seg is not None and math.isfinite(seg.start_frame):
            self.segmentChosen.emit(seg.start_frame, seg.end_frame)
