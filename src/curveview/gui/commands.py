"""Undoable commands: every edit in the window is one of these on the model's QUndoStack.

A command keeps the curve states before and after the edit (states are
immutable, see :mod:`curveview.gui.state`), so undo and redo restore every
number exactly, bit for bit, without converting anything again.  The moves of
one drag merge into one command: :func:`push` folds each move into the
drag's command itself instead of letting QUndoStack merge it.  PySide keeps
every Python command QUndoStack merges and deletes alive (the stack's wrapper
still holds it), so merging through ``QUndoStack.push`` kept every move's
states: about 0.2 MB a move on a 2,000-key curve, never freed.
"""

# Qt and pyqtgraph names (mouseDragEvent, sigRangeChanged...) are camelCase.
# ruff: noqa: N802

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtGui import QUndoCommand, QUndoStack

from curveview.gui.state import CurveState

if TYPE_CHECKING:
    from curveview.gui.model import EditorModel

#: QUndoCommand id shared by commands that may merge (the moves of one drag).
MERGE_ID = 4242


def _union(a: tuple[int, int] | None, b: tuple[int, int] | None) -> tuple[int, int] | None:
    if a is None or b is None:
        return None
    return min(a[0], b[0]), max(a[1], b[1])


class StateCommand(QUndoCommand):
    """Replace one curve's state.

    Parameters
    ----------
    model
        The editor model.
    index
        The curve's index in the document.
    before, after
        States before and after the edit.
    dirty
        The key range the edit reaches (plots re-evaluate only its frames), or
        None for a change of the whole curve.
    text
        What the Edit menu shows ("Undo Move key").
    merge
        Drag id: consecutive commands with the same id merge into one.
    selection
        Key selection to restore on undo and set on redo (None: keep).
    """

    def __init__(
        self,
        model: EditorModel,
        index: int,
        before: CurveState,
        after: CurveState,
        dirty: tuple[int, int] | None,
        text: str,
        merge: int | None = None,
        selection: tuple[frozenset[int], frozenset[int]] | None = None,
    ) -> None:
        super().__init__(text)
        self.model = model
        self.index = index
        self.before = before
        self.after = after
        self.dirty = dirty
        self.merge = merge
        self.selection = selection

    def redo(self) -> None:
        """Apply the edit."""
        self.model._apply_state(self.index, self.after, self.dirty)
        if self.selection is not None:
            self.model.set_selection(self.selection[1])

    def undo(self) -> None:
        """Restore the state before the edit."""
        self.model._apply_state(self.index, self.before, self.dirty)
        if self.selection is not None:
            self.model.set_selection(self.selection[0])

    def id(self) -> int:
        """Commands of one drag share an id so that they merge."""
        return MERGE_ID if self.merge is not None else -1

    def merges(self, other: QUndoCommand) -> bool:
        """Whether ``other`` is a later move of the same drag on the same curve."""
        return (
            isinstance(other, StateCommand)
            and self.merge is not None
            and other.merge == self.merge
            and other.index == self.index
        )

    def mergeWith(self, other: QUndoCommand) -> bool:
        """Absorb the next move of the same drag."""
        if not self.merges(other):
            return False
        assert isinstance(other, StateCommand)
        self.after = other.after
        self.dirty = _union(self.dirty, other.dirty)
        return True


def push(stack: QUndoStack, command: QUndoCommand) -> None:
    """Do ``command`` and put it on ``stack``, as ``stack.push`` does, merging a drag's moves here.

    A move of the drag whose command is on top of the stack is done and
    absorbed into that command, under the conditions QUndoStack itself
    merges on (nothing to redo, the top is not the saved state); every other
    command goes through ``stack.push``.  Merging here rather than in Qt
    lets each move's command and states be freed (see the module notes).
    """
    index = stack.index()
    top = stack.command(index - 1) if index > 0 else None
    if (
        isinstance(top, StateCommand)
        and index == stack.count()
        and index != stack.cleanIndex()
        and top.merges(command)
    ):
        command.redo()
        top.mergeWith(command)
        return
    stack.push(command)


class DocumentCommand(QUndoCommand):
    """Replace several source curves and the document's frame rate at once (e.g. a new fps).

    Parameters
    ----------
    model
        The editor model.
    before, after
        Source curves by document index, before and after.
    fps_before, fps_after
        The document's frame rate before and after.
    text
        What the Edit menu shows.
    states_before, states_after
        States already built for some of those curves (the one shown), kept
        so that redo and undo need not convert them again.
    """

    def __init__(
        self,
        model: EditorModel,
        before: dict[int, Any],
        after: dict[int, Any],
        fps_before: float,
        fps_after: float,
        text: str,
        states_before: dict[int, CurveState] | None = None,
        states_after: dict[int, CurveState] | None = None,
    ) -> None:
        super().__init__(text)
        self.model = model
        self.before = before
        self.after = after
        self.fps_before = fps_before
        self.fps_after = fps_after
        self.states_before = states_before or {}
        self.states_after = states_after or {}

    def redo(self) -> None:
        """Apply the change."""
        self.model._apply_sources(self.after, self.fps_after, self.states_after)

    def undo(self) -> None:
        """Restore the curves as they were."""
        self.model._apply_sources(self.before, self.fps_before, self.states_before)
