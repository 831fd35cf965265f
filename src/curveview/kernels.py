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

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Number of intervals of each span's inverse-time lookup table.
TABLE_INTERVALS = 32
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
    time_coeffs
        ``(n_spans, 3)``: ``A1, A2, A3`` of the normalised time polynomial.
    value_coeffs
        ``(n_spans, 4)``: ``C0..C3`` of the value polynomial in ``u``.
    identity
        True where ``u = s`` (the time polynomial is the identity).
    table
        ``(n_spans, TABLE_INTERVALS + 1)``: ``u`` at ``s = j / TABLE_INTERVALS``.
    """

    t0: FloatArray
    dt: FloatArray
    time_coeffs: FloatArray
    value_coeffs: FloatArray
    identity: NDArray[np.bool_]
    table: FloatArray


def bezier_time_coeffs(a: FloatArray, b: FloatArray) -> FloatArray:
    """Power-basis coefficients of ``3(1-u)^2 u a + 3(1-u) u^2 b + u^3``.

    Parameters
    ----------
    a, b
        Normalised times of the two inner control points.

    Returns
    -------
    ndarray
        ``(n, 3)`` array of ``A1, A2, A3``.
    """
    return np.stack([3.0 * a, 3.0 * b - 6.0 * a, 3.0 * a - 3.0 * b + 1.0], axis=-1)


def bezier_value_coeffs(v0: FloatArray, p1: FloatArray, p2: FloatArray, v1: FloatArray) -> FloatArray:
    """Power-basis coefficients of the Bernstein cubic with ordinates ``v0, p1, p2, v1``."""
    return np.stack(
        [v0, 3.0 * (p1 - v0), 3.0 * (v0 - 2.0 * p1 + p2), v1 - v0 + 3.0 * (p1 - p2)],
        axis=-1,
    )


def _solve_bisect(coeffs: FloatArray, s: FloatArray, steps: int = 64) -> FloatArray:
    lo = np.zeros_like(s)
    hi = np.ones_like(s)
    a1, a2, a3 = coeffs[:, 0], coeffs[:, 1], coeffs[:, 2]
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        f = ((a3 * mid + a2) * mid + a1) * mid - s
        below = f < 0.0
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def solve_time(coeffs: FloatArray, s: FloatArray, u_guess: FloatArray) -> FloatArray:
    """Solve ``A1 u + A2 u^2 + A3 u^3 = s`` for ``u`` in [0, 1], element-wise.

    Parameters
    ----------
    coeffs
        ``(n, 3)`` time coefficients, one row per sample.
    s
        Normalised times in [0, 1].
    u_guess
        Starting points (from the span's lookup table).

    Returns
    -------
    ndarray
        The root in [0, 1], accurate to a few ulp.
    """
    a1, a2, a3 = coeffs[:, 0], coeffs[:, 1], coeffs[:, 2]
    u = u_guess
    step = np.zeros_like(u)
    for _ in range(_NEWTON_STEPS):
        f = ((a3 * u + a2) * u + a1) * u - s
        fp = (3.0 * a3 * u + 2.0 * a2) * u + a1
        with np.errstate(divide="ignore", invalid="ignore"):
            step = f / fp
        u = np.clip(u - step, 0.0, 1.0)
    # Samples whose last step was not tiny (flat derivative, poor start) are
    # finished by bisection, which always converges on a monotonic cubic.
    bad = ~(np.abs(step) <= 1e-13)
    if np.any(bad):
        u[bad] = _solve_bisect(coeffs[bad], s[bad])
    return u


def build_table(coeffs: FloatArray) -> FloatArray:
    """Per-span table of ``u`` at ``s = j / TABLE_INTERVALS`` (bisection, exact to ulp)."""
    n = coeffs.shape[0]
    s_grid = np.linspace(0.0, 1.0, TABLE_INTERVALS + 1)
    if n == 0:
        return np.zeros((0, TABLE_INTERVALS + 1))
    rows = np.repeat(coeffs, TABLE_INTERVALS + 1, axis=0)
    s = np.tile(s_grid, n)
    return _solve_bisect(rows, s).reshape(n, TABLE_INTERVALS + 1)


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
            s = (seconds[start:stop] - polys.t0[idx]) / polys.dt[idx]
        u = s
        solve = ~polys.identity[idx]
        if np.any(solve):
            sub = idx[solve]
            s_sub = np.clip(s[solve], 0.0, 1.0)
            pos = s_sub * TABLE_INTERVALS
            j = np.minimum(pos.astype(np.intp), TABLE_INTERVALS - 1)
            frac = pos - j
            lo = polys.table[sub, j]
            hi = polys.table[sub, j + 1]
            guess = lo + (hi - lo) * frac
            u = s.copy()
            u[solve] = solve_time(polys.time_coeffs[sub], s_sub, guess)
        c = polys.value_coeffs[idx]
        out[start:stop] = ((c[:, 3] * u + c[:, 2]) * u + c[:, 1]) * u + c[:, 0]
    return out
