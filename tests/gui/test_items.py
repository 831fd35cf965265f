"""Device-pixel items: the decimation of dense polylines against a per-column reference."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("PySide6.QtWidgets")

from curveview.gui.items import decimate


def reference_decimate(px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Column by column: lowest and highest y, the one nearer the column's first sample first."""
    xs: list[float] = []
    ys: list[float] = []
    columns = np.floor(px)
    i = 0
    while i < px.size:
        j = i
        while j < px.size and columns[j] == columns[i]:
            j += 1
        values = py[i:j]
        finite = values[~np.isnan(values)]
        lo = float(finite.min()) if finite.size else math.nan
        hi = float(finite.max()) if finite.size else math.nan
        first = float(values[0])
        pair = (lo, hi) if abs(first - lo) <= abs(first - hi) else (hi, lo)
        xs += [float(columns[i]) + 0.5] * 2
        ys += list(pair)
        i = j
    return np.array(xs), np.array(ys)


@pytest.mark.parametrize("seed", range(6))
def test_decimate_equals_per_column_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 3000
    px = np.sort(rng.uniform(-40.5, 300.25, n))
    py = np.cumsum(rng.normal(0, 3, n))
    py[rng.integers(0, n, 40)] = np.nan  # scattered NaN samples
    py[1000:1040] = np.nan  # whole columns of NaN: gaps
    x, y = decimate(px, py)
    rx, ry = reference_decimate(px, py)
    assert x.size < n  # it did decimate
    np.testing.assert_array_equal(x, rx)
    np.testing.assert_array_equal(y, ry)  # NaN where a column is all NaN
    assert np.isnan(y).any()


def test_sparse_polylines_are_kept() -> None:
    px = np.linspace(0.0, 1000.0, 500)
    py = np.sin(px)
    x, y = decimate(px, py)
    assert x is px and y is py
