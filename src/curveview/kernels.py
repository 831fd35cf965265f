"""Vectorised Bezier/Hermite maths shared by the Maya and Houdini evaluators.

Both packages draw a curve span as a cubic Bezier whose time coordinate is not
linear in the curve parameter.  After each package's own preparation (Maya's
handle correction, Houdini's accel handles) a span is reduced to

* a time polynomial ``s(u) = A1 u + A2 u^2 + A3 u^3`` on ``u`` in [0, 1], with
  ``s`` the normalised time ``(t - t0) / (t1 - t0)``, monotonic on [0, 1];
* a value polynomial ``v(u) = C0 + C1 u + C2 u^2 + C3 u^3``;
* a flag saying whether ``u = s`` (no time solve needed).

Evaluating many samples is then: find each sample's span, solve the time
polynomial for ``u`` (Newton from a per-span lookup table, with a bisection
fallback), and evaluate the value polynomial.  All of it is numpy over whole
arrays; the only Python loop is over fixed-size chunks of samples, which keeps
the working set in cache.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Number of intervals of each span's inverse-time lookup table.
TABLE_INTERVALS = 64
#: Samples evaluated per numpy pass (keeps arrays in the CPU cache).
CHUNK = 32768
_NEWTON_STEPS = 3


@dataclass(frozen=True)
class SpanPolys:
    """Per-span polynomials of a curve, as arrays of length ``n_spans``.

    Attributes
    ----------
    t0, dt
        Span start time in seconds, and the divisor that turns ``t - t0`` into
        the polynomial's parameter: the span length for Bezier and linear
        spans, 1.0 for Hermite spans (whose polynomial is in seconds, as AnimX
        evaluates it).
    a1, a2, a3
        Coefficients of the normalised time polynomial.
    c0, c1, c2, c3
        Coefficients of the value polynomial in ``u``.
    identity
        True where ``u = s`` (the time polynomial is the identity).
    all_identity
        True when no span needs a time solve.
    """

    t0: FloatArray
    dt: FloatArray
    a1: FloatArray
    a2: FloatArray
    a3: FloatArray
    c0: FloatArray
    c1: FloatArray
    c2: FloatArray
    c3: FloatArray
    identity: NDArray[np.bool_]
    all_identity: bool

    @cached_property
    def table(self) -> FloatArray:
        """``(n_spans, TABLE_INTERVALS + 1)``: ``u`` at ``s = j / TABLE_INTERVALS``.

        Built on first use (only the sorted, many-samples-per-span path needs it),
        in one vectorised solve over every span that needs one.
        """
        m = self.t0.shape[0]
        table = np.tile(np.linspace(0.0, 1.0, TABLE_INTERVALS + 1), (m, 1))
        solve = ~self.identity
        if solve.any():
            table[solve] = build_table(self.a1[solve], self.a2[solve], self.a3[solve])
        return table


#: The span kernel's work for some samples: ``(polys, span index of each sample, seconds)``.
SpanJob = tuple[SpanPolys, NDArray[np.intp], FloatArray]


#: Time coefficients (A1, A2, A3) of ``u = s``, as a column that broadcasts against ``(3, n)``.
IDENTITY_TIME = np.array([[1.0], [0.0], [0.0]])


def identity_time_coeffs(n_spans: int) -> FloatArray:
    """``(3, n_spans)`` time coefficients of ``u = s`` for every span."""
    return IDENTITY_TIME.repeat(n_spans, axis=1)


def coefficient_rows(*rows: FloatArray | float) -> FloatArray:
    """Rows of per-span coefficients as one ``(len(rows), n_spans)`` array.

    The coefficient-major layout keeps each coefficient contiguous (what
    :func:`make_polys` packs) and costs a few assignments rather than
    ``np.stack``'s per-call work: the window a drag edits has only a handful of spans.
    The first row must be an array; the others may be scalars.
    """
    first = np.asarray(rows[0])
    out = np.empty((len(rows), first.shape[0]))
    for i, row in enumerate(rows):
        out[i] = row
    return out


def bezier_time_coeffs(a: FloatArray, b: FloatArray) -> FloatArray:
    """Power-basis coefficients of ``3(1-u)^2 u a + 3(1-u) u^2 b + u^3``.

    Parameters
    ----------
    a, b
        Normalised times of the two inner control points.

    Returns
    -------
    ndarray
        ``(3, n)`` array: rows ``A1, A2, A3``.
    """
    return coefficient_rows(3.0 * a, 3.0 * b - 6.0 * a, 3.0 * a - 3.0 * b + 1.0)


def bezier_value_coeffs(
    v0: FloatArray, p1: FloatArray, p2: FloatArray, v1: FloatArray
) -> FloatArray:
    """Power-basis coefficients of the Bernstein cubic with ordinates ``v0, p1, p2, v1``: ``(4, n)``, rows ``C0..C3``."""
    return coefficient_rows(
        v0, 3.0 * (p1 - v0), 3.0 * (v0 - 2.0 * p1 + p2), v1 - v0 + 3.0 * (p1 - p2)
    )


def _solve_bisect(
    a1: FloatArray | float,
    a2: FloatArray | float,
    a3: FloatArray | float,
    s: FloatArray,
    steps: int = 54,
) -> FloatArray:
    lo = np.zeros_like(s)
    hi = np.ones_like(s)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        f = ((a3 * mid + a2) * mid + a1) * mid - s
        below = f < 0.0
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def newton_time(
    a1: FloatArray | float,
    a2: FloatArray | float,
    a3: FloatArray | float,
    s: FloatArray,
    u: FloatArray,
    newton_steps: int = _NEWTON_STEPS,
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Newton iterations on ``A1 u + A2 u^2 + A3 u^3 = s`` from ``u`` (updated in place).

    Returns
    -------
    u, unconverged
        The iterate, and a mask of samples whose last step was not tiny.
        Newton converges quadratically, so after a step of size ``h`` the
        error is about ``K h^2``: a last step of 1e-9 leaves ~1e-18.
    """
    f = np.empty_like(u)
    fp = np.empty_like(u)
    b2 = 2.0 * np.asarray(a2)
    b3 = 3.0 * np.asarray(a3)
    with np.errstate(divide="ignore", invalid="ignore"):
        # A fixed number of steps, never one that depends on the other samples of
        # the call: a sample's value must not change with what it is evaluated beside.
        for _ in range(newton_steps):
            np.multiply(a3, u, out=f)
            f += a2
            f *= u
            f += a1
            f *= u
            f -= s
            np.multiply(b3, u, out=fp)
            fp += b2
            fp *= u
            fp += a1
            np.divide(f, fp, out=f)
            u -= f
            np.maximum(u, 0.0, out=u)
            np.minimum(u, 1.0, out=u)
        np.abs(f, out=f)
        return u, ~(f <= 1e-9)


