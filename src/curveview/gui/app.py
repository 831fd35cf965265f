"""Starting the window: ``curveview [FILE]`` and ``curveview --screenshot out.png [FILE]``."""

# Qt and pyqtgraph names (mouseDragEvent, sigRangeChanged...) are camelCase.

from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from curveview.gui import theme
from curveview.gui.settings import Settings
from curveview.gui.window import MainWindow

#: Size of screenshots, in pixels.
SCREENSHOT_SIZE = (1600, 1000)


def application() -> QApplication:
    """The QApplication (created once), with the dark theme."""
    app = QApplication.instance()
    if app is None:
        app = QApplication(sys.argv[:1])
        app.setApplicationName("curveview")
        theme.apply_dark_theme(app)
    assert isinstance(app, QApplication)
    return app


def run(path: str | None = None, screenshot: str | None = None) -> int:
    """Open the window on a file, or on the built-in demo.

    Parameters
    ----------
    path
        A file to open; None shows :func:`curveview.demo.demo_document`.
    screenshot
        If given, render the window, save it as a PNG there and return
        without entering the event loop (works with ``QT_QPA_PLATFORM=offscreen``).
        A screenshot uses the default settings; otherwise the window uses
        and updates the user's (:meth:`Settings.for_user`).

    Returns
    -------
    int
        The exit status: 0, or 2 when the file cannot be opened in screenshot mode.
    """
    app = application()
    # A screenshot shows the defaults, whatever this user's window remembers.
    window = MainWindow(settings=None if screenshot is not None else Settings.for_user())
    if screenshot is not None:
        window.show_error = lambda title, message: print(f"curveview: {message}", file=sys.stderr)
    if screenshot is not None:
        if path is not None and not window.open_path(path):
            return 2
        window.resize(*SCREENSHOT_SIZE)
        window.show()
        for _ in range(3):
            app.processEvents()
        window.frame_all()
        window.model.flush()
        app.processEvents()
        ok = window.export_png(Path(screenshot), whole_window=True)
        window.model.undo_stack.setClean()
        window.close()
        return 0 if ok else 1
    window.show()
    if path is not None:
        # Opened from the event loop: the window is up at once, and a long read shows its progress.
        QTimer.singleShot(0, lambda: window.open_path(path))
    return int(app.exec())
