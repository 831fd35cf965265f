"""Device-pixel items: the decimation of dense polylines against a per-column reference; lines and markers in a partial repaint."""

from __future__ import annotations

import functools
import itertools
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("PySide6.QtWidgets")

from curveview.gui.items import DASH_CELL, Markers, PixelCurve, dash_pieces, decimate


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


def _paint_item(
    item: object,
    exposed: tuple[float, float, float, float] | None,
    shift: tuple[float, float] = (20.0, 180.0),
) -> bytes:
    """Paint an item into an image through a view transform, as QGraphicsView does for an exposed rect (or all)."""
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QImage, QPainter, QTransform
    from PySide6.QtWidgets import QStyleOptionGraphicsItem

    image = QImage(320, 200, QImage.Format.Format_ARGB32_Premultiplied)
    image.fill(0)
    view = QTransform(4.0, 0.0, 0.0, -3.0, *shift)  # frames -> pixels, value up
    painter = QPainter(image)
    option = QStyleOptionGraphicsItem()
    if exposed is not None:
        device = QRectF(*exposed)
        painter.setClipRect(device)
        option.exposedRect = view.inverted()[0].mapRect(device)
    painter.setTransform(view)
    item.paint(painter, option, None)  # type: ignore[attr-defined]
    painter.end()
    return bytes(image.constBits())


def _paint_markers(markers: Markers, exposed: tuple[float, float, float, float] | None) -> bytes:
    return _paint_item(markers, exposed)


def _clipped(image_bytes: bytes, exposed: tuple[float, float, float, float]) -> bytes:
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QImage, QPainter

    full = QImage(image_bytes, 320, 200, QImage.Format.Format_ARGB32_Premultiplied)
    clipped = QImage(320, 200, QImage.Format.Format_ARGB32_Premultiplied)
    clipped.fill(0)
    p = QPainter(clipped)
    p.setClipRect(QRectF(*exposed))
    p.drawImage(0, 0, full)
    p.end()
    return bytes(clipped.constBits())


def test_markers_in_time_order_pick_what_a_full_paint_draws(qapp) -> None:  # type: ignore[no-untyped-def]
    """Markers in time order (the exposed ones picked by a slice) and the same markers shuffled
    (picked by comparisons) each paint an exposed rect exactly as their paint of every marker,
    clipped to it."""
    rng = np.random.default_rng(3)
    n = 900
    x = np.sort(rng.uniform(-10.0, 80.0, n))
    y = rng.uniform(-5.0, 65.0, n)
    y[::97] = np.nan
    order = rng.permutation(n)
    style = [("o", 7, "#e69f00", "#ffffff")]
    in_order, shuffled = Markers(style), Markers(style)
    in_order.setData(x, y, update=False)
    shuffled.setData(x[order], y[order], update=False)
    assert in_order._x_sorted and not shuffled._x_sorted
    full = {id(m): _paint_markers(m, None) for m in (in_order, shuffled)}
    for exposed in ((100.0, 40.0, 30.0, 50.0), (0.0, 0.0, 12.0, 200.0), (250.0, 150.0, 70.0, 50.0)):
        for markers in (in_order, shuffled):
            assert _paint_markers(markers, exposed) == _clipped(full[id(markers)], exposed), exposed
    assert _paint_markers(in_order, (100.0, 40.0, 30.0, 50.0)) != _paint_markers(
        in_order, (200.0, 40.0, 30.0, 50.0)
    )  # the rects hold different markers


def _paint_curve(curve: PixelCurve, exposed: tuple[float, float, float, float] | None) -> bytes:
    return _paint_item(curve, exposed, shift=(10.0, 190.0))


