"""The window's document model: the curves, the current curve, the selection and the undo stack.

Views (the two plots, the difference strip, the key table, the curve list)
render from this model and change it only through its methods, each of which
pushes an undoable command (:mod:`curveview.gui.commands`).  Views never keep
their own copy of the keys, so the Maya and Houdini sides cannot drift apart.

The source of truth of each curve is the curve the file holds: a Maya curve
for a Maya document (the Houdini channel is derived with
:func:`curveview.bridge.to_houdini` on every change), a Houdini channel for a
Houdini document (the Maya curve derived with :func:`curveview.bridge.to_maya`).
An edit in either plot is converted to the source with
:func:`curveview.convert.maya_to_houdini` / :func:`curveview.convert.houdini_to_maya`.
"""

# Qt and pyqtgraph names (mouseDragEvent, sigRangeChanged...) are camelCase.
# ruff: noqa: N815

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal
from PySide6.QtGui import QUndoStack

from curveview.bridge import conversion_message, to_maya
from curveview.convert import accel_from_ratio, houdini_to_maya, maya_to_houdini
from curveview.document import Document
from curveview.gui.commands import DocumentCommand, StateCommand, push
from curveview.gui.state import (
    HOUDINI,
    MAYA,
    Curve,
    CurveState,
    NonWeighted,
    breakdown_frames,
    build_state,
    houdini_key_with_tangent,
    maya_key_with_tangent,
    moved_key,
    neighbours_past,
    source_key_with_houdini_tangent,
    source_key_with_maya_tangent,
    source_kind,
)
from curveview.houdini import (
    EXTRAPOLATIONS,
    FUNCTIONS,
    HoudiniChannel,
    HoudiniKey,
    tangents_set_by_hand,
)
from curveview.maya import (
    INFINITY_MODES,
    KEY_FLAGS,
    SPAN_LINEAR,
    SPAN_STEP,
    SPAN_STEPNEXT,
    TANGENT_TYPES,
    MayaCurve,
    MayaKey,
)
from curveview.units import check_fps

#: Milliseconds without edits after which the comparison report is brought up to date.
IDLE_MS = 150

_NOTHING = object()  # no comparison given to the views yet

#: Table fields the model accepts typed numbers for.
NUMBER_FIELDS = (
    "frame",
    "value",
    "maya_in_angle",
    "maya_in_weight",
    "maya_out_angle",
    "maya_out_weight",
    "h_in_slope",
    "h_in_accel",
    "h_out_slope",
    "h_out_accel",
    "in_ratio",
    "out_ratio",
)
TEXT_FIELDS = ("in_type", "out_type", "function")
#: Maya's Graph Editor names of the key flag commands (:meth:`EditorModel.set_key_flag`), in its order.
FLAG_COMMANDS: dict[str, dict[bool, str]] = {
    "tangents_locked": {False: "Break tangents", True: "Unify tangents"},
    "weights_locked": {True: "Lock tangent weight", False: "Free tangent weight"},
    "breakdown": {True: "Convert to breakdown", False: "Convert to key"},
}


class EditError(ValueError):
    """An edit the model refuses; the message says why, for the status bar."""


def parse_number(text: Any, what: str) -> float:
    """A finite float from typed text, or :class:`EditError` naming what was expected."""
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        value = float(text)
    else:
        raw = str(text).strip()
        try:
            value = float(raw)
        except ValueError:
            raise EditError(f"{what}: {raw!r} is not a number") from None
    if not math.isfinite(value):
        raise EditError(f"{what}: {text!r} is not a finite number")
    return value + 0.0  # -0 typed is 0 (a negative zero would be written to files as -0)


