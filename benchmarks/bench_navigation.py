"""Navigation latency of the window: a wheel-zoom step or a pan move -> every view laid out and painted.

Offscreen (``QT_QPA_PLATFORM=offscreen``), the window at 1600 x 1000, on a
300-key and a 2,000-key weighted Maya curve.  Each timing runs from sending
the event (a wheel notch over the Maya plot, alternately in and out, or a
middle-button pan move) until the event loop has delivered every paint it
caused: both plots and the strip re-ranged, their axes laid out again, the
samples refreshed where needed, everything repainted.  Two rounds of 60 wheel
steps (whole curve in view, and zoomed in on ~40 keys) and 100 pan moves;
the medians and p25s of all of them.

No target is set for these (the issue "The window" sets one for dragging);
60 frames a second would be 16 ms.

Run: ``QT_QPA_PLATFORM=offscreen python benchmarks/bench_navigation.py``
"""

from __future__ import annotations

import math
import os
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import numpy as np
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

import curveview as cv
from curveview.demo import long_curve
from curveview.gui.window import MainWindow

sys.path.insert(0, os.path.dirname(__file__))
from bench_gui import open_window, send, small_call_speed

ROUNDS = 2
WHEEL_STEPS = 60
PAN_MOVES = 100
NONE, MIDDLE = Qt.MouseButton.NoButton, Qt.MouseButton.MiddleButton


def wheel(window: MainWindow) -> list[float]:
    """Wheel notches over the middle of the Maya plot, in and out in turn; seconds each."""
    app = QApplication.instance()
    viewport = window.maya_plot.viewport()
    centre = QPointF(viewport.width() / 2, viewport.height() / 2)
    times = []
    for i in range(WHEEL_STEPS):
        event = QWheelEvent(
            centre,
            QPointF(viewport.mapToGlobal(centre.toPoint())),
            QPoint(0, 0),
            QPoint(0, 120 if i % 2 == 0 else -120),
            NONE,
            Qt.KeyboardModifier.NoModifier,
            Qt.ScrollPhase.NoScrollPhase,
            False,
        )
        t0 = time.perf_counter()
        QApplication.sendEvent(viewport, event)
        app.processEvents()
        times.append(time.perf_counter() - t0)
    return times


def pan(window: MainWindow) -> list[float]:
    """A middle-button drag across the Maya plot, back and forth; seconds per move."""
    app = QApplication.instance()
    viewport = window.maya_plot.viewport()
    start = QPoint(viewport.width() // 2, 40)
    send(viewport, QEvent.Type.MouseMove, start, NONE, NONE)
    send(viewport, QEvent.Type.MouseButtonPress, start, MIDDLE, MIDDLE)
    app.processEvents()
    times = []
    pos = start
    for i in range(PAN_MOVES):
        pos = start + QPoint(int(30 * math.sin(i / 9)), 0)
        t0 = time.perf_counter()
        send(viewport, QEvent.Type.MouseMove, pos, NONE, MIDDLE)
        app.processEvents()
        times.append(time.perf_counter() - t0)
    send(viewport, QEvent.Type.MouseButtonRelease, pos, MIDDLE, NONE)
    app.processEvents()
    return times


def measure(window: MainWindow, n_keys: int) -> None:
    """Load an ``n_keys`` curve and print the wheel and pan figures."""
    app = QApplication.instance()
    curve = long_curve(n_keys, 11, auto_every=5, max_angle=50.0, name=f"bench.{n_keys}keys")
    window.load_document(cv.Document(curves=[curve], fps=24.0, format="bench"), None)
    app.processEvents()
    window.model.flush()
    key = n_keys // 2 + 3
    runs: dict[str, list[float]] = {
        "wheel, whole curve": [],
        "pan, whole curve": [],
        "wheel, ~40 keys": [],
    }
    for _ in range(ROUNDS):
        window.frame_all()
        app.processEvents()
        runs["wheel, whole curve"] += wheel(window)
        window.frame_all()
        app.processEvents()
        runs["pan, whole curve"] += pan(window)
        frames = window.model.state().frames
        window.frame_range(float(frames[key - 20]), float(frames[key + 20]))
        app.processEvents()
        runs["wheel, ~40 keys"] += wheel(window)
    print(f"{n_keys} keys")
    for name, times in runs.items():
        ms = np.array(times) * 1e3
        print(
            f"  {name:20s} median {np.median(ms):6.1f} ms   p25 {np.percentile(ms, 25):6.1f} ms"
            f"   p95 {np.percentile(ms, 95):6.1f} ms   ({ms.size} events)"
        )


def main() -> int:
    print(f"machine: {small_call_speed():.2f} us per small numpy call")
    window = open_window()
    for n_keys in (300, 2000):
        measure(window, n_keys)
    print(f"machine after: {small_call_speed():.2f} us per small numpy call")
    window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
