"""One curve as both packages see it: an immutable snapshot the window renders.

This module imports no Qt.  A :class:`CurveState` holds

* the *source* curve (a :class:`~curveview.maya.MayaCurve` for a Maya
  document, a :class:`~curveview.houdini.HoudiniChannel` for a Houdini one),
  which is the truth;
* the other package's curve, derived from it with :func:`curveview.bridge.to_houdini`
  or :func:`curveview.bridge.to_maya`;
* per-key arrays of the resolved numbers both sides show (Maya angles and
  weights, Houdini slopes and accels), so that the table and the plots never
  ask a 2,000-key curve to re-resolve itself while a handle is dragged.

Edits never mutate a state: :meth:`CurveState.with_source_keys` returns a new
state.  It re-resolves only the keys an edit can reach (tangents Maya computes
depend on the neighbouring keys, so an edit of keys ``lo..hi`` reaches keys
``lo-1..hi+1`` and the spans around them) through small windows of the curves,
which the core evaluates exactly as it evaluates the whole curve.  The
undo stack keeps the states themselves, so undo restores every number exactly.
"""

from __future__ import annotations

import math
import warnings
import weakref
from collections.abc import Collection, Sequence
from dataclasses import dataclass, fields, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from curveview import bridge
from curveview.bridge import Reason, SegmentReport, compare, evaluate_both, to_houdini, to_maya
from curveview.convert import houdini_to_maya, maya_to_houdini
from curveview.houdini import (
    APPROXIMATE_FUNCTIONS,
    HoudiniChannel,
    HoudiniKey,
    UnevaluatedExpressionWarning,
    function_name,
    untied_in_file,
)
from curveview.maya import (
    KEY_FLAGS,
    RECONSTRUCTED_TYPES,
    SPAN_CURVE,
    SPAN_LINEAR,
    SPAN_STEP,
    SPAN_STEPNEXT,
    MayaCurve,
    MayaKey,
)

FloatArray = NDArray[np.float64]
Curve = MayaCurve | HoudiniChannel
NonWeighted = Literal["default_accel", "seed"]

MAYA = "maya"
HOUDINI = "houdini"

#: Infinity modes whose values depend on the whole curve (time is folded).
_FOLDING_MAYA = frozenset({"cycle", "cycle_relative", "oscillate"})
_FOLDING_HOUDINI = frozenset({"cycle", "cycleoffset", "oscillate"})
#: Curves up to this many keys get their comparison from one call of bridge.compare
#: (longer ones are compared in windows, which bounds the memory of the 16-per-frame grid).
FULL_COMPARE_KEYS = 5000
#: After a local edit of a curve with more keys than this, only the segments the edit
#: reaches are compared again (spliced into the previous report).
SPLICE_MIN_KEYS = 400
#: Keys per window when a long curve's comparison is computed in windows.
COMPARE_WINDOW_KEYS = 96
#: Frames either side of a key where the window samples a jump (step, stepnext, untied).
JUMP_EPS_FRAMES = 1e-6


def source_kind(curve: Curve) -> str:
    """``"maya"`` or ``"houdini"``: which package a curve belongs to."""
    return MAYA if isinstance(curve, MayaCurve) else HOUDINI


@dataclass(frozen=True)
class DiffReport:
    """The comparison the window shows: per-segment reports and the largest difference.

    Attributes
    ----------
    segments
        :class:`curveview.bridge.SegmentReport` per segment, then the pre- and
        post-infinity ranges when an infinity mode other than constant is used.
    max_abs_error
        Largest ``|Maya - Houdini|`` over all segments (NaN segments ignored).
    at_frame
        Frame of that difference.
    """

    segments: tuple[SegmentReport, ...]
    max_abs_error: float
    at_frame: float

    @staticmethod
    def from_segments(segments: Sequence[SegmentReport]) -> DiffReport:
        """Build a report, taking the largest difference from the segments (first one wins ties)."""
        ordered = tuple(segments)
        best, at = -1.0, math.nan
        for seg in sorted(ordered, key=_segment_order):
            if math.isfinite(seg.max_abs_error) and seg.max_abs_error > best:
                best, at = seg.max_abs_error, seg.at_frame
        return DiffReport(ordered, best if best >= 0.0 else math.nan, at)

    def segment_at(self, frame: float) -> SegmentReport | None:
        """The segment (or infinity range) that contains ``frame``, if any.

        A key's own frame belongs to the segment that starts there (where a
        stepnext or an untied jump shows its difference).
        """
        body = [s for s in self.segments if s.part == "segment"]
        if body and frame < body[0].start_frame:
            return next((s for s in self.segments if s.part == "pre"), None)
        if body and frame > body[-1].end_frame:
            return next((s for s in self.segments if s.part == "post"), None)
        inside = [s for s in body if s.start_frame <= frame <= s.end_frame]
        if not inside:
            return None
        return inside[-1] if frame == inside[-1].start_frame else inside[0]

    @property
    def reasons(self) -> tuple[bridge.Reason, ...]:
        """Every reason of every segment."""
        return tuple(r for s in self.segments for r in s.reasons)


def _segment_order(seg: SegmentReport) -> tuple[int, float]:
    return (
        {"pre": 0, "segment": 1, "post": 2}[seg.part],
        seg.start_frame if seg.part != "pre" else -math.inf,
    )


# Reason codes that rest on a reconstructed rule (SEMANTICS "reconstructed").
RECONSTRUCTED_CODES = frozenset(
    {"regressing_handle", "reconstructed_tangent", "reconstructed_function"}
)


def reconstructed_notes(report: DiffReport) -> list[str]:
    """Short labels of the reconstructed rules that affect a report's curves."""
    notes: list[str] = []
    codes = {r.code for r in report.reasons}
    if "regressing_handle" in codes:
        notes.append("regressing-handle correction in Houdini")
    if "reconstructed_tangent" in codes:
        notes.append("clamped/plateau tangents")
    if "reconstructed_function" in codes:
        notes.append("ease() functions")
    if any(r.code == "infinity" and "reconstructed" in r.message for r in report.reasons):
        notes.append("Houdini cycle folding")
    return notes