def solve_time(
    a1: FloatArray | float,
    a2: FloatArray | float,
    a3: FloatArray | float,
    s: FloatArray,
    u_guess: FloatArray,
    newton_steps: int = _NEWTON_STEPS,
) -> FloatArray:
    """Solve ``A1 u + A2 u^2 + A3 u^3 = s`` for ``u`` in [0, 1], element-wise.

    Parameters
    ----------
    a1, a2, a3
        Time coefficients: scalars (one span) or one per sample.
    s
        Normalised times in [0, 1].
    u_guess
        Starting points (from the span's lookup table); overwritten.
    newton_steps
        Newton iterations before the convergence check.

    Returns
    -------
    ndarray
        The root in [0, 1], accurate to a few ulp.  Samples Newton did not
        settle (a flat derivative, a poor start) are finished by bisection,
        which always converges on a monotonic cubic.
    """
    u, bad = newton_time(a1, a2, a3, s, u_guess, newton_steps)
    if bad.any():
        pick = (lambda c: c[bad]) if np.ndim(a1) else (lambda c: c)
        u[bad] = _solve_bisect(pick(a1), pick(a2), pick(a3), s[bad])
    return u


def build_table(a1: FloatArray, a2: FloatArray, a3: FloatArray) -> FloatArray:
    """Per-span table of ``u`` at ``s = j / TABLE_INTERVALS``, exact to a few ulp."""
    n = a1.shape[0]
    if n == 0:
        return np.zeros((0, TABLE_INTERVALS + 1))
    grid = np.linspace(0.0, 1.0, TABLE_INTERVALS + 1)
    k = TABLE_INTERVALS + 1
    s = np.tile(grid, n)
    rows = (np.repeat(a1, k), np.repeat(a2, k), np.repeat(a3, k))
    return solve_time(*rows, s, s.copy(), newton_steps=8).reshape(n, k)


def _table_guess(table_rows: FloatArray, s: FloatArray) -> FloatArray:
    pos = s * TABLE_INTERVALS
    j = np.minimum(pos.astype(np.intp), TABLE_INTERVALS - 1)
    frac = pos - j
    if table_rows.ndim == 1:
        lo = table_rows[j]
        hi = table_rows[j + 1]
    else:
        lo = np.take_along_axis(table_rows, j[:, None], 1)[:, 0]
        hi = np.take_along_axis(table_rows, j[:, None] + 1, 1)[:, 0]
    return lo + (hi - lo) * frac