class EditorModel(QObject):
    """Document, current curve, selection and undo stack of one window.

    Signals
    -------
    documentReset()
        A new document was set (the curve list changes).
    currentChanged(int)
        Another curve is shown.
    curveChanged(int, object)
        A curve changed; the object is the key range ``(a, b)`` the edit
        reaches, or None for the whole curve.
    selectionChanged()
        The selected keys changed.
    reportReady(int)
        The comparison of a curve is up to date.
    message(str)
        Something for the status bar (a refused edit says why).
    optionsChanged()
        A conversion option changed (non-weighted rule).
    idle()
        No edit for :data:`IDLE_MS`; time for deferred work.
    """

    documentReset = Signal()
    currentChanged = Signal(int)
    curveChanged = Signal(int, object)
    selectionChanged = Signal()
    reportReady = Signal(int)
    message = Signal(str)
    optionsChanged = Signal()
    idle = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.undo_stack = QUndoStack(self)
        self.undo_stack.setUndoLimit(200)
        self.document = Document()
        self.sources: list[Curve] = []
        self._states: dict[int, CurveState] = {}
        self.current = -1
        self.selection: frozenset[int] = frozenset()
        self.non_weighted: NonWeighted = "default_accel"
        self._merge_counter = 0
        self._merge: int | None = None
        self._drag_start: CurveState | None = None  # the state a drag started from
        #: The state whose comparison the views were last given (reportReady); None: no
        #: state (no curve, or one that cannot be converted); _NOTHING: none given yet.
        self._announced: object = _NOTHING
        self._idle = QTimer(self)
        self._idle.setSingleShot(True)
        self._idle.setInterval(IDLE_MS)
        self._idle.timeout.connect(self._on_idle)

    # -- document -------------------------------------------------------------------

    def set_document(self, document: Document) -> None:
        """Show a new document (clears undo history, selects the first curve)."""
        self.undo_stack.clear()
        self.document = document
        self.sources = list(document.curves)
        self._states = {}
        self._unconvertible = {}
        self.selection = frozenset()
        self.current = 0 if self.sources else -1
        self.undo_stack.setClean()
        self.documentReset.emit()
        self.currentChanged.emit(self.current)
        self.selectionChanged.emit()
        self._views_changed()

    def current_document(self) -> Document:
        """The document with its curves as edited (source curves, in order)."""
        return replace(self.document, curves=list(self.sources))

    def converted_document(self, package: str) -> Document:
        """The document with every curve in one package's model (``"maya"`` or ``"houdini"``).

        Raises ValueError naming the curve when one cannot be converted.
        A curve converted from the other package is converted whole here, so
        its conversion notes (``metadata["warnings"]`` of a Maya curve made
        from a Houdini channel) describe the keys as they are now; the
        window's state patches only the keys a drag reaches, and its notes
        may still describe the keys before the edit.
        """
        curves: list[Curve] = []
        for i, source in enumerate(self.sources):
            if source_kind(source) == package:
                curves.append(source)
                continue
            state = self.state(i)
            if state is None:
                raise ValueError(self._unconvertible[i])
            curves.append(to_maya(state.houdini) if package == MAYA else state.houdini)
        return replace(self.document, curves=curves)

    @property
    def is_dirty(self) -> bool:
        """True when there are unsaved edits."""
        return not self.undo_stack.isClean()

    def state(self, index: int | None = None) -> CurveState | None:
        """The state of curve ``index`` (the current one by default), built on first use.

        None when there is no such curve, or when the curve cannot be converted
        to the other package (:meth:`conversion_error` says why): the views then
        show nothing to edit, and the curve itself is kept as it was read.
        """
        i = self.current if index is None else index
        if i < 0 or i >= len(self.sources):
            return None
        state = self._states.get(i)
        if state is None:
            if i in self._unconvertible:
                return None
            try:
                state = build_state(self.sources[i], self.non_weighted)
            except ValueError as error:  # a number the other package cannot hold (an overflow)
                self._unconvertible[i] = conversion_message(self.sources[i], error)
                return None
            self._states[i] = state
        return state

    def conversion_error(self, index: int | None = None, build: bool = True) -> str | None:
        """Why curve ``index`` (the current one by default) cannot be shown, or None if it can.

        With ``build=False`` only what is known already (a curve not yet shown
        has not been converted, and gives None).
        """
        i = self.current if index is None else index
        if build:
            self.state(i)
        return self._unconvertible.get(i)

    def set_current(self, index: int) -> None:
        """Show curve ``index``."""
        if index == self.current or not (0 <= index < len(self.sources)):
            return
        self.current = index
        self.selection = frozenset()
        self.currentChanged.emit(index)
        self.selectionChanged.emit()
        self._views_changed()

    def set_selection(self, keys: Any) -> None:
        """Select key indices of the current curve."""
        state = self.state()
        n = state.n_keys if state is not None else 0
        new = frozenset(int(k) for k in keys if 0 <= int(k) < n)
        if new != self.selection:
            self.selection = new
            self.selectionChanged.emit()

    def set_non_weighted(self, rule: NonWeighted) -> None:
        """Choose how non-weighted Maya curves get Houdini accels (a view option, not an edit)."""
        if rule not in ("default_accel", "seed"):
            raise ValueError(
                f"unknown non-weighted rule {rule!r}; expected 'default_accel' or 'seed'"
            )
        if rule == self.non_weighted:
            return
        self.non_weighted = rule
        # Built again on first use: the other rule may convert a curve this one could not.
        self._states = {}
        self._unconvertible = {}
        self.optionsChanged.emit()
        if self.current >= 0:
            self.curveChanged.emit(self.current, None)
        self._views_changed()

    # -- applying commands (called by commands only) -------------------------------------

    def _apply_state(self, index: int, state: CurveState, dirty: tuple[int, int] | None) -> None:
        self.sources[index] = state.source
        self._unconvertible.pop(index, None)
        if state.non_weighted != self.non_weighted:
            # Undo or redo across a change of the non-weighted rule: convert with the rule in use.
            self._states.pop(index, None)
            converted = self.state(index)
            dirty = None
            if converted is not None:
                state = converted
        else:
            self._states[index] = state
        if index != self.current:
            self.current = index
            self.selection = frozenset()
            self.currentChanged.emit(index)
            self.selectionChanged.emit()
        else:
            if any(k >= state.n_keys for k in self.selection):
                self.selection = frozenset(k for k in self.selection if k < state.n_keys)
                self.selectionChanged.emit()
            self.curveChanged.emit(index, dirty)
        self._views_changed()

    def _apply_sources(
        self, sources: dict[int, Curve], fps: float, states: dict[int, CurveState] | None = None
    ) -> None:
        for i, curve in sources.items():
            self.sources[i] = curve
            self._states.pop(i, None)
            self._unconvertible.pop(i, None)
        for i, state in (states or {}).items():
            # A state built for this very curve with the rule in use: no need to convert again.
            if state.source is sources.get(i) and state.non_weighted == self.non_weighted:
                self._states[i] = state
        self.document.fps = fps
        if self.current in sources:
            self.curveChanged.emit(self.current, None)
        self._views_changed()

    def _on_idle(self) -> None:
        # Also while a drag pauses: the comparison catches up, the drag goes on.
        self._announce_report(compute=True)
        self.idle.emit()

    def _views_changed(self) -> None:
        """The views were given another current state (an edit, an undo, a curve switch...).

        Its comparison is announced at once when it is known (a state come
        back to by undo or redo, a curve shown again), otherwise when edits
        pause.  Forgetting what was announced before matters: after an edit
        the views show the new state provisionally, and an undo back to the
        state announced earlier must announce it again.  A state announced
        while it was being shown (a curve switch flushes at once) is not
        announced twice.
        """
        state = self.state()
        if state is None or state is not self._announced:
            self._announced = _NOTHING
            self._announce_report(compute=False)
        self._idle.start()

    def _announce_report(self, compute: bool) -> None:
        """Emit reportReady for the current state unless the views have its comparison already.

        ``compute`` computes the comparison if it is not yet known; without it,
        only a known one is announced (a state come back to by undo, a curve
        shown again).
        """
        state = self.state()
        if state is self._announced:
            return
        if state is None:  # the views show that there is nothing to compare, and why
            self._announced = None
            self.reportReady.emit(self.current)
            return
        if not state.report_ready and not compute:
            return
        _ = state.report
        self._announced = state
        self.reportReady.emit(self.current)

    def flush(self) -> None:
        """Do the deferred work now (the comparison report); tests and screenshots call it."""
        self._idle.stop()
        self._on_idle()

    # -- drags -------------------------------------------------------------------------

    def begin_drag(self) -> int:
        """Start a drag: its edits merge into one undo step until :meth:`end_drag`."""
        self._merge_counter += 1
        self._merge = self._merge_counter
        self._drag_start = self.state()
        return self._merge

    def end_drag(self) -> None:
        """End a drag; the comparison is brought up to date."""
        self._merge = None
        self._drag_start = None
        self.flush()

    @property
    def dragging(self) -> bool:
        """True between :meth:`begin_drag` and :meth:`end_drag`."""
        return self._merge is not None

    # -- edits -------------------------------------------------------------------------

    def _push_state(
        self,
        state: CurveState,
        new_state: CurveState,
        dirty: tuple[int, int] | None,
        text: str,
        selection: tuple[frozenset[int], frozenset[int]] | None = None,
    ) -> None:
        push(
            self.undo_stack,
            StateCommand(self, self.current, state, new_state, dirty, text, self._merge, selection),
        )

    def edit_keys(self, changes: dict[int, Any], text: str) -> bool:
        """Replace source keys of the current curve (index -> new key); one undo step.

        Returns False (and says why in :attr:`message`) when a key is invalid
        or out of time order; nothing changes then.
        """
        try:
            return self._apply_keys(changes, text)
        except ValueError as error:
            self.message.emit(f"Refused: {error}")
            return False

    def _apply_keys(self, changes: dict[int, Any], text: str) -> bool:
        """:meth:`edit_keys`, raising the ValueError that says why a change is refused."""
        state = self.state()
        if state is None or not changes:
            return False
        lo, hi = min(changes), max(changes)
        keys = [changes.get(i, state.source_keys[i]) for i in range(lo, hi + 1)]
        if all(k == state.source_keys[i] for i, k in zip(range(lo, hi + 1), keys, strict=True)):
            return True
        if state.kind != MAYA:
            keys = [
                _tangents_by_hand(state.source_keys[i], k)
                for i, k in zip(range(lo, hi + 1), keys, strict=True)
            ]
        new_state, dirty = state.with_source_keys(lo, keys)
        self._push_state(state, new_state, dirty, text)
        return True

    def edit_source(
        self, source: Curve, text: str, selection: frozenset[int] | None = None
    ) -> bool:
        """Replace the current curve's source as a whole (types, infinity, key count)."""
        state = self.state()
        if state is None:
            return False
        try:
            new_state = state.with_source(source)
        except ValueError as error:
            self.message.emit(f"Refused: {error}")
            return False
        sel = (self.selection, selection) if selection is not None else None
        self._push_state(state, new_state, None, text, sel)
        return True

    def move_keys(self, origins: dict[int, Any], dframe: float, dvalue: float) -> bool:
        """Move keys (given as their source keys at the start of the drag) by a frame and value delta.

        Maya's breakdown keys between a moved key and the next regular key
        keep their proportional place in time (:func:`breakdown_frames`),
        measured from where the keys were when the drag started.
        """
        try:
            changes = {i: moved_key(key, dframe, dvalue) for i, key in origins.items()}
        except ValueError as error:  # moved past the float range
            self.message.emit(f"Refused: {error}")
            return False
        current = self.state()
        start = self._drag_start if self.dragging else None
        if start is None or current is None or start.n_keys != current.n_keys:
            start = current
        if start is not None:
            changes.update(_retimed_breakdowns(start, list(origins), dframe))
        return self.edit_keys(
            changes, "Move key" if len(changes) == 1 else f"Move {len(changes)} keys"
        )

    def set_handle(
        self,
        package: str,
        index: int,
        side: str,
        dx_frames: float,
        dy: float,
        unify: bool = False,
        angle_between: float | None = None,
    ) -> bool:
        """Set a handle from its offset to the key in (frames, value), as drawn in ``package``'s plot.

        In the Maya plot the offset gives the angle and weight (the in-handle
        points back in time); in the Houdini plot it gives the slope and accel.
        The result is converted to the source curve.  ``unify`` also turns the
        other side to the same direction (a smooth key stays smooth).
        ``angle_between`` (degrees, the other side's Maya angle minus this
        side's) turns the other side with this one and keeps that angle between
        them: Maya's unified tangents that are not aligned.  Either way the
        other side keeps its weight.
        """
        state = self.state()
        if state is None:
            return False
        try:
            key = _handle_key(state, package, index, side, dx_frames, dy, unify)
            if angle_between is not None and not unify:
                key = _other_side_turned(state, index, side, key, angle_between)
        except ValueError as error:  # a tangent the other package cannot hold (e.g. inf accel)
            self.message.emit(f"Refused: {error}")
            return False
        return self.edit_keys({index: key}, f"Drag {side}-handle")

    def set_number(self, row: int, field: str, text: Any) -> None:
        """Type a number into the key table: one field of key ``row``.

        Raises
        ------
        EditError
            With the reason, when the entry is refused (nothing changes).
        """
        state = self.state()
        if state is None:
            raise EditError("no curve")
        n = state.n_keys
        if not 0 <= row < n:
            raise EditError(f"no key {row}")
        if field in TEXT_FIELDS:
            self._set_text(state, row, field, str(text).strip())
            return
        if field not in NUMBER_FIELDS:
            raise EditError(f"{field} cannot be typed")
        label = field.replace("maya_", "Maya ").replace("h_", "Houdini ").replace("_", " ")
        value = parse_number(text, label)
        try:
            new = self._typed_key(state, row, field, label, value)
            changes = {row: new}
            if field == "frame":  # Maya re-times the breakdowns the key bounds
                moved = new.frame - state.source_keys[row].frame
                changes.update(_retimed_breakdowns(state, [row], moved))
            applied = self._apply_keys(changes, f"Set {label} of key {row}")
        except EditError:
            raise
        except ValueError as error:  # the number is fine, the key it makes is not (an overflow)
            raise EditError(f"{label}: {value:g} refused: {error}") from None
        if not applied:
            raise EditError(f"{label}: {value:g} refused")

    def _typed_key(self, state: CurveState, row: int, field: str, label: str, value: float) -> Any:
        """The source key ``row`` with ``field`` set to ``value`` (see :meth:`set_number`)."""
        n = state.n_keys
        key = state.source_keys[row]
        if field == "frame":
            # The breakdowns the key bounds are re-timed with it (as a drag does), so the
            # limits are the next keys past them.
            follow = state.retimed_breakdowns([row])
            before, after = neighbours_past(row, n, follow)
            lo = state.frames[before] if before >= 0 else -math.inf
            hi = state.frames[after] if after < n else math.inf
            if not lo < value < hi:
                between = "neighbouring keys" if not follow else "regular keys"
                raise EditError(
                    f"frame {value:g} must lie between the {between} at {lo:g} and {hi:g}"
                )
            new = moved_key(key, value - key.frame, 0.0)
        elif field == "value":
            new = moved_key(key, 0.0, value - key.value)
        elif field.startswith("maya_"):
            side = "in" if "_in_" in field else "out"
            if field.endswith("angle"):
                if abs(value) > 90.0:
                    raise EditError(f"{label}: {value:g}° is outside [-90, 90]")
                new = source_key_with_maya_tangent(state, row, side, angle=value)
            else:
                if value < 0.0:
                    raise EditError(
                        f"{label}: a weight is a handle length and cannot be negative ({value:g})"
                    )
                if state.kind == MAYA and not state.maya.weighted:
                    raise EditError(
                        f"{label}: the curve is not weighted, so Maya ignores weights (turn on Weighted)"
                    )
                new = source_key_with_maya_tangent(state, row, side, weight=value)
        elif field.startswith("h_"):
            side = "in" if "_in_" in field else "out"
            if field.endswith("slope"):
                new = source_key_with_houdini_tangent(state, row, side, slope=value)
            else:
                if value < 0.0:
                    raise EditError(
                        f"{label}: an accel is a handle length and cannot be negative ({value:g})"
                    )
                if state.kind == MAYA and not state.maya.weighted:
                    raise EditError(
                        f"{label}: the Maya curve is not weighted; its Houdini accels follow from the "
                        "non-weighted rule (turn on Weighted to set them)"
                    )
                new = source_key_with_houdini_tangent(state, row, side, accel=value)
        else:  # accel ratios
            side = "in" if field == "in_ratio" else "out"
            seglen = segment_seconds(state, row, side)
            if seglen is None:
                raise EditError(
                    f"key {row} has no segment {'before' if side == 'in' else 'after'} it: no accel ratio"
                )
            if value < 0.0:
                raise EditError(f"{side} accel ratio cannot be negative ({value:g})")
            if state.kind == MAYA and not state.maya.weighted:
                raise EditError(
                    "the Maya curve is not weighted; its accels follow from the non-weighted rule"
                )
            accel = float(accel_from_ratio(value, seglen))
            new = source_key_with_houdini_tangent(state, row, side, accel=accel)
        return new

    def _set_text(self, state: CurveState, row: int, field: str, text: str) -> None:
        name = text.split(" ")[0].removesuffix("()")
        if field == "function":
            if state.kind != HOUDINI:
                raise EditError(
                    "the Houdini function is derived from the Maya tangent types; set the types"
                )
            if row >= state.n_keys - 1:
                raise EditError(f"key {row} is the last key: no segment follows it")
            if name not in FUNCTIONS:
                raise EditError(
                    f"unknown Houdini function {text!r}; expected one of {', '.join(FUNCTIONS)}"
                )
            key = state.houdini.keys[row]
            self.edit_keys({row: replace(key, function=f"{name}()")}, f"Set function of key {row}")
            return
        side = "in" if field == "in_type" else "out"
        if state.kind != MAYA:
            raise EditError(
                "the Maya tangent types are derived from the Houdini functions; set the function"
            )
        if name not in TANGENT_TYPES:
            raise EditError(
                f"unknown tangent type {text!r}; expected one of {', '.join(TANGENT_TYPES)}"
            )
        self.set_tangent_type([row], side, name)

    def set_key_flag(self, rows: Any, name: str, value: bool) -> bool:
        """Set a Maya key flag (:data:`~curveview.maya.KEY_FLAGS`) on keys ``rows``; one undo step.

        Maya's Graph Editor commands: Break / Unify Tangents (``tangents_locked``
        False / True), Free / Lock Tangent Weight (``weights_locked``), Convert to
        Breakdown / Key (``breakdown``).  Only the flag changes: the tangents
        keep their numbers, so the curve is the same; what changes is how a drag
        moves them (and where a breakdown goes when its neighbours move).
        """
        state = self.state()
        if state is None:
            return False
        if name not in KEY_FLAGS:
            raise ValueError(f"{name!r} is not a key flag; expected one of {', '.join(KEY_FLAGS)}")
        if state.kind != MAYA:
            self.message.emit("Key flags are Maya's: this is a Houdini channel")
            return False
        picked = sorted({int(r) for r in rows})
        if not picked:
            self.message.emit("Select keys first")
            return False
        n = state.n_keys
        flags = state.maya.metadata.get(name)
        new = list(flags) if isinstance(flags, (list, tuple)) and len(flags) == n else [None] * n
        if all(new[r] is value for r in picked):
            return True
        for r in picked:
            new[r] = bool(value)
        metadata = {**state.maya.metadata, name: new}
        what = FLAG_COMMANDS[name][value]
        text = f"{what} ({len(picked)} key{'s' if len(picked) > 1 else ''})"
        return self.edit_source(
            state.maya.replace(metadata=metadata), text, selection=frozenset(self.selection)
        )

    def set_tangent_type(self, rows: Any, side: str, tangent_type: str) -> bool:
        """Set the Maya tangent type of keys (``side`` ``"in"``, ``"out"`` or ``"both"``).

        ``fixed`` keeps each tangent's current numbers; any other type lets
        Maya compute them.  On a Houdini document this sets the function of
        the segments after the keys instead (see :meth:`set_function`).
        """
        state = self.state()
        if state is None:
            return False
        rows = sorted(int(r) for r in rows)
        if not rows:
            self.message.emit("Select keys first")
            return False
        if state.kind != MAYA:
            self.message.emit(
                "Tangent types belong to Maya curves; on a Houdini channel set the segment function"
            )
            return False
        if tangent_type not in TANGENT_TYPES:
            self.message.emit(f"unknown tangent type {tangent_type!r}")
            return False
        sides = ("in", "out") if side == "both" else (side,)
        keys = list(state.maya.keys)
        for r in rows:
            key = keys[r]
            for s in sides:
                if tangent_type == "fixed":
                    key = _fixed_side(state, r, s, key)
                else:
                    key = replace(
                        key, **{f"{s}_type": tangent_type, f"{s}_angle": None, f"{s}_weight": None}
                    )
            keys[r] = key
        label = f"Set {'' if side == 'both' else side + ' '}tangents to {tangent_type}"
        return self.edit_source(state.maya.replace(keys=tuple(keys)), label)

    def set_function(self, rows: Any, function: str) -> bool:
        """Set the Houdini function of the segments after keys (a Houdini document)."""
        state = self.state()
        if state is None:
            return False
        if state.kind != HOUDINI:
            self.message.emit(
                "Functions belong to Houdini channels; on a Maya curve set the tangent type"
            )
            return False
        if function not in FUNCTIONS:
            self.message.emit(f"unknown function {function!r}")
            return False
        keys = list(state.houdini.keys)
        rows = [r for r in sorted(int(r) for r in rows) if r < len(keys) - 1]
        if not rows:
            self.message.emit("Select keys that start a segment")
            return False
        for r in rows:
            keys[r] = replace(keys[r], function=f"{function}()")
        return self.edit_source(
            state.houdini.replace(keys=tuple(keys)), f"Set function to {function}()"
        )

    def set_weighted(self, weighted: bool) -> bool:
        """Turn the current Maya curve's weighted tangents on or off."""
        state = self.state()
        if state is None:
            return False
        if state.kind != MAYA:
            self.message.emit(
                "Weighted tangents belong to Maya curves; a Houdini channel always has accels"
            )
            return False
        if state.maya.weighted == bool(weighted):
            return True
        return self.edit_source(
            state.maya.replace(weighted=bool(weighted)),
            "Weighted tangents" if weighted else "Non-weighted tangents",
        )

    def set_infinity(self, which: str, mode: str) -> bool:
        """Set the infinity (Maya) or extrapolation (Houdini) before (``"pre"``) or after (``"post"``) the keys."""
        state = self.state()
        if state is None:
            return False
        if state.kind == MAYA:
            if mode not in INFINITY_MODES:
                self.message.emit(
                    f"unknown Maya infinity {mode!r}; expected one of {', '.join(INFINITY_MODES)}"
                )
                return False
            field = "pre_infinity" if which == "pre" else "post_infinity"
        else:
            if mode not in EXTRAPOLATIONS:
                self.message.emit(
                    f"unknown Houdini extrapolation {mode!r}; expected one of {', '.join(EXTRAPOLATIONS)}"
                )
                return False
            field = "before" if which == "pre" else "after"
        if getattr(state.source, field) == mode:
            return True
        return self.edit_source(
            state.source.replace(**{field: mode}),
            f"{'Pre' if which == 'pre' else 'Post'}-infinity {mode}",
        )

    def insert_key(self, frame: float, package: str = MAYA) -> int | None:
        """Insert a key on the curve at ``frame`` (as ``package`` draws it), keeping the curve's shape nearby.

        Returns the new key's index, or None (with a message) if a key is already there.
        """
        state = self.state()
        if state is None:
            return None
        frame = float(frame)
        frames = state.frames
        n = state.n_keys
        if n and np.min(np.abs(frames - frame)) < 1e-6:
            self.message.emit(f"There is already a key at frame {frame:g}")
            return None
        index = int(np.searchsorted(frames, frame))
        eps = 1e-4
        samples = np.array([frame - eps, frame, frame + eps])
        maya_v, houdini_v = state.evaluate(samples)
        values = maya_v if package == MAYA else houdini_v
        value = float(values[1])
        slope_frames = float((values[2] - values[0]) / (2 * eps))
        if not math.isfinite(value):
            self.message.emit(f"The curve has no value at frame {frame:g} (unevaluated expression)")
            return None
        if not math.isfinite(slope_frames):
            slope_frames = 0.0
        try:
            if state.kind == MAYA:
                angle = math.degrees(math.atan(slope_frames))
                inside = 0 < index < n
                kind = int(state.maya_kinds[index - 1]) if inside else -1
                if kind == SPAN_LINEAR:
                    key = MayaKey(frame, value, "linear", "linear")
                elif kind in (SPAN_STEP, SPAN_STEPNEXT):
                    t = state.maya.keys[index - 1].out_type
                    key = MayaKey(frame, value, t, t)
                elif inside:
                    key = MayaKey(frame, value, "fixed", "fixed", in_angle=angle, out_angle=angle)
                else:
                    key = MayaKey(frame, value, "auto", "auto")
                keys = list(state.maya.keys)
                keys.insert(index, key)
                origins: list[int | None] = list(range(n))
                origins.insert(index, None)
                source: Curve = state.maya.with_keys(tuple(keys), origins)
            else:
                slope = slope_frames * state.fps
                function = state.houdini.keys[index - 1].function if 0 < index < n else "bezier()"
                hkey = HoudiniKey(frame, value, in_slope=slope, out_slope=slope, function=function)
                keys_h = list(state.houdini.keys)
                keys_h.insert(index, hkey)
                source = state.houdini.replace(keys=tuple(keys_h))
        except ValueError as error:  # e.g. a slope past the float range times the frame rate
            self.message.emit(f"Refused: no key can be inserted at frame {frame:g}: {error}")
            return None
        if self.edit_source(source, f"Insert key at frame {frame:g}", selection=frozenset({index})):
            return index
        return None

    def delete_keys(self, rows: Any = None) -> bool:
        """Delete keys (the selection by default); a curve keeps at least one key."""
        state = self.state()
        if state is None:
            return False
        rows = set(self.selection if rows is None else (int(r) for r in rows))
        if not rows:
            self.message.emit("Select keys to delete")
            return False
        if len(rows) >= state.n_keys:
            self.message.emit("A curve keeps at least one key")
            return False
        kept = [i for i in range(state.n_keys) if i not in rows]
        keys = tuple(state.source_keys[i] for i in kept)
        source = state.source
        # A Maya key's flags (tangents locked, breakdown...) are per-key metadata: they follow it.
        edited = (
            source.with_keys(keys, kept)
            if isinstance(source, MayaCurve)
            else source.replace(keys=keys)
        )
        text = "Delete key" if len(rows) == 1 else f"Delete {len(rows)} keys"
        return self.edit_source(edited, text, selection=frozenset())

    def set_fps(self, fps: float) -> bool:
        """Change the document's frame rate: every curve is converted again.

        Keys keep their frames and Maya's angles and weights (frames-space
        numbers) stay; Houdini's slopes and accels (per second) change.
        """
        try:
            rate = check_fps(fps)
        except ValueError as error:
            self.message.emit(f"Refused: {error}")
            return False
        if not self.sources or (
            all(c.fps == rate for c in self.sources) and self.document.fps == rate
        ):
            return True
        before = dict(enumerate(self.sources))
        try:
            after = {i: _with_fps(c, rate) for i, c in before.items()}
        except ValueError as error:
            self.message.emit(f"Refused: {error}")
            return False
        # As any edit: refused if the curve shown could be converted and no longer can
        # (Maya's angles stay, so Houdini's slopes scale with the rate and may overflow).
        # Other curves are converted when shown, and say so then.
        shown = self.state()
        states_before, states_after = {}, {}
        if shown is not None:
            try:
                converted = build_state(after[self.current], self.non_weighted)
            except ValueError as error:
                message = conversion_message(after[self.current], error)
                self.message.emit(f"Refused: at {rate:g} fps, {message}")
                return False
            states_before, states_after = {self.current: shown}, {self.current: converted}
        self.undo_stack.push(
            DocumentCommand(
                self,
                before,
                after,
                self.document.fps,
                rate,
                f"Frame rate {rate:g} fps",
                states_before,
                states_after,
            )
        )
        return True


