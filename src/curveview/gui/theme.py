"""The window's look: a dark theme as in DCC editors, and colour-blind-safe colours.

Colours come from the Okabe–Ito palette (Okabe & Ito, "Color Universal
Design"), chosen to stay distinct for the common colour-vision deficiencies:
Maya is orange, Houdini sky blue, the difference vermillion, and selection
yellow.  Each also differs from the others in lightness or in line style
(the other package's overlay is dashed), so nothing relies on hue alone.
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QApplication

MAYA = "#E69F00"  # Okabe–Ito orange
HOUDINI = "#56B4E9"  # Okabe–Ito sky blue
DIFF = "#D55E00"  # Okabe–Ito vermillion
DIFF_TEXT = "#F08A4B"  # the difference colour lightened, for text (the Differences rows)
SELECT = "#F0E442"  # Okabe–Ito yellow
KEY = "#F4F4F4"
BREAKDOWN = "#009E73"  # Okabe–Ito bluish green: Maya's breakdown keys (green in its Graph Editor)
INACTIVE = "#8A8A8A"  # handles that do not shape the curve (step, linear spans)
#: Handles: each package's hue mixed with grey, so a long handle never reads as the curve.
MAYA_HANDLE = "#CBA758"
HOUDINI_HANDLE = "#83B2CD"
BACKGROUND = "#1F2124"
PLOT_BACKGROUND = "#17191C"
FOREGROUND = "#D6D6D6"
GRID_ALPHA = 0.18
SHADE = (213, 94, 0, 46)  # non-exact segments in the difference strip
CURSOR = "#BBBBBB"

#: Marker sizes in screen pixels: big enough to grab.
KEY_SIZE = 11
HANDLE_SIZE = 9
#: Hit radius in screen pixels for keys and handles.
HIT_RADIUS = 9.0


def colour(name: str, alpha: int = 255) -> QColor:
    """A QColor from a hex name, with an alpha in 0..255."""
    c = QColor(name)
    c.setAlpha(alpha)
    return c


def package_colour(package: str) -> str:
    """Maya's or Houdini's colour."""
    return MAYA if package == "maya" else HOUDINI


def handle_colour(package: str) -> str:
    """The colour of Maya's or Houdini's handles (lighter and greyer than the curve)."""
    return MAYA_HANDLE if package == "maya" else HOUDINI_HANDLE


def apply_dark_theme(app: QApplication) -> None:
    """Fusion style with a dark palette, and pyqtgraph's colours to match."""
    app.setStyle("Fusion")
    palette = QPalette()
    window = QColor(BACKGROUND)
    base = QColor("#15171A")
    text = QColor(FOREGROUND)
    palette.setColor(QPalette.ColorRole.Window, window)
    palette.setColor(QPalette.ColorRole.WindowText, text)
    palette.setColor(QPalette.ColorRole.Base, base)
    palette.setColor(QPalette.ColorRole.AlternateBase, QColor("#1C1F23"))
    palette.setColor(QPalette.ColorRole.ToolTipBase, QColor("#2B2E33"))
    palette.setColor(QPalette.ColorRole.ToolTipText, text)
    palette.setColor(QPalette.ColorRole.Text, text)
    palette.setColor(QPalette.ColorRole.Button, QColor("#2A2D31"))
    palette.setColor(QPalette.ColorRole.ButtonText, text)
    palette.setColor(QPalette.ColorRole.BrightText, QColor(SELECT))
    palette.setColor(QPalette.ColorRole.Highlight, QColor("#3D5A73"))
    palette.setColor(QPalette.ColorRole.HighlightedText, QColor("#FFFFFF"))
    palette.setColor(QPalette.ColorRole.PlaceholderText, QColor("#7A7A7A"))
    for role in (
        QPalette.ColorRole.Text,
        QPalette.ColorRole.ButtonText,
        QPalette.ColorRole.WindowText,
    ):
        palette.setColor(QPalette.ColorGroup.Disabled, role, QColor("#6A6A6A"))
    app.setPalette(palette)
    app.setStyleSheet(
        "QToolTip { color: #E6E6E6; background: #2B2E33; border: 1px solid #555; padding: 4px; }"
        "QHeaderView::section { background: #26292D; color: #D6D6D6; padding: 3px; border: 0px;"
        " border-right: 1px solid #333; border-bottom: 1px solid #333; }"
        "QTableView { gridline-color: #30343A; }"
        "QDockWidget::title { background: #26292D; padding: 4px; }"
    )
    configure_pyqtgraph()


def configure_pyqtgraph() -> None:
    """pyqtgraph colours and options for the window.

    ``mouseRateLimit=0``: pyqtgraph's default drops (rather than merges) any
    mouse move that comes within 10 ms of the last one, so a drag that stops
    moving could leave a key or handle short of the pointer until the button
    is released.  Mouse moves that queue up while the window is busy are
    merged anyway (by Qt on X11, ``AA_CompressHighFrequencyEvents``, and by
    the window system elsewhere), so every move that arrives is kept.
    """
    pg.setConfigOptions(
        background=PLOT_BACKGROUND, foreground=FOREGROUND, antialias=True, mouseRateLimit=0
    )
