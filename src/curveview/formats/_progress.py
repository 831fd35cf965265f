"""Progress reports of the readers of big files: the fraction done, now and then, never going back."""

from __future__ import annotations

from collections.abc import Callable

#: A reader's progress callback: the fraction of the read done, 0 to 1 (``formats.Progress``).
Progress = Callable[[float], None]


class ReadProgress:
    """The progress of one read, passed to its callback.

    The fractions given never go down, even when a part of the read is run
    again (a reader that parses a second time to locate an error): a fraction
    below one already given is given again as the highest so far, so that the
    callback still runs and can stop the read.

    Parameters
    ----------
    progress
        The callback, or None (then nothing is reported).
    """

    def __init__(self, progress: Progress | None) -> None:
        self.progress = progress
        self.highest = 0.0

    def report(self, fraction: float) -> None:
        """Give the callback ``fraction`` (or the highest fraction given so far, if that is more)."""
        if self.progress is not None:
            self.highest = max(fraction, self.highest)
            self.progress(self.highest)

    def part(self, first: float, last: float) -> Progress:
        """A callback for a nested read (its own 0 to 1) that covers ``first`` to ``last`` of this one."""

        def report(fraction: float) -> None:
            self.report(first + (last - first) * fraction)

        return report

    def stage(self, size: int, first: float, last: float) -> Stage:
        """A part of the read, from fraction ``first`` to ``last``, as a position out of ``size``."""
        return Stage(self, size, first, last)


class Stage:
    """One part of a read, reporting how far it has gone as a share of the whole read.

    :meth:`at` is told the position reached (a character offset, a count of
    segments...) out of ``size`` and reports about every 1 % of the stage, so
    that a loop may tell it every step at little cost.

    Parameters
    ----------
    read
        The read's progress.
    size
        The position at the end of the stage (0 is taken as 1).
    first, last
        The fractions of the whole read at the stage's start and end.
    """

    def __init__(self, read: ReadProgress, size: int, first: float, last: float) -> None:
        self.read = read
        self.size = max(size, 1)
        self.first, self.last = first, last
        self._step = self.size / 100.0
        self._next = 0.0

    def at(self, position: float) -> None:
        """Report ``position`` (of ``size``) if it is 1 % of the stage past the last report."""
        if self.read.progress is None or position < self._next:
            return
        self._next = position + self._step
        self.read.report(self.first + (self.last - self.first) * min(position / self.size, 1.0))

    def done(self) -> None:
        """Report the end of the stage."""
        self.read.report(self.last)