def eval_spans(polys: SpanPolys, span: NDArray[np.intp], seconds: FloatArray) -> FloatArray:
    """Evaluate the span polynomials at ``seconds``, sample ``i`` on span ``span[i]``.

    Parameters
    ----------
    polys
        The curve's span polynomials.
    span
        Span index of each sample.
    seconds
        Sample times in seconds (inside their spans).

    Returns
    -------
    ndarray
        Values, same shape as ``seconds``.
    """
    out = np.empty(seconds.shape, dtype=np.float64)
    for start in range(0, seconds.size, CHUNK):
        stop = min(start + CHUNK, seconds.size)
        idx = span[start:stop]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (seconds[start:stop] - polys.t0.take(idx)) / polys.dt.take(idx)
        u = s
        if not polys.all_identity:
            solve = ~polys.identity.take(idx)
            if solve.any():
                sub = idx[solve]
                s_sub = s[solve]
                np.minimum(np.maximum(s_sub, 0.0, out=s_sub), 1.0, out=s_sub)
                # Few samples per span on this path: start from u = s rather than build tables.
                u = s.copy()
                u[solve] = solve_time(
                    polys.a1.take(sub),
                    polys.a2.take(sub),
                    polys.a3.take(sub),
                    s_sub,
                    s_sub.copy(),
                    newton_steps=8,
                )
        out[start:stop] = (
            (polys.c3.take(idx) * u + polys.c2.take(idx)) * u + polys.c1.take(idx)
        ) * u + polys.c0.take(idx)
    return out


def eval_spans_together(
    jobs: Sequence[SpanJob],
) -> list[FloatArray]:
    """:func:`eval_spans` of several curves in one pass, for few samples.

    Each job is ``(polys, span, seconds)``.  The spans of all jobs are put
    end to end and evaluated with one set of numpy calls; every operation is
    element-wise with a fixed number of Newton steps, so each value is, bit
    for bit, the one :func:`eval_spans` gives for its own job.  Worth it when
    the calls' fixed cost outweighs the work: both packages' few samples
    after a drag's edit (two Newton solves cost twice one).

    Returns
    -------
    list of ndarray
        The values of each job, in order.
    """
    total = sum(seconds.size for _, _, seconds in jobs)
    if len(jobs) < 2 or total > CHUNK:
        return [eval_spans(*job) for job in jobs]

    def joined(name: str) -> NDArray[Any]:
        return np.concatenate([getattr(polys, name) for polys, _, _ in jobs])

    merged = SpanPolys(
        t0=joined("t0"),
        dt=joined("dt"),
        a1=joined("a1"),
        a2=joined("a2"),
        a3=joined("a3"),
        c0=joined("c0"),
        c1=joined("c1"),
        c2=joined("c2"),
        c3=joined("c3"),
        identity=joined("identity"),
        all_identity=all(polys.all_identity for polys, _, _ in jobs),
    )
    spans, bounds, offset = [], [0], 0
    for polys, span, seconds in jobs:
        spans.append(span + offset if offset else span)
        offset += polys.t0.size
        bounds.append(bounds[-1] + seconds.size)
    values = eval_spans(merged, np.concatenate(spans), np.concatenate([j[2] for j in jobs]))
    return [values[a:b] for a, b in pairwise(bounds)]


def eval_sorted(polys: SpanPolys, key_seconds: FloatArray, seconds: FloatArray) -> FloatArray:
    """Evaluate at sorted times inside ``[key_seconds[0], key_seconds[-1]]``, one numpy pass per span.

    Each span's samples are a contiguous slice, so its coefficients are
    scalars: no gathers.  Use it when there are many samples per span.
    """
    out = np.empty(seconds.shape, dtype=np.float64)
    n_spans = key_seconds.size - 1
    bounds = np.empty(n_spans + 1, dtype=np.intp)
    bounds[0] = 0
    bounds[-1] = seconds.size
    bounds[1:-1] = np.searchsorted(seconds, key_seconds[1:-1], side="left")
    t0, dt = polys.t0, polys.dt
    # Samples Newton did not settle, finished together by one bisection at the end.
    retry_index: list[NDArray[np.intp]] = []
    retry_span: list[NDArray[np.intp]] = []
    retry_s: list[FloatArray] = []
    for i in np.flatnonzero(bounds[1:] > bounds[:-1]):
        lo, hi = bounds[i], bounds[i + 1]
        s = seconds[lo:hi] - t0[i]
        s /= dt[i]
        if polys.identity[i]:
            u = s
        else:
            np.maximum(s, 0.0, out=s)
            np.minimum(s, 1.0, out=s)
            u, bad = newton_time(
                polys.a1[i], polys.a2[i], polys.a3[i], s, _table_guess(polys.table[i], s)
            )
            if bad.any():
                where = np.flatnonzero(bad)
                retry_index.append(where + lo)
                retry_span.append(np.full(where.size, i, dtype=np.intp))
                retry_s.append(s[where])
        out[lo:hi] = _value(polys, int(i), u)
    if retry_index:
        index = np.concatenate(retry_index)
        span = np.concatenate(retry_span)
        u = _solve_bisect(polys.a1[span], polys.a2[span], polys.a3[span], np.concatenate(retry_s))
        out[index] = ((polys.c3[span] * u + polys.c2[span]) * u + polys.c1[span]) * u + polys.c0[
            span
        ]
    return out