def _handle_key(
    state: CurveState, package: str, index: int, side: str, dx_frames: float, dy: float, unify: bool
) -> Any:
    """The source key after :meth:`EditorModel.set_handle`'s drag (raises ValueError if it cannot be a key)."""
    sign = 1.0 if side == "out" else -1.0
    tx, ty = sign * dx_frames, sign * dy  # the tangent direction, towards increasing time
    if tx <= 0.0:
        tx = 0.0
    other = "in" if side == "out" else "out"
    # Maya's Lock Tangent Weight (the file's weightLock): a drag turns the handle, its length stays.
    weight_locked = state.maya.weighted and state.key_flags(index).get("weights_locked") is True
    if weight_locked:
        # The key's own number where it has one (the resolved one can differ in its last bit).
        stored = getattr(state.maya.keys[index], f"{side}_weight")
        locked_weight = float(
            getattr(state, f"maya_{side}_weight")[index] if stored is None else stored
        )
    if package == MAYA:
        angle = (
            math.degrees(math.atan2(ty, tx))
            if (tx or ty)
            else float(getattr(state, f"maya_{side}_angle")[index])
        )
        weight = math.hypot(tx, ty)
        if weight_locked:
            weight = locked_weight
        key = source_key_with_maya_tangent(
            state, index, side, angle, weight if state.maya.weighted else None
        )
        if unify:
            staged = state.with_source_keys(index, [key])[0]
            key = source_key_with_maya_tangent(staged, index, other, angle, None)
    else:
        fps = state.fps
        seconds = max(tx / fps, 1e-9)
        slope = ty / seconds
        accel = math.hypot(seconds, ty)
        if weight_locked:
            angle = float(houdini_to_maya(slope, accel, fps)[0])
            key = source_key_with_maya_tangent(state, index, side, angle, locked_weight)
            if unify:  # the other side turns too, and keeps its weight
                staged = state.with_source_keys(index, [key])[0]
                key = source_key_with_maya_tangent(staged, index, other, angle, None)
            return key
        if state.kind == MAYA and not state.maya.weighted:
            key = source_key_with_houdini_tangent(state, index, side, slope, None)
        else:
            key = source_key_with_houdini_tangent(state, index, side, slope, accel)
        if unify:
            staged = state.with_source_keys(index, [key])[0]
            key = source_key_with_houdini_tangent(staged, index, other, slope, None)
    return key