class CurveState:
    """An immutable snapshot of one curve as Maya and as Houdini see it.

    Build one with :func:`build_state`; derive edited ones with
    :meth:`with_source_keys` (local) or :meth:`with_source` (whole curve).

    Attributes
    ----------
    kind
        ``"maya"`` or ``"houdini"``: which side is the source.
    maya, houdini
        The two curves; one of them is the source, the other derived.
    non_weighted
        The rule used for non-weighted Maya curves (``bridge.to_houdini``).
    frames
        Key frames (both packages use the same frame numbers).
    maya_values, maya_in_angle, maya_in_weight, maya_out_angle, maya_out_weight
        Resolved Maya numbers per key: angles in degrees in (frames, value)
        space, weights as handle lengths in (frames, value) space (on
        non-weighted curves the Hermite span's effective handle).
    maya_in_computed, maya_out_computed
        True where Maya computes the tangent from its type.
    maya_kinds
        Span kinds (``curveview.maya.SPAN_*``), one per span.
    h_values, h_in_values
        Houdini values leaving and entering each key.
    h_in_slope, h_out_slope
        Houdini slopes, value per second.
    h_in_accel, h_out_accel
        Resolved Houdini accels (defaults filled in), handle lengths in (seconds, value).
    h_functions
        Per segment, the evaluated function name or None for an unevaluated expression.
    """

    __slots__ = (
        "__weakref__",
        "_active",
        "_block",
        "_changed",
        "_report",
        "_report_base",
        "_window",
        "frames",
        "h_functions",
        "h_in_accel",
        "h_in_slope",
        "h_in_values",
        "h_out_accel",
        "h_out_slope",
        "h_values",
        "houdini",
        "kind",
        "maya",
        "maya_in_angle",
        "maya_in_computed",
        "maya_in_weight",
        "maya_kinds",
        "maya_out_angle",
        "maya_out_computed",
        "maya_out_weight",
        "maya_values",
        "non_weighted",
    )

    kind: str
    maya: MayaCurve
    houdini: HoudiniChannel
    non_weighted: NonWeighted
    frames: FloatArray
    maya_values: FloatArray
    maya_in_angle: FloatArray
    maya_in_weight: FloatArray
    maya_out_angle: FloatArray
    maya_out_weight: FloatArray
    maya_in_computed: NDArray[np.bool_]
    maya_out_computed: NDArray[np.bool_]
    maya_kinds: NDArray[np.int8]
    h_values: FloatArray
    h_in_values: FloatArray
    h_in_slope: FloatArray
    h_out_slope: FloatArray
    h_in_accel: FloatArray
    h_out_accel: FloatArray
    h_functions: tuple[str | None, ...]
    _report: DiffReport | None
    _report_base: tuple[CurveState, int, int] | None
    _window: tuple[int, int, MayaCurve, HoudiniChannel] | None

    # -- basic properties -------------------------------------------------------

    @property
    def source(self) -> Curve:
        """The source curve (the truth)."""
        return self.maya if self.kind == MAYA else self.houdini

    @property
    def source_keys(self) -> tuple[Any, ...]:
        """The source curve's keys."""
        return self.source.keys

    @property
    def name(self) -> str:
        """The curve's name."""
        return self.source.name

    @property
    def fps(self) -> float:
        """Frames per second."""
        return self.source.fps

    @property
    def n_keys(self) -> int:
        """Number of keys."""
        return int(self.frames.size)

    def key_flags(self, index: int) -> dict[str, bool]:
        """The Maya file's per-key flags of key ``index`` (:data:`~curveview.maya.KEY_FLAGS`) that it set.

        Empty for a Houdini source, a curve made in curveview, or a file that
        did not set them.  ``tangents_locked`` False is Maya's broken tangents:
        dragging one handle leaves the other where it is.
        """
        if self.kind != MAYA:
            return {}
        found: dict[str, bool] = {}
        for name in KEY_FLAGS:
            flags = self.maya.metadata.get(name)
            if isinstance(flags, (list, tuple)) and len(flags) == self.n_keys:
                if isinstance(flags[index], bool):
                    found[name] = flags[index]
        return found

    def slopes_untied_in_file(self, index: int) -> bool:
        """Whether a Houdini channel's file unties key ``index``'s slopes (``.chn`` ``untie is os``, hscript ``-m`` and ``-M``).

        Houdini's editor then moves one handle alone, even where the two
        slopes happen to be equal.
        """
        if self.kind == MAYA:
            return False
        return "m" in untied_in_file(self.houdini.keys[index])

    def file_flags_text(self, index: int) -> str:
        """Key ``index``'s flags as its Houdini file wrote them (``.chn`` options, hscript ``-T``/``-o``), or ""."""
        if self.kind == MAYA:
            return ""
        metadata = self.houdini.keys[index].metadata
        parts = []
        options = metadata.get("chn_options")
        if isinstance(options, (list, tuple)) and options:
            parts.append("options { " + " ".join(str(w) for w in options) + " }")
        for name, flag in (("tie", "-T"), ("auto", "-o")):
            letters = metadata.get(name)
            if isinstance(letters, str) and letters:
                parts.append(f"{flag} {letters}")
        untied = metadata.get("untied")
        if isinstance(untied, str):
            parts.extend(f"-{c} and -{c.upper()} (untied)" for c in untied if c in "vm")
        return " · ".join(parts)

    @property
    def breakdowns(self) -> NDArray[np.bool_] | None:
        """Which keys the Maya file marks as breakdowns, or None when it marks none (or is not Maya).

        Maya re-times a breakdown between two regular keys when either of them
        moves in time (:func:`breakdown_frames`).
        """
        if self.kind != MAYA:
            return None
        flags = self.maya.metadata.get("breakdown")
        if not isinstance(flags, (list, tuple)) or len(flags) != self.n_keys:
            return None
        global _last_breakdowns
        if _last_breakdowns is not None and _last_breakdowns[0] is flags:
            return _last_breakdowns[1]  # (the same list object: a drag keeps the metadata)
        mask = np.fromiter((v is True for v in flags), dtype=bool, count=len(flags))
        found = mask if mask.any() else None
        _last_breakdowns = (flags, found)
        return found

    def retimed_breakdowns(self, moved: Sequence[int]) -> frozenset[int]:
        """The breakdowns that move in time when keys ``moved`` do (:func:`breakdown_frames`); often none."""
        breakdowns = self.breakdowns
        if breakdowns is None:
            return frozenset()
        return frozenset(breakdown_frames(self.frames, breakdowns, moved, 0.0))

    # -- geometry for drawing ---------------------------------------------------

    def maya_handles(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Maya handle offsets from each key in (frames, value): ``in_dx, in_dy, out_dx, out_dy``.

        The in-handle points back in time: its offset is ``-(W cos θ, W sin θ)``.
        Non-finite weights (a vertical tangent on a non-weighted curve) give
        non-finite offsets; the plot draws those at a fixed screen length.
        """
        in_theta = np.radians(self.maya_in_angle)
        out_theta = np.radians(self.maya_out_angle)
        with np.errstate(invalid="ignore"):
            in_dx = -self.maya_in_weight * np.cos(in_theta)
            in_dy = -self.maya_in_weight * np.sin(in_theta)
            out_dx = self.maya_out_weight * np.cos(out_theta)
            out_dy = self.maya_out_weight * np.sin(out_theta)
        return in_dx, in_dy, out_dx, out_dy

    def houdini_handles(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Houdini handle offsets in (frames, value): ``A (1, S) / sqrt(1 + S^2)``, time scaled by fps.

        The in-handle starts at the value entering the key (``h_in_values``),
        the out-handle at the value leaving it (``h_values``).
        """
        fps = self.fps
        in_norm = np.sqrt(1.0 + self.h_in_slope**2)
        out_norm = np.sqrt(1.0 + self.h_out_slope**2)
        in_dx = -self.h_in_accel / in_norm * fps
        in_dy = -self.h_in_accel * self.h_in_slope / in_norm
        out_dx = self.h_out_accel / out_norm * fps
        out_dy = self.h_out_accel * self.h_out_slope / out_norm
        return in_dx, in_dy, out_dx, out_dy

    def handle_active(
        self, keys: NDArray[np.intp] | None = None
    ) -> tuple[NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_]]:
        """Which handles shape the curve: ``maya_in, maya_out, houdini_in, houdini_out`` for ``keys`` (all by default).

        A handle shapes nothing on a step, stepnext or linear span (or a
        constant()/linear() segment).  End keys' outer handles only matter for
        linear infinity / slope extrapolation.
        """
        n = self.n_keys
        k = np.arange(n, dtype=np.intp) if keys is None else np.asarray(keys, dtype=np.intp)
        # Both plots ask for the same few keys after an edit: the last answer is kept.
        asked = k.tobytes()
        if self._active is not None and self._active[0] == asked:
            return self._active[1]
        result = self._handle_active(k)
        for flags in result:
            flags.flags.writeable = False  # shared by every caller
        self._active = (asked, result)
        return result

    def _handle_active(
        self, k: NDArray[np.intp]
    ) -> tuple[NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_]]:
        n = self.n_keys
        if n < 2:
            z = np.zeros(k.shape, dtype=bool)
            return z, z.copy(), z.copy(), z.copy()
        before = np.minimum(np.maximum(k - 1, 0), n - 2)
        after = np.minimum(np.maximum(k, 0), n - 2)
        first, last = k == 0, k == n - 1
        kinds = self.maya_kinds
        m_in = np.where(first, self.maya.pre_infinity == "linear", kinds[before] == SPAN_CURVE)
        m_out = np.where(last, self.maya.post_infinity == "linear", kinds[after] == SPAN_CURVE)
        functions = self.h_functions
        shaped_before = np.array(
            [functions[i] in ("bezier", "cubic") for i in before.tolist()], dtype=bool
        )
        shaped_after = np.array(
            [functions[i] in ("bezier", "cubic") for i in after.tolist()], dtype=bool
        )
        h_in = np.where(first, self.houdini.before == "slope", shaped_before)
        h_out = np.where(last, self.houdini.after == "slope", shaped_after)
        return m_in, m_out, h_in, h_out

    def jump_frames(self, lo: int = 0, hi: int | None = None) -> FloatArray:
        """Frames of keys ``lo..hi`` where a curve jumps (step, stepnext, constant(), untied values)."""
        n = self.n_keys
        hi = n - 1 if hi is None else min(hi, n - 1)
        lo = max(lo, 0)
        if n < 2 or hi < lo:
            return np.zeros(0)
        s0, s1 = max(lo - 1, 0), min(hi, n - 2)  # spans touching keys lo..hi
        jump = np.zeros(n, dtype=bool)
        kinds = self.maya_kinds[s0 : s1 + 1]
        stepish = (kinds == SPAN_STEP) | (kinds == SPAN_STEPNEXT)
        stepish |= np.array([f == "constant" for f in self.h_functions[s0 : s1 + 1]], dtype=bool)
        jump[s0 : s1 + 1] |= stepish
        jump[s0 + 1 : s1 + 2] |= stepish
        jump[lo : hi + 1] |= self.h_in_values[lo : hi + 1] != self.h_values[lo : hi + 1]
        return self.frames[lo : hi + 1][jump[lo : hi + 1]]

    # -- evaluation -------------------------------------------------------------

    def evaluate(self, frames: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Evaluate both packages at sorted ``frames``, exactly as the whole curves evaluate.

        Only the keys around the sampled range are used (a window of the
        curve the core evaluates identically), so sampling the visible part
        of a long curve after an edit does not re-resolve the whole curve.
        Time-folding infinity modes use the whole curve.

        Returns
        -------
        maya_values, houdini_values
        """
        x = np.asarray(frames, dtype=np.float64)
        n = self.n_keys
        if x.size == 0 or n == 0:
            return np.zeros(x.shape), np.full(x.shape, self.houdini.default if n == 0 else 0.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UnevaluatedExpressionWarning)
            if n <= 8:
                return self.maya.evaluate(x), self.houdini.evaluate(x)
            first, last = self.frames[0], self.frames[-1]
            lo = int(np.searchsorted(self.frames, x[0], side="right")) - 1
            hi = int(np.searchsorted(self.frames, x[-1], side="left"))
            lo, hi = max(lo, 0), min(hi, n - 1)
            maya_sub, houdini_sub = self.window(lo, hi)
            if first <= x[0] and x[-1] <= last:
                # Every frame inside the keys: the window's curves, both solved in one pass
                # when the frames are few (what each move of a drag re-evaluates).
                return evaluate_both(maya_sub, houdini_sub, x)
            maya_out = np.empty(x.shape)
            houdini_out = np.empty(x.shape)
            pre = x < first
            post = x > last
            inside = ~(pre | post)
            local = inside.copy()
            maya_local = local.copy()
            houdini_local = local.copy()
            if np.any(pre):
                maya_local |= pre if self.maya.pre_infinity not in _FOLDING_MAYA else False
                houdini_local |= pre if self.houdini.before not in _FOLDING_HOUDINI else False
            if np.any(post):
                maya_local |= post if self.maya.post_infinity not in _FOLDING_MAYA else False
                houdini_local |= post if self.houdini.after not in _FOLDING_HOUDINI else False
            maya_out[maya_local] = maya_sub.evaluate(x[maya_local])
            houdini_out[houdini_local] = houdini_sub.evaluate(x[houdini_local])
            if not np.all(maya_local):
                maya_out[~maya_local] = self.maya.evaluate(x[~maya_local])
            if not np.all(houdini_local):
                houdini_out[~houdini_local] = self.houdini.evaluate(x[~houdini_local])
        return maya_out, houdini_out

    def window(self, lo: int, hi: int) -> tuple[MayaCurve, HoudiniChannel]:
        """Curves that evaluate exactly as the whole ones on frames ``[F_lo, F_hi]``.

        The Maya window keeps one more key each side (a computed tangent
        depends on its neighbours); a Houdini segment depends on its two keys.
        When the window reaches an end key, it also evaluates that end's
        infinity exactly unless the mode folds time.
        """
        n = self.n_keys
        lo, hi = max(lo, 0), min(hi, n - 1)
        m0, m1 = max(lo - 1, 0), min(hi + 2, n)
        if self._window is not None:
            c0, c1, maya_sub, houdini_sub = self._window
            if c0 <= m0 and m1 - 1 <= c1:
                return maya_sub, houdini_sub
        maya = self.maya if (m0 == 0 and m1 == n) else self.maya.replace(keys=self.maya.keys[m0:m1])
        h0, h1 = m0, m1
        houdini = (
            self.houdini
            if (h0 == 0 and h1 == n)
            else self.houdini.replace(keys=self.houdini.keys[h0:h1])
        )
        return maya, houdini

    @property
    def folds_time(self) -> bool:
        """True when an infinity mode repeats the curve (its values then depend on every key)."""
        return (
            self.maya.pre_infinity in _FOLDING_MAYA
            or self.maya.post_infinity in _FOLDING_MAYA
            or self.houdini.before in _FOLDING_HOUDINI
            or self.houdini.after in _FOLDING_HOUDINI
        )

    # -- edits --------------------------------------------------------------------

    def with_source(self, source: Curve) -> CurveState:
        """A state for a whole new source curve (tangent types, infinity, fps, key count...)."""
        return build_state(source, self.non_weighted)

    def with_non_weighted(self, rule: NonWeighted) -> CurveState:
        """The same source converted with another non-weighted rule."""
        return build_state(self.source, rule)

    def with_source_keys(self, lo: int, keys: Sequence[Any]) -> tuple[CurveState, tuple[int, int]]:
        """Replace source keys ``lo .. lo+len(keys)-1`` (same count), re-resolving only what they reach.

        Parameters
        ----------
        lo
            Index of the first replaced key.
        keys
            New keys (:class:`MayaKey` for a Maya source, :class:`HoudiniKey`
            for a Houdini one), in order; frames must stay between the
            neighbouring keys.

        Returns
        -------
        state, (a, b)
            The new state, and the key range ``a..b`` whose spans (frames
            ``F_a .. F_b``) may evaluate differently; ``a == 0`` / ``b == n-1``
            also mean the infinity before / after may differ.

        Raises
        ------
        ValueError
            If a key is invalid or out of time order (the state is unchanged).
        """
        n = self.n_keys
        hi = lo + len(keys) - 1
        if not keys or lo < 0 or hi >= n:
            raise ValueError(f"key range {lo}..{hi} is outside the curve's {n} keys")
        if len(keys) > max(64, n // 4):
            new_keys = list(self.source_keys)
            new_keys[lo : hi + 1] = keys
            return self.with_source(self.source.replace(keys=tuple(new_keys))), (0, n - 1)
        state = _copy_state(self)
        a, b = max(lo - 1, 0), min(hi + 1, n - 1)  # keys whose resolved numbers can change
        w0, w1 = max(a - 1, 0), min(b + 1, n - 1)  # a window that resolves them exactly
        if self.kind == MAYA:
            new_keys = list(self.maya.keys)
            new_keys[lo : hi + 1] = keys
            state.maya = _with_keys(self.maya, new_keys)
            sub = _patch_maya_side(state, lo, hi)
            sub_channel = to_houdini(sub, non_weighted=self.non_weighted)
            h_keys = list(self.houdini.keys)
            h_keys[a : b + 1] = sub_channel.keys[a - w0 : b - w0 + 1]
            state.houdini = _with_keys(self.houdini, h_keys)
            _patch_houdini_arrays(state, sub_channel, a, b, w0)
            state._window = (w0, w1, sub, sub_channel)
        else:
            h_keys = list(self.houdini.keys)
            h_keys[lo : hi + 1] = keys
            # The window validates the new keys and their order against their neighbours.
            sub_channel = self.houdini.replace(keys=tuple(h_keys[w0 : w1 + 1]))
            state.houdini = _with_keys(self.houdini, h_keys)
            _patch_houdini_arrays(state, sub_channel, a, b, w0)
            sub_maya = to_maya(sub_channel)
            if sub_maya.weighted != self.maya.weighted:
                # The derived curve's weighting is decided by the whole channel.
                return self.with_source(state.houdini), (0, n - 1)
            m_keys = list(self.maya.keys)
            m_keys[a : b + 1] = sub_maya.keys[a - w0 : b - w0 + 1]
            state.maya = _with_keys(self.maya, m_keys)
            sub = _patch_maya_side(state, a, b)
            v0 = max(a - 2, 0)
            state._window = (
                v0,
                v0 + len(sub.keys) - 1,
                sub,
                state.houdini.replace(keys=state.houdini.keys[v0 : v0 + len(sub.keys)]),
            )
        dirty = _dirty_range(self, state, max(lo - 2, 0), min(hi + 2, n - 1))
        _link_report(state, self, dirty)
        return state, dirty

    # -- comparison ---------------------------------------------------------------

    @property
    def report_ready(self) -> bool:
        """Whether :attr:`report` is computed (it is computed on first use)."""
        return self._report is not None

    @property
    def report(self) -> DiffReport:
        """The comparison of the two curves (bridge.compare), spliced after local edits."""
        if self._report is None:
            self._report = self._compute_report()
            self._report_base = None
        return self._report

    def _compute_report(self) -> DiffReport:
        base = self._report_base
        n = self.n_keys
        if (
            base is not None
            and base[0]._report is not None
            and base[0].n_keys == n
            and n > SPLICE_MIN_KEYS
        ):
            old, a, b = base
            if b - a <= COMPARE_WINDOW_KEYS:
                return _splice_report(self, old.report, a, b)
        return compute_report(self.maya, self.houdini, self)

    def expression_at(self, frame: float) -> str | None:
        """The Houdini expression curveview does not evaluate that gives the value at ``frame``, if one does.

        A segment's expression applies from its key to the next, the last
        key's from it on (everywhere, for a one-key channel).  Before the
        first key and after the last, extrapolation repeats or holds the
        keyed part: there the channel's first unevaluated expression, if any.
        """
        keys = self.houdini.keys
        if not keys:
            return None
        last_open = self.houdini.last_expression_unevaluated
        i = int(np.searchsorted(self.frames, frame, side="right")) - 1
        if 0 <= i < len(keys) - 1:
            return keys[i].function if self.h_functions[i] is None else None
        if last_open and (i >= 0 or len(keys) == 1):
            return keys[-1].function
        unevaluated = [
            k.function for k, f in zip(keys, self.h_functions, strict=False) if f is None
        ]
        return unevaluated[0] if unevaluated else None

    def segment_reason_text(self, frame: float) -> str:
        """Reasons of the segment at ``frame``, one per line, for a tooltip."""
        seg = self.report.segment_at(frame)
        if seg is None:
            return ""
        return segment_text(seg)


def segment_text(seg: SegmentReport) -> str:
    """A segment's difference and reasons as tooltip text."""
    label = {"pre": "pre-infinity", "post": "post-infinity"}.get(seg.part, f"segment {seg.index}")
    lines = [
        f"{label}: frames {seg.start_frame:g}–{seg.end_frame:g}  (Maya {seg.maya_kind} → Houdini {seg.houdini_function})",
        f"largest |Maya − Houdini| = {seg.max_abs_error:.3g} at frame {seg.at_frame:g}"
        if math.isfinite(seg.max_abs_error)
        else "no frame here where both are evaluated: nothing to compare",
    ]
    if not seg.reasons:
        lines.append(EXACT_TEXT)
    lines += [f"• {reason_text(r)}" for r in seg.reasons]
    return "\n".join(lines)


#: What a segment without reasons says.
EXACT_TEXT = "exact: the seed's conversion gives the same curve"


def reason_tag(reason: Reason) -> str:
    """``exact`` or ``NOT exact``, with ``, reconstructed`` when the case rests on a reconstructed rule."""
    tag = "exact" if reason.exact else "NOT exact"
    if reason.code in RECONSTRUCTED_CODES or "reconstructed" in reason.message:
        tag += ", reconstructed"
    return tag


def reason_text(reason: Reason) -> str:
    """One reason on one line: ``[NOT exact] stepnext_span: frames 25-31: ...``."""
    return f"[{reason_tag(reason)}] {reason.code}: {reason.message}"


# -- building -----------------------------------------------------------------------


def build_state(source: Curve, non_weighted: NonWeighted = "default_accel") -> CurveState:
    """Build the state of a whole curve: convert it and resolve every key.

    Parameters
    ----------
    source
        A :class:`MayaCurve` or :class:`HoudiniChannel`; it stays the truth.
    non_weighted
        ``"default_accel"`` (exact) or ``"seed"``: how a non-weighted Maya
        curve gets Houdini accels (see :func:`curveview.bridge.to_houdini`).
    """
    state = CurveState.__new__(CurveState)
    state.non_weighted = non_weighted
    state._report = None
    state._report_base = None
    state._window = None
    state._active = None
    state._changed = None
    if isinstance(source, MayaCurve):
        state.kind = MAYA
        state.maya = source
        state.houdini = to_houdini(source, non_weighted=non_weighted)
    elif isinstance(source, HoudiniChannel):
        state.kind = HOUDINI
        state.houdini = source
        state.maya = to_maya(source)
    else:
        raise TypeError(f"expected a MayaCurve or a HoudiniChannel, got {type(source).__name__}")
    maya, houdini = state.maya, state.houdini
    tan = maya.tangents
    in_acc, out_acc = houdini.accels
    # The per-key numbers are rows of one block (in _KEY_ARRAYS order), so that copying a
    # state and finding which keys an edit changed are one array operation each.
    state._block = np.array(
        [
            maya.frames,
            maya.values,
            tan.in_angle,
            tan.in_weight,
            tan.out_angle,
            tan.out_weight,
            houdini.values,
            houdini.in_values,
            houdini.slopes[0],
            houdini.slopes[1],
            in_acc,
            out_acc,
        ],
        dtype=np.float64,
    ).reshape(len(_KEY_ARRAYS), len(maya.keys))
    _bind_rows(state)
    state.maya_in_computed = tan.in_computed.copy()
    state.maya_out_computed = tan.out_computed.copy()
    state.maya_kinds = maya.span_kinds.copy()
    state.h_functions = houdini.functions
    return state


def _bind_rows(state: CurveState) -> None:
    """Point the per-key number attributes (``frames``, ``maya_in_angle``...) at their rows of the block."""
    for row, name in enumerate(_KEY_ARRAYS):
        setattr(state, name, state._block[row])


#: The last breakdown flags list seen and its mask (a drag asks for it on every move).
_last_breakdowns: tuple[object, NDArray[np.bool_] | None] | None = None


def breakdown_frames(
    frames: FloatArray, breakdowns: NDArray[np.bool_], moved: Sequence[int], dframe: float
) -> dict[int, float]:
    """Where Maya's breakdown keys go when keys ``moved`` move by ``dframe`` frames.

    A breakdown between two regular keys keeps its proportional place in
    time between them when either moves; a breakdown with no regular key on
    one side does not move (Maya's "unbounded" breakdown), and neither does
    one whose bounding keys stay, whatever other breakdowns do.  A moved
    breakdown moves by ``dframe`` like any moved key.  Values are not changed.

    Parameters
    ----------
    frames
        Every key's frame before the move.
    breakdowns
        Which keys are breakdowns.
    moved
        The keys that move by ``dframe`` (the selection).
    dframe
        The move, in frames.

    Returns
    -------
    dict
        Key index -> new frame, for each breakdown that is re-timed.
    """
    moving = np.zeros(frames.size, bool)
    moving[list(moved)] = True
    anchors = np.flatnonzero(~breakdowns)
    free = np.flatnonzero(breakdowns & ~moving)
    j = np.searchsorted(anchors, free)
    bounded = (j > 0) & (j < anchors.size)  # a breakdown with no regular key on one side stays
    free, j = free[bounded], j[bounded]
    left, right = anchors[j - 1], anchors[j]
    follows = moving[left] | moving[right]
    free, left, right = free[follows], left[follows], right[follows]
    new = frames + np.where(moving, dframe, 0.0)
    share = (frames[free] - frames[left]) / (frames[right] - frames[left])
    placed = new[left] + share * (new[right] - new[left])
    return dict(zip(free.tolist(), placed.tolist(), strict=True))


def neighbours_past(index: int, n: int, passed: Collection[int]) -> tuple[int, int]:
    """The nearest keys before and after key ``index`` (of ``n``) that are not in ``passed``.

    -1 or ``n`` where there is none.  ``passed`` are the breakdowns a move
    re-times (:meth:`CurveState.retimed_breakdowns`): a moved key may pass
    them, and stops at the keys beyond.
    """
    before, after = index - 1, index + 1
    while before in passed:
        before -= 1
    while after in passed:
        after += 1
    return before, after


def _with_keys(curve: Any, keys: Sequence[Any]) -> Any:
    """``curve.replace(keys=keys)`` without re-validating every key of a long curve.

    Only for local edits, whose new keys the caller has validated (with their
    neighbours) by building a window of the curve around them; curves up to
    a few hundred keys are simply rebuilt.
    """
    if len(keys) <= 256:
        return curve.replace(keys=tuple(keys))
    new = object.__new__(type(curve))
    names = _FIELD_NAMES.get(type(curve))
    if names is None:
        names = _FIELD_NAMES[type(curve)] = tuple(f.name for f in fields(curve))
    for name in names:
        object.__setattr__(new, name, getattr(curve, name))
    object.__setattr__(new, "keys", tuple(keys))
    return new


#: Dataclass field names per curve class (dataclasses.fields builds a new tuple per call).
_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def _copy_state(state: CurveState) -> CurveState:
    new = CurveState.__new__(CurveState)
    for name in _COPIED_FIELDS:
        value = getattr(state, name)
        setattr(new, name, value.copy() if isinstance(value, np.ndarray) else value)
    _bind_rows(new)
    new._report = None
    new._report_base = None
    new._window = None
    new._active = None
    new._changed = None
    return new


def _patch_maya_side(state: CurveState, a: int, b: int) -> MayaCurve:
    """Re-resolve Maya keys ``a-1..b+1`` (and spans) after keys ``a..b`` of ``state.maya`` changed.

    Returns the window of keys ``a-2..b+2`` that resolved them.
    """
    n = state.n_keys
    r0, r1 = max(a - 1, 0), min(b + 1, n - 1)  # keys whose tangents can change
    w0, w1 = max(r0 - 1, 0), min(r1 + 1, n - 1)  # window that resolves them exactly
    sub = state.maya.replace(keys=state.maya.keys[w0 : w1 + 1])
    tan = sub.tangents
    s = slice(r0 - w0, r1 - w0 + 1)
    d = slice(r0, r1 + 1)
    state.frames[d] = sub.frames[s]
    state.maya_values[d] = sub.values[s]
    state.maya_in_angle[d] = tan.in_angle[s]
    state.maya_in_weight[d] = tan.in_weight[s]
    state.maya_out_angle[d] = tan.out_angle[s]
    state.maya_out_weight[d] = tan.out_weight[s]
    state.maya_in_computed[d] = tan.in_computed[s]
    state.maya_out_computed[d] = tan.out_computed[s]
    # Spans r0-1 .. r1: kinds come from the types of their two keys, all inside the window.
    k0, k1 = max(r0 - 1, w0), min(r1, w1 - 1)
    if k1 >= k0:
        state.maya_kinds[k0 : k1 + 1] = sub.span_kinds[k0 - w0 : k1 - w0 + 1]
    return sub


_KEY_ARRAYS = (
    "frames",
    "maya_values",
    "maya_in_angle",
    "maya_in_weight",
    "maya_out_angle",
    "maya_out_weight",
    "h_values",
    "h_in_values",
    "h_in_slope",
    "h_out_slope",
    "h_in_accel",
    "h_out_accel",
)


#: What _copy_state copies (the per-key numbers come with the block).
_COPIED_FIELDS = tuple(
    name for name in CurveState.__slots__ if name != "__weakref__" and name not in _KEY_ARRAYS
)


def changed_keys(old: CurveState, new: CurveState, r0: int, r1: int) -> NDArray[np.bool_]:
    """Which keys ``r0..r1`` differ between two states in any of their per-key numbers (``_KEY_ARRAYS``).

    NaN equals NaN here.  The numbers are rows of each state's block, so the
    comparison is a few array operations whatever the number of arrays.
    """
    x, y = old._block[:, r0 : r1 + 1], new._block[:, r0 : r1 + 1]
    same = (x == y) | (np.isnan(x) & np.isnan(y))
    return ~same.all(axis=0)


def changed_since(old: CurveState, new: CurveState, r0: int, r1: int) -> NDArray[np.bool_]:
    """:func:`changed_keys` for all the per-key arrays; reuses what the edit from ``old`` to ``new`` found."""
    known = new._changed
    if known is not None and known[0]() is old and known[1] <= r0 and r1 <= known[2]:
        return known[3][r0 - known[1] : r1 - known[1] + 1].copy()
    return changed_keys(old, new, r0, r1)


def _dirty_range(old: CurveState, new: CurveState, r0: int, r1: int) -> tuple[int, int]:
    """Keys ``a..b`` whose spans can evaluate differently: around every key (or span) that changed."""
    n = new.n_keys
    # Over the widest range the answer can span, kept for the table's rows (changed_since).
    c0, c1 = max(r0 - 1, 0), min(r1 + 1, n - 1)
    wide = changed_keys(old, new, c0, c1)
    new._changed = (weakref.ref(old), c0, c1, wide)
    changed = wide[r0 - c0 : r1 - c0 + 1]
    kinds_old = old.maya_kinds[max(r0 - 1, 0) : r1 + 1]
    kinds_new = new.maya_kinds[max(r0 - 1, 0) : r1 + 1]
    functions_changed = (
        old.h_functions[max(r0 - 1, 0) : r1 + 1] != new.h_functions[max(r0 - 1, 0) : r1 + 1]
    )
    idx = np.flatnonzero(changed) + r0
    if np.any(kinds_old != kinds_new) or functions_changed or idx.size == 0:
        return max(r0 - 1, 0), min(r1 + 1, n - 1)
    return max(int(idx[0]) - 1, 0), min(int(idx[-1]) + 1, n - 1)


def _patch_houdini_arrays(state: CurveState, sub: HoudiniChannel, a: int, b: int, w0: int) -> None:
    """Copy resolved Houdini numbers of keys ``a..b`` from a window ``sub`` starting at key ``w0``."""
    s = slice(a - w0, b - w0 + 1)
    d = slice(a, b + 1)
    # The window holds keys a..b of state.houdini as they are now.
    in_slope, out_slope = sub.slopes
    state.frames[d] = sub.frames[s]
    state.h_values[d] = sub.values[s]
    state.h_in_values[d] = sub.in_values[s]
    state.h_in_slope[d] = in_slope[s]
    state.h_out_slope[d] = out_slope[s]
    # Resolved accels: the window's defaults are exact for keys with both neighbours inside it,
    # and an outer end of the whole channel is also an end of the window.
    in_acc, out_acc = sub.accels
    state.h_in_accel[d] = in_acc[s]
    state.h_out_accel[d] = out_acc[s]
    n = state.n_keys
    functions = list(state.h_functions)
    for i in range(max(a - 1, 0), min(b + 1, n - 1)):
        functions[i] = function_name(state.houdini.keys[i].function)
    state.h_functions = tuple(functions)


def _link_report(state: CurveState, parent: CurveState, dirty: tuple[int, int]) -> None:
    if parent._report is not None:
        state._report_base = (parent, dirty[0], dirty[1])
    elif parent._report_base is not None:
        base, a, b = parent._report_base
        state._report_base = (base, min(a, dirty[0]), max(b, dirty[1]))


# -- comparison ---------------------------------------------------------------------


def compute_report(
    maya: MayaCurve, houdini: HoudiniChannel, state: CurveState | None = None
) -> DiffReport:
    """Compare a Maya curve and a Houdini channel with :func:`curveview.bridge.compare`.

    Long curves are compared in windows of :data:`COMPARE_WINDOW_KEYS` keys
    (each window's segments are those bridge.compare reports for the whole
    curve: a segment depends only on its keys and their neighbours), plus the
    infinity ranges, which are compared on the whole curves.
    """
    n = len(maya.keys)
    if n <= FULL_COMPARE_KEYS or len(houdini.keys) != n:
        report = compare(maya, houdini)
        return DiffReport(report.segments, report.max_abs_error, report.at_frame)
    segments: list[SegmentReport] = []
    for a in range(0, n - 1, COMPARE_WINDOW_KEYS):
        b = min(a + COMPARE_WINDOW_KEYS, n - 1)
        segments.extend(_window_segments(maya, houdini, a, b))
    segments = _infinity_segments(maya, houdini, state) + segments
    post = [s for s in segments if s.part == "post"]
    body = [s for s in segments if s.part != "post"]
    return DiffReport.from_segments(body + post)


def _window_segments(
    maya: MayaCurve, houdini: HoudiniChannel, a: int, b: int
) -> list[SegmentReport]:
    """bridge.compare's reports for segments ``a..b-1`` of the whole curves, from a window."""
    n = len(maya.keys)
    w0, w1 = max(a - 1, 0), min(b + 1, n - 1)
    sub_maya = maya.replace(
        keys=maya.keys[w0 : w1 + 1], pre_infinity="constant", post_infinity="constant"
    )
    sub_houdini = houdini.replace(keys=houdini.keys[w0 : w1 + 1], before="hold", after="hold")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnevaluatedExpressionWarning)
        report = compare(sub_maya, sub_houdini)
    out = []
    for seg in report.segments:
        if seg.part != "segment":
            continue
        index = seg.index + w0
        if a <= index < b:
            out.append(replace(seg, index=index))
    return out