def _evenly_dense(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Three samples a pixel column across the line: decimated when drawn whole."""
    x = np.sort(rng.uniform(0.0, 75.0, 900))
    return x, 30.0 + 20.0 * np.sin(x / 3.0) + rng.normal(0.0, 2.0, x.size)


def _dense_in_one_place(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Sparse on the whole (not decimated when drawn whole) but 20 samples a column in 5 frames."""
    x = np.sort(np.concatenate([np.linspace(0.0, 75.0, 300), rng.uniform(30.0, 35.0, 400)]))
    return x, 30.0 + 20.0 * np.sin(x / 3.0) + rng.normal(0.0, 2.0, x.size)


@pytest.mark.parametrize("make", [_evenly_dense, _dense_in_one_place])
@pytest.mark.parametrize("width", [1, 2])
def test_a_partial_repaint_of_a_line_draws_what_a_full_paint_draws(qapp, make, width) -> None:  # type: ignore[no-untyped-def]
    """Whether a line is decimated is decided on the whole line, not on the part a repaint exposes.

    A narrow exposed rect holds few samples, a wide one many; either way its
    pixels must be those of the whole line painted and clipped to it (a drag
    repaints only such rects, and what it leaves must match a fresh paint).
    """
    x, y = make(np.random.default_rng(7))
    curve = PixelCurve("#e69f00", width=width)
    curve.setData(x, y, update=False)
    full = _paint_curve(curve, None)
    for exposed in ((140.0, 0.0, 6.0, 200.0), (130.0, 0.0, 40.0, 200.0), (20.0, 0.0, 3.0, 200.0)):
        assert _paint_curve(curve, exposed) == _clipped(full, exposed), exposed
    assert _paint_curve(curve, (140.0, 0.0, 6.0, 200.0)) != _clipped(full, (20.0, 0.0, 3.0, 200.0))


@pytest.mark.parametrize("dpr", [1.0, 1.5, 2.0, 2.5])
def test_a_two_pixel_line_looks_the_same_on_a_high_density_screen(dpr: float) -> None:
    """Across a 2-pixel line, coverage rises to one peak and falls (no stripe), and its ink is what it is at 1x."""
    from PySide6.QtGui import QImage, QPainter, QTransform

    image = QImage(int(200 * dpr), int(120 * dpr), QImage.Format.Format_ARGB32_Premultiplied)
    image.setDevicePixelRatio(dpr)
    image.fill(0)
    item = PixelCurve("#E69F00", width=2)
    frames = np.linspace(0.0, 40.0, 400)
    item.setData(frames, 100.0 * np.tanh((frames - 20.0) / 3.0))  # steep in the middle
    painter = QPainter(image)
    painter.setTransform(QTransform(5.0, 0.0, 0.0, -0.5, 0.0, 60.0))  # logical pixels
    item.paint(painter, None, None)
    painter.end()
    ink, cores = [], []
    for row in range(image.height()):
        alpha = np.array([image.pixelColor(x, row).alpha() for x in range(image.width())])
        covered = np.flatnonzero(alpha)
        if not covered.size:
            continue
        inside = alpha[covered[0] : covered[-1] + 1]
        ink.append(inside.sum() / 255.0 / dpr)  # logical pixels of ink across the line
        if inside.size <= 6 * dpr:  # a row across the steep part
            cores.append(int(inside.max()))
    # At 1x a row across the steep part holds about 1.7 px of ink (three passes 0.7 px
    # apart) with a solid core; passes a device pixel wide, 1.4 device pixels apart, held
    # 1.1 px, the core of many rows only partly covered.
    assert 1.55 <= float(np.median(ink)) <= 1.9, np.median(ink)
    assert len(cores) > 20 and min(cores) >= 200, sorted(cores)[:5]  # 222 at 1x


def _steep_with_a_gap(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Sparse, steep in places (long dashes across few columns), a NaN gap and a vertical step."""
    x = np.sort(np.concatenate([np.linspace(0.0, 75.0, 160), [40.0, 40.0]]))
    y = 30.0 + 25.0 * np.tanh((x - 20.0) / 2.0) + 0.3 * x
    y[np.searchsorted(x, 40.0) :] -= 15.0  # a step at frame 40 (two samples there)
    y[(x > 55.0) & (x < 58.0)] = np.nan
    return x, y


@pytest.mark.parametrize("make", [_evenly_dense, _dense_in_one_place, _steep_with_a_gap])
@pytest.mark.parametrize("origin", [10.0, 10.4])
def test_a_partial_repaint_of_a_dashed_line_draws_what_a_full_paint_draws(
    qapp, make, origin
) -> None:  # type: ignore[no-untyped-def]
    """The other package's dashed overlay: any exposed rect gets the dashes of the whole line.

    The rects start and end inside dash cells and across their boundaries
    (device x = origin + 80 k, the view's x = 0 being at ``origin``; off a
    whole pixel, a decimation column straddles each boundary).
    """
    x, y = make(np.random.default_rng(7))
    curve = PixelCurve("#56b4e9", width=1, dash=True)
    curve.setData(x, y, update=False)
    paint = functools.partial(_paint_item, curve, shift=(origin, 190.0))
    full = paint(None)
    rects = (
        (140.0, 0.0, 6.0, 200.0),
        (85.0, 20.0, 12.0, 120.0),
        (130.0, 0.0, 40.0, 200.0),
        (20.0, 0.0, 3.0, 200.0),
        (236.0, 0.0, 90.0, 200.0),
        (0.0, 60.0, 320.0, 30.0),
    )
    for exposed in rects:
        assert paint(exposed) == _clipped(full, exposed), exposed
    assert paint(rects[0]) != _clipped(full, rects[3])  # the rects hold different dashes


@pytest.mark.parametrize("origin", [0.0, 10.4, -333.3])
def test_dash_pieces_start_at_each_cell_boundary_whatever_the_slice(origin: float) -> None:
    """Each piece runs from the last sample before a cell boundary to the last before the next
    (or the line's ends), and any slice of the line has the pieces the whole line has there."""
    rng = np.random.default_rng(1)
    px = np.sort(rng.uniform(-50.0, 700.0, 400))
    px[300:] = np.sort(rng.uniform(px[299] + 200.0, 1400.0, 100))  # a segment across cells
    py = rng.uniform(0.0, 300.0, px.size)
    ranges, strokes = dash_pieces(px, py, origin, steps=False)
    assert strokes == []
    cell = np.floor((px - origin) / DASH_CELL)
    assert ranges[0][0] == 0 and ranges[-1][1] == px.size - 1
    for (_, b), (c, _) in itertools.pairwise(ranges):
        assert b == c  # consecutive pieces share a sample
        assert cell[b + 1] > cell[b]  # and the segment after it crosses a boundary
    for a, b in ranges:
        assert b > a and cell[a + 1] == cell[b]  # after its first sample, a piece is one cell
    assert len(ranges) == np.count_nonzero(np.diff(cell)) + 1
    for i0, i1 in ((0, 57), (13, 220), (150, 151 + 90), (290, 400), (299, 302)):
        part, _ = dash_pieces(px[i0:i1], py[i0:i1], origin, steps=False)
        part_shifted = {(a + i0, b + i0) for a, b in part}
        inside = [(a, b) for a, b in ranges if a >= i0 and b <= i1 - 1]
        assert set(inside) <= part_shifted, (i0, i1)


def test_a_spike_up_and_down_is_dashed_from_the_top_both_ways() -> None:
    """A stepnext key's spike: the up and the down stroke are drawn on their own, downwards
    from the same top point, so their dashes coincide instead of filling each other's gaps."""
    px = np.array([100.0, 149.9999, 150.0, 150.0001, 200.0])
    py = np.array([200.0, 200.0, 40.0, 250.0, 250.0])
    ranges, strokes = dash_pieces(px, py, 0.0)
    assert strokes == [1, 2]  # the segments up to the spike's top and down from it
    # The flat parts either side are pieces, cut again where the line crosses x = 160.
    assert ranges == [(0, 1), (3, 4)]
    # Without the steps rule (a decimated line's columns) the spike is in its piece.
    assert dash_pieces(px, py, 0.0, steps=False) == ([(0, 3), (3, 4)], [])


def test_a_dashed_line_draws_a_spike_s_two_strokes_alike(qapp) -> None:  # type: ignore[no-untyped-def]
    """The overlay's spike (up and back down on one column) shows gaps, as a dashed line should."""
    x = np.array([0.0, 19.99999, 20.0, 20.00001, 40.0])
    y = np.array([10.0, 10.0, 55.0, 5.0, 5.0])
    curve = PixelCurve("#ffffff", width=1, dash=True)
    curve.setData(x, y, update=False)
    image = np.frombuffer(_paint_curve(curve, None), np.uint8).reshape(200, 320, 4)
    column = image[:, 90, 3].astype(int)  # x = 20 frames -> 10 + 4 * 20 device px (and its
    column = np.maximum(column, image[:, 89, 3])  # antialiased neighbour)
    rows = np.flatnonzero(column)
    span = column[rows[0] : rows[-1] + 1]
    assert rows[-1] - rows[0] > 120  # the spike: 50 units * 3 px
    assert np.count_nonzero(span < 40) > 30, "the spike's strokes must leave the dash gaps open"


MAX_EXAMPLES = int(os.environ.get("CURVEVIEW_FUZZ_EXAMPLES", "80"))


@settings(
    max_examples=MAX_EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    data=st.data(),
    n=st.integers(2, 400),
    origin=st.floats(-50.0, 50.0),
    dense=st.booleans(),
    line=st.sampled_from([(1, True), (1, False), (2, False)]),
)
def test_any_exposed_rect_of_a_line_is_what_a_full_paint_draws(
    qapp,  # type: ignore[no-untyped-def]
    data: st.DataObject,
    n: int,
    origin: float,
    dense: bool,
    line: tuple[int, bool],
) -> None:
    """Random lines (steps, gaps, repeated frames, dense or sparse), view offsets and rects;
    dashed (the overlay) and solid, 1 and 2 pixels wide."""
    seed = data.draw(st.integers(0, 2**32 - 1), label="seed")
    rng = np.random.default_rng(seed)
    span = 75.0 if not dense else 75.0 * n / 1200.0
    x = np.sort(rng.uniform(0.0, span, n))
    if n > 10:
        x[n // 3 : n // 3 + 2] = x[n // 3]  # a step: two samples at one frame
    y = 30.0 + 25.0 * np.sin(x / rng.uniform(0.5, 6.0)) + rng.normal(0.0, 3.0, n)
    if data.draw(st.booleans(), label="gap") and n > 4:
        y[rng.integers(0, n, 2)] = np.nan
    curve = PixelCurve("#56b4e9", width=line[0], dash=line[1])
    curve.setData(x, y, update=False)
    paint = functools.partial(_paint_item, curve, shift=(10.0 + origin, 190.0))
    full = paint(None)
    left = data.draw(st.floats(0.0, 310.0), label="left")
    width = data.draw(st.floats(1.0, 120.0), label="width")
    top = data.draw(st.floats(0.0, 190.0), label="top")
    height = data.draw(st.floats(1.0, 200.0), label="height")
    exposed = (left, top, width, height)
    assert paint(exposed) == _clipped(full, exposed)


def test_two_samples_a_hair_apart_on_a_slope_are_not_a_step() -> None:
    """Only a segment at least a device pixel tall is drawn as a step of its own."""
    px = np.array([0.0, 10.0, 10.01, 20.0])
    py = np.array([0.0, 30.0, 30.03, 60.0])  # steep, but the hair is 0.03 px tall
    assert dash_pieces(px, py, 1000.0) == ([(0, 3)], [])
    py[2] = 31.0  # a pixel tall: a step
    assert dash_pieces(px, py, 1000.0) == ([(0, 1), (2, 3)], [1])
