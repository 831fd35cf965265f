"""The window's pixel tests on a 2x screen: partial repaints, line weights, PNG export.

The offscreen platform cannot show a window at 2x that is larger than its
800 x 800 screen, so these run in a child pytest under Xvfb (X11) with
``QT_SCALE_FACTOR=2``.  Without ``xvfb-run`` (``apt-get install xvfb``) the
test is skipped.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.skipif(
    shutil.which("xvfb-run") is None, reason="needs xvfb-run (apt-get install xvfb)"
)
@pytest.mark.parametrize("scale", ["2", "1.5"])
def test_the_pixel_tests_pass_on_a_high_density_screen(scale: str) -> None:
    env = {**os.environ, "QT_QPA_PLATFORM": "xcb", "QT_SCALE_FACTOR": scale}
    tests = [
        "tests/gui/test_repaint.py",
        "tests/gui/test_items.py",
        "tests/gui/test_window.py::test_export_view_png",
        "tests/gui/test_window.py::test_hovering_a_key_or_handle_shows_its_numbers_in_both_conventions",
    ]
    command = ["xvfb-run", "-a", "-s", "-screen 0 3200x2000x24", sys.executable, "-m", "pytest"]
    result = subprocess.run(
        [*command, "-q", "-p", "no:cacheprovider", *tests],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-2000:]
    assert " passed" in result.stdout and " skipped" not in result.stdout, result.stdout[-2000:]
