"""curveview's window (PySide6 + pyqtgraph): the only part of curveview that imports Qt.

Start it with :func:`curveview.gui.app.run`; the window is
:class:`curveview.gui.window.MainWindow`.  See ``docs/gui.md``.
"""