def _other_side_turned(
    state: CurveState, index: int, side: str, key: Any, angle_between: float
) -> Any:
    """``key`` (key ``index`` with ``side`` set) with its other side at ``angle_between`` degrees from it.

    The angle is Maya's (frames, value), held to [-90, 90]; the other side
    keeps its weight.
    """
    staged = state.with_source_keys(index, [key])[0]
    other = "in" if side == "out" else "out"
    angle = float(getattr(staged, f"maya_{side}_angle")[index]) + angle_between
    return source_key_with_maya_tangent(staged, index, other, min(max(angle, -90.0), 90.0), None)


def _retimed_breakdowns(state: CurveState, moved: list[int], dframe: float) -> dict[int, Any]:
    """The source keys of the Maya breakdowns that keys ``moved`` re-time (:func:`breakdown_frames`)."""
    breakdowns = state.breakdowns
    if breakdowns is None:
        return {}
    placed = breakdown_frames(state.frames, breakdowns, moved, dframe)
    return {i: replace(state.source_keys[i], frame=frame) for i, frame in placed.items()}


def _tangents_by_hand(before: HoudiniKey, after: HoudiniKey) -> HoudiniKey:
    """A Houdini key after an edit: no longer marked automatic where its slopes or accels changed."""
    if (before.in_slope, before.out_slope, before.in_accel, before.out_accel) == (
        after.in_slope,
        after.out_slope,
        after.in_accel,
        after.out_accel,
    ):
        return after
    return tangents_set_by_hand(after)