def _infinity_segments(
    maya: MayaCurve, houdini: HoudiniChannel, state: CurveState | None = None
) -> list[SegmentReport]:
    """The pre/post-infinity entries of bridge.compare for whole curves (bridge's own grid and rules).

    With ``state``, the curves are evaluated through :meth:`CurveState.evaluate`,
    which needs only the end keys unless the infinity mode folds time.
    """

    def evaluate(grid: FloatArray) -> tuple[FloatArray, FloatArray]:
        if state is not None:
            return state.evaluate(grid)
        return maya.evaluate(grid), houdini.evaluate(grid)

    frames = state.frames if state is not None else maya.frames
    if frames.size < 2:
        return []
    pre, post = bridge.infinity_frames(maya, houdini)
    out: list[SegmentReport] = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnevaluatedExpressionWarning)
        gap = houdini.has_gaps
        for index, grid, maya_mode, houdini_mode in (
            (-1, pre, maya.pre_infinity, houdini.before),
            (len(frames) - 1, post, maya.post_infinity, houdini.after),
        ):
            if grid.size:
                m, h = evaluate(grid)
                out.append(
                    bridge.infinity_segment(
                        index,
                        grid,
                        np.abs(m - h),
                        maya_mode,
                        houdini_mode,
                        values=(m, h),
                        houdini_gap=gap,
                    )
                )
    return out


