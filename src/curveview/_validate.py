"""Small checks shared by the models: every bad value gets a ValueError that names it."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any


def finite(value: Any, what: str) -> float:
    """Return ``value`` as a finite float, or raise ``ValueError`` naming ``what``."""
    if type(value) is float and math.isfinite(value):
        return value
    if isinstance(value, bool):
        raise ValueError(f"{what} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return number


def optional_finite(value: Any, what: str) -> float | None:
    """Like :func:`finite`, letting ``None`` through."""
    return None if value is None else finite(value, what)


def optional_length(value: Any, what: str) -> float | None:
    """A finite, non-negative length, or ``None``."""
    if value is None:
        return None
    number = finite(value, what)
    if number < 0.0:
        raise ValueError(f"{what} is a length and must be >= 0, got {value!r}")
    return number


def choice(
    value: Any, allowed: Iterable[str], what: str, aliases: dict[str, str] | None = None
) -> str:
    """Return ``value`` if it is one of ``allowed`` (after ``aliases``), else raise ``ValueError``."""
    allowed = tuple(allowed)
    if value in allowed:
        return str(value)
    if isinstance(value, str):
        key = value.strip()
        if aliases and key in aliases:
            key = aliases[key]
        if key in allowed:
            return key
    raise ValueError(f"unknown {what} {value!r}; expected one of {', '.join(allowed)}")
