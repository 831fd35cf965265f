"""Fixtures for the window's pytest-qt tests (offscreen: tests/conftest.py sets QT_QPA_PLATFORM).

Synthetic mouse drags need ``mouseRateLimit=0``: pyqtgraph otherwise drops
mouse-move events that arrive faster than 100 per second.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator

import pytest

pytest.importorskip("PySide6.QtWidgets")
pytest.importorskip("pyqtgraph")
pytest.importorskip("pytestqt")

import pyqtgraph as pg
from PySide6.QtWidgets import QApplication

from curveview.gui.app import application
from curveview.gui.window import MainWindow


@pytest.fixture()
def collect_dropped_models() -> Iterator[None]:
    """Free the editor models a test dropped when it ends, not in a later test's event loop.

    For the modules that make models with no parent (``pytestmark``).  Connected
    to their own idle timers they form reference cycles, so the garbage
    collector frees them when it next runs.  When that run came from inside a
    dropped model's own timer event (its slot allocating, in a later test's
    ``processEvents``), Qt went on with the freed timer and the process crashed:
    the model fuzz with ``--hypothesis-seed=3`` before the key-flag tests.
    Between tests nothing is being delivered.  (The window owns its one model;
    only tests drop models.)
    """
    yield
    gc.collect()


@pytest.fixture(autouse=True)
def _pyqtgraph_options() -> Iterator[None]:
    old = pg.getConfigOption("mouseRateLimit")
    pg.setConfigOptions(mouseRateLimit=0)
    yield
    pg.setConfigOptions(mouseRateLimit=old)


@pytest.fixture()
def window(qtbot) -> Iterator[MainWindow]:  # type: ignore[no-untyped-def]
    """The main window on the built-in demo, shown offscreen at 1400 x 900."""
    application()
    win = MainWindow()
    qtbot.addWidget(win)
    errors: list[tuple[str, str]] = []
    win.errors = errors  # type: ignore[attr-defined]

    def record(title: str, message: str) -> None:
        win.last_error = message
        errors.append((title, message))

    win.show_error = record
    prompts: list[str] = []
    win.prompts = prompts  # type: ignore[attr-defined]

    def discard() -> str:
        prompts.append("discard")
        return "discard"

    # pytest-qt closes the window before this fixture's teardown: never block on a dialog.
    win.ask_unsaved = discard
    win.resize(1400, 900)
    win.show()
    qtbot.waitExposed(win)
    QApplication.processEvents()
    win.frame_all()
    win.model.flush()
    QApplication.processEvents()
    yield win