def _splice_report(state: CurveState, old: DiffReport, a: int, b: int) -> DiffReport:
    """``old`` with segments ``a..b-1`` (and the infinity ranges) recomputed on ``state``."""
    new_segments = {s.index: s for s in _window_segments(state.maya, state.houdini, a, b)}
    body = [
        new_segments.get(s.index, s) if s.part == "segment" else s
        for s in old.segments
        if s.part == "segment"
    ]
    if state.folds_time or a == 0 or b == state.n_keys - 1:
        infinity = _infinity_segments(state.maya, state.houdini, state)
    else:
        infinity = [s for s in old.segments if s.part != "segment"]
    pre = [s for s in infinity if s.part == "pre"]
    post = [s for s in infinity if s.part == "post"]
    return DiffReport.from_segments(pre + body + post)


# -- key edits (pure helpers used by the window's commands) ----------------------------


def maya_key_with_tangent(
    state: CurveState,
    index: int,
    side: str,
    angle: float | None = None,
    weight: float | None = None,
) -> MayaKey:
    """The Maya key ``index`` with one side made fixed: given numbers, else its resolved ones.

    Editing a tangent makes it fixed, as in Maya's Graph Editor; the other
    number of the side keeps its resolved value so nothing else moves.  On a
    non-weighted curve only the angle is stored (Maya ignores weights).
    """
    key = state.maya.keys[index]
    current_angle = float(getattr(state, f"maya_{side}_angle")[index])
    current_weight = float(getattr(state, f"maya_{side}_weight")[index])
    new_angle = current_angle if angle is None else float(angle)
    changes: dict[str, Any] = {f"{side}_type": "fixed", f"{side}_angle": new_angle}
    if state.maya.weighted:
        changes[f"{side}_weight"] = current_weight if weight is None else float(weight)
    return replace(key, **changes)