def _fixed_side(state: CurveState, row: int, side: str, key: MayaKey) -> MayaKey:
    angle = float(getattr(state, f"maya_{side}_angle")[row])
    weight = float(getattr(state, f"maya_{side}_weight")[row]) if state.maya.weighted else None
    return replace(
        key, **{f"{side}_type": "fixed", f"{side}_angle": angle, f"{side}_weight": weight}
    )


def segment_seconds(state: CurveState, row: int, side: str) -> float | None:
    """Length in seconds of the segment before (``in``) or after (``out``) key ``row``; None at an end."""
    n = state.n_keys
    if side == "in":
        if row == 0:
            return None
        return float(state.frames[row] - state.frames[row - 1]) / state.fps
    if row >= n - 1:
        return None
    return float(state.frames[row + 1] - state.frames[row]) / state.fps


def _with_fps(curve: Curve, fps: float) -> Curve:
    """The curve at a new frame rate, keeping its shape in frames (Maya's angles and weights)."""
    if isinstance(curve, MayaCurve):
        return curve.replace(fps=fps)
    assert isinstance(curve, HoudiniChannel)
    old = curve.fps
    keys = []
    for key in curve.keys:
        changes: dict[str, Any] = {}
        for side in ("in", "out"):
            slope = getattr(key, f"{side}_slope")
            accel = getattr(key, f"{side}_accel")
            if accel is None:
                changes[f"{side}_slope"] = slope * fps / old
            else:
                angle, weight = houdini_to_maya(slope, accel, old)
                new_slope, new_accel = maya_to_houdini(angle, weight, fps)
                changes[f"{side}_slope"] = float(new_slope)
                changes[f"{side}_accel"] = float(new_accel)
        keys.append(replace(key, **changes))
    return curve.replace(keys=tuple(keys), fps=fps)


__all__ = [
    "EditError",
    "EditorModel",
    "houdini_key_with_tangent",
    "maya_key_with_tangent",
    "parse_number",
    "segment_seconds",
    "source_kind",
]