def _value(polys: SpanPolys, i: int, u: FloatArray) -> FloatArray:
    value = polys.c3[i] * u
    value += polys.c2[i]
    value *= u
    value += polys.c1[i]
    value *= u
    value += polys.c0[i]
    return value


def make_polys(
    t0: FloatArray,
    divisor: FloatArray,
    time_coeffs: FloatArray,
    value_coeffs: FloatArray,
    identity: NDArray[np.bool_],
) -> SpanPolys:
    """Pack per-span coefficients into a :class:`SpanPolys` (lookup tables are built on first use).

    ``time_coeffs`` is ``(3, n_spans)`` (rows ``A1..A3``) and ``value_coeffs``
    ``(4, n_spans)`` (rows ``C0..C3``), as :func:`coefficient_rows` lays them out.
    """
    a1, a2, a3 = np.ascontiguousarray(time_coeffs, dtype=np.float64)
    c0, c1, c2, c3 = np.ascontiguousarray(value_coeffs, dtype=np.float64)
    return SpanPolys(
        t0=np.ascontiguousarray(t0, dtype=np.float64),
        dt=np.ascontiguousarray(divisor, dtype=np.float64),
        a1=a1,
        a2=a2,
        a3=a3,
        c0=c0,
        c1=c1,
        c2=c2,
        c3=c3,
        identity=np.ascontiguousarray(identity),
        all_identity=bool(identity.all()),
    )


def span_index(key_seconds: FloatArray, seconds: FloatArray) -> NDArray[np.intp]:
    """The span whose left key is at or before each time, clipped to the spans."""
    span = np.searchsorted(key_seconds, seconds, side="right") - 1
    np.minimum(np.maximum(span, 0, out=span), key_seconds.size - 2, out=span)
    return span


def takes_gathered_path(key_seconds: FloatArray, seconds: FloatArray) -> bool:
    """Whether 1-d ``seconds`` all lie within the keys and are evaluated per sample (:func:`eval_spans`).

    The evaluators take :func:`eval_sorted` instead for many sorted samples
    per span, and other paths for one key or for times outside the keys.
    """
    n = key_seconds.size
    if n < 2 or seconds.ndim != 1 or seconds.size == 0:
        return False
    if not (seconds.min() >= key_seconds[0] and seconds.max() <= key_seconds[-1]):
        return False
    return not (is_sorted(seconds) and should_use_sorted(seconds.size, n - 1))


def should_use_sorted(n_samples: int, n_spans: int) -> bool:
    """Whether per-span slices beat per-sample gathers (many samples per span)."""
    return n_spans > 0 and n_samples >= 256 * n_spans


def is_sorted(seconds: FloatArray) -> bool:
    """True when the samples are in non-decreasing order."""
    return seconds.size < 2 or bool((seconds[1:] >= seconds[:-1]).all())


def fold_time(
    t: FloatArray, t_first: float, t_last: float, oscillate: bool, is_pre: bool
) -> tuple[FloatArray, FloatArray]:
    """Fold times outside ``[t_first, t_last]`` back into it, as Maya's cycle and oscillate do.

    Parameters
    ----------
    t
        Times in seconds, all before ``t_first`` (``is_pre``) or after ``t_last``.
    t_first, t_last
        The keyed range, with ``t_last > t_first``.
    oscillate
        Mirror every other cycle (oscillate) rather than repeat (cycle).
    is_pre
        Whether the times are before the first key.

    Returns
    -------
    tau, k
        The folded times, and the 1-based cycle number of each time (for the
        value offset of cycle-with-offset).  SEMANTICS §3 "Infinity".
    """
    length = t_last - t_first
    r = (t - (t_first if is_pre else t_last)) / length
    phase = np.abs(r - np.trunc(r)) * length
    k = np.abs(np.trunc(r)) + 1.0
    if not oscillate:
        tau = t_last - phase if is_pre else t_first + phase
    else:
        odd = np.fmod(k, 2.0) == 1.0
        if is_pre:
            tau = np.where(odd, t_first + phase, t_last - phase)
        else:
            tau = np.where(odd, t_last - phase, t_first + phase)
    return np.asarray(tau), k