def houdini_key_with_tangent(
    state: CurveState, index: int, side: str, slope: float | None = None, accel: float | None = None
) -> HoudiniKey:
    """The Houdini key ``index`` with one side's slope and/or accel set (the other number kept as resolved)."""
    key = state.houdini.keys[index]
    current_slope = float(getattr(state, f"h_{side}_slope")[index])
    current_accel = float(getattr(state, f"h_{side}_accel")[index])
    changes = {
        f"{side}_slope": current_slope if slope is None else float(slope),
        f"{side}_accel": current_accel if accel is None else float(accel),
    }
    if accel is None and getattr(key, f"{side}_accel") is None:
        changes[f"{side}_accel"] = None  # keep Houdini's default accel
    return replace(key, **changes)


def source_key_with_maya_tangent(
    state: CurveState,
    index: int,
    side: str,
    angle: float | None = None,
    weight: float | None = None,
) -> Any:
    """The source key ``index`` after setting a Maya angle and/or weight on one side.

    On a Houdini channel a vertical angle (±90°, a handle dragged straight up
    or past its key) is converted at ±(90 - 1e-9)°, as ``bridge.to_houdini``
    converts a vertical Maya tangent: Houdini has no infinite slope.
    """
    if state.kind == MAYA:
        return maya_key_with_tangent(state, index, side, angle, weight)
    angle_value = (
        float(getattr(state, f"maya_{side}_angle")[index]) if angle is None else float(angle)
    )
    limit = bridge.VERTICAL_LIMIT_DEGREES
    angle_value = min(max(angle_value, -limit), limit)
    weight_value = (
        float(getattr(state, f"maya_{side}_weight")[index]) if weight is None else float(weight)
    )
    if weight is None and not state.maya.weighted:
        # Direction only: keep the Houdini accel.
        slope, _ = maya_to_houdini(angle_value, 1.0, state.fps)
        return houdini_key_with_tangent(state, index, side, slope=float(slope))
    slope, accel = maya_to_houdini(angle_value, weight_value, state.fps)
    return houdini_key_with_tangent(state, index, side, slope=float(slope), accel=float(accel))


def source_key_with_houdini_tangent(
    state: CurveState, index: int, side: str, slope: float | None = None, accel: float | None = None
) -> Any:
    """The source key ``index`` after setting a Houdini slope and/or accel on one side."""
    if state.kind == HOUDINI:
        return houdini_key_with_tangent(state, index, side, slope, accel)
    slope_value = float(getattr(state, f"h_{side}_slope")[index]) if slope is None else float(slope)
    accel_value = float(getattr(state, f"h_{side}_accel")[index]) if accel is None else float(accel)
    angle, weight = houdini_to_maya(slope_value, accel_value, state.fps)
    if not state.maya.weighted:
        return maya_key_with_tangent(state, index, side, angle=float(angle))
    return maya_key_with_tangent(state, index, side, angle=float(angle), weight=float(weight))


def source_key_moved(state: CurveState, index: int, frame: float, value: float) -> Any:
    """The source key ``index`` at a new frame and value (tangent numbers kept)."""
    key = state.source_keys[index]
    if state.kind == MAYA:
        return replace(key, frame=float(frame), value=float(value))
    # A Houdini key moves with its untied entering value.
    delta = float(value) - key.value
    in_value = None if key.in_value is None else key.in_value + delta
    return replace(key, frame=float(frame), value=float(value), in_value=in_value)


def moved_key(key: Any, dframe: float, dvalue: float) -> Any:
    """A source key moved by ``dframe`` frames and ``dvalue`` (a Houdini key's untied value moves too)."""
    changes: dict[str, Any] = {"frame": key.frame + dframe, "value": key.value + dvalue}
    if isinstance(key, HoudiniKey) and key.in_value is not None:
        changes["in_value"] = key.in_value + dvalue
    return replace(key, **changes)


def tangent_type_label(tangent_type: str) -> str:
    """A Maya tangent type as the table shows it (reconstructed rules marked)."""
    return (
        f"{tangent_type} (reconstructed)" if tangent_type in RECONSTRUCTED_TYPES else tangent_type
    )


def function_label(function: str | None, expression: str) -> str:
    """A Houdini segment function as the table shows it."""
    if function is None:
        return f"{expression} (not evaluated)"
    if function in APPROXIMATE_FUNCTIONS:
        return f"{function}() (approximate)"
    return f"{function}()"


__all__ = [
    "HOUDINI",
    "MAYA",
    "SPAN_LINEAR",
    "CurveState",
    "DiffReport",
    "breakdown_frames",
    "build_state",
    "compute_report",
    "reconstructed_notes",
    "segment_text",
    "source_kind",
]
