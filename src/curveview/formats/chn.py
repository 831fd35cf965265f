"""Houdini ``.chn`` channel blocks: read and write.

A ``.chn`` block holds the animated channels of one node, as Houdini stores
them inside a ``.hip`` archive (record ``obj/geo1/sphere2.chn``) and as
``chwrite`` writes them::

    {
        channel tx {
          lefttype = extend
          righttype = extend
          default = 9.5
          flags = 0
          start = 0.5
          segment { options = { autoslope ai ao }
             length = 0.958 value = -3.2 9.5 slope = 7.7 11.0 accel = 1.75 2.67 expr = bezier() }
          segment { length = 0 value = 9.5 -3.2 slope = 11.0 7.7 accel = 0.59 0.58 expr = bezier() }
        }
    }

Units: ``start`` and ``length`` are seconds; slopes are value per second;
accels are handle lengths in (seconds, value) space (SEMANTICS.md §1).

Reading maps segment ``i`` onto key ``i`` (see :func:`parse_chn_text`);
:mod:`curveview.formats.hip` reuses the same parser for the ``*.chn`` records
of a ``.hip`` archive.  Writing produces the same grammar, from
:class:`~curveview.houdini.HoudiniChannel` objects (Maya curves are converted
with :func:`curveview.bridge.to_houdini`).  Grammar notes and limits are in
``docs/formats_houdini.md``.
"""

from __future__ import annotations

import bisect
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from curveview.document import Document, FormatError
from curveview.houdini import EXTRAPOLATIONS, HoudiniChannel, HoudiniKey, function_name
from curveview.units import check_fps

FloatArray = NDArray[np.float64]

#: Frame rate assumed for a bare ``.chn`` file, which does not store one.
DEFAULT_FPS = 24.0

#: Segment option words Houdini writes (tie and auto-slope flags); others are kept and reported.
KNOWN_OPTIONS = frozenset({"untie", "iv", "ov", "is", "os", "ia", "oa", "autoslope", "ai", "ao"})

#: Frames this close to a whole frame are read as that frame (lengths are differences of times).
FRAME_SNAP = 1e-9

# A token: a double-quoted string (\" escapes) standing alone, a lone stray quote
# (an error), or any other run of non-blank characters.
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"(?=\s|\Z)|"|[^\s"]\S*')
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_NUMBER_RE = re.compile(_NUMBER)
_NUMBER_LINES = re.compile(rf"(?:{_NUMBER}\n)*{_NUMBER}")
_UNESCAPE = re.compile(r'\\(["\\])')
_NAME = re.compile(r"^[A-Za-z_][\w:.]*$")
_NUM_TOKEN = r"[^\s{}=\"]\S*"
# A segment exactly as Houdini writes it (fields in this order, nothing else); anything
# else goes through the token parser, which also words the errors.
_FAST_SEGMENT = re.compile(
    r"segment\s+\{\s+"
    r"(?:options\s+=\s+\{(?P<options>[^{}\"=]*)\}\s+)?"
    rf"length\s+=\s+(?P<length>{_NUM_TOKEN})\s+"
    rf"(?:value\s+=\s+(?P<v0>{_NUM_TOKEN})\s+(?P<v1>{_NUM_TOKEN})\s+)?"
    rf"(?:slope\s+=\s+(?P<s0>{_NUM_TOKEN})\s+(?P<s1>{_NUM_TOKEN})\s+)?"
    rf"(?:accel\s+=\s+(?P<a0>{_NUM_TOKEN})\s+(?P<a1>{_NUM_TOKEN})\s+)?"
    r"expr\s+=\s+(?P<expr>\"(?:[^\"\\]|\\.)*\"|[^\s\"{}=]\S*)\s+"
    r"(?:language\s+=\s+(?P<language>[^\s{}=\"]+)\s+)?"
    r"\}(?=\s|\Z)"
)
_SAFE_CHANNEL = re.compile(r"[^\w]")

# Extrapolation names as Houdini writes them, for each curveview mode.
_EXTRAPOLATION_NAMES = {
    "hold": "extend",
    "slope": "slope",
    "cycle": "cycle",
    "cycleoffset": "cycleoffset",
    "oscillate": "oscillate",
}


# ---------------------------------------------------------------------------
# locations


@dataclass(frozen=True)
class TextSource:
    """Where a chn text comes from, to word errors.

    Parameters
    ----------
    path
        The file named in errors.
    text
        The whole text being parsed.
    record
        For a record inside a ``.hip`` archive: its name (``obj/geo1/sphere2.chn``).
    data_offset
        For a record: the byte offset of its data in the archive.  Errors then
        carry the byte offset of the bad token (and the record's line number in
        the message); without it they carry the line number.
    """

    path: str | Path
    text: str
    record: str | None = None
    data_offset: int | None = None

    def line_of(self, pos: int) -> int:
        """1-based line number of character ``pos``."""
        return self.text.count("\n", 0, pos) + 1

    def error(self, pos: int, message: str) -> FormatError:
        """A :class:`FormatError` at character ``pos`` of the text."""
        line = self.line_of(pos)
        if self.data_offset is None:
            return FormatError(self.path, message, line=line)
        offset = self.data_offset + len(self.text[:pos].encode("utf-8"))
        return FormatError(
            self.path, f"record {self.record!r}, line {line}: {message}", offset=offset
        )

    def where(self, pos: int) -> str:
        """``line N`` (or ``record R line N``) for warnings."""
        line = self.line_of(pos)
        return f"line {line}" if self.record is None else f"record {self.record!r} line {line}"


# ---------------------------------------------------------------------------
# raw parse tree: numbers are kept as slots into one bulk-converted array


@dataclass
class _RawSegment:
    tok: int
    length: int = -1
    value: tuple[int, int] | None = None
    slope: tuple[int, int] | None = None
    accel: tuple[int, int] | None = None
    expr: str | None = None
    language: str | None = None
    options: list[str] | None = None
    options_tok: int = -1
    extra: list[list[Any]] = field(default_factory=list)
    seen: set[str] = field(default_factory=set)


@dataclass
class _RawChannel:
    name: str
    tok: int
    default: int = -1
    start: int = -1
    words: dict[str, str] = field(default_factory=dict)
    word_toks: dict[str, int] = field(default_factory=dict)
    extra: list[list[Any]] = field(default_factory=list)
    segments: list[_RawSegment] = field(default_factory=list)
    seen: set[str] = field(default_factory=set)


def unescape(token: str) -> str:
    """The text of a bare or double-quoted token: quotes removed, ``\\"`` and ``\\\\`` unescaped."""
    if len(token) >= 2 and token[0] == '"' and token[-1] == '"':
        token = token[1:-1]
    return _UNESCAPE.sub(r"\1", token)


def quote_expression(expression: str) -> str:
    """An expression as a chn token: bare when it has no blanks or braces, else double-quoted.

    Backslashes and double quotes are escaped either way, which is how
    Houdini writes ``chs(\\"../file\\")``.
    """
    escaped = expression.replace("\\", "\\\\").replace('"', '\\"')
    if escaped and not re.search(r"[\s{}]", escaped) and not escaped.startswith('\\"'):
        return escaped
    return f'"{escaped}"'


class _Parser:
    def __init__(self, source: TextSource):
        self.src = source
        matches = list(_TOKEN.finditer(source.text))
        self.tok = [m.group() for m in matches]
        self.pos = [m.start() for m in matches]
        self.n = len(self.tok)
        self.i = 0
        self.numbers: list[str] = []
        self.number_pos: list[int] = []  # character position of each number

    # -- token helpers ------------------------------------------------------

    def at(self, i: int) -> str | None:
        return self.tok[i] if i < self.n else None

    def error(self, i: int, message: str) -> FormatError:
        if i >= self.n:
            return self.src.error(len(self.src.text), f"{message}, but the text ends")
        return self.src.error(self.pos[i], f"{message}, got {self.tok[i]!r}")

    def next(self, what: str) -> str:
        if self.i >= self.n:
            raise self.error(self.i, f"expected {what}")
        token = self.tok[self.i]
        if token == '"':
            raise self.src.error(
                self.pos[self.i], "unterminated quoted string: expected a closing '\"'"
            )
        self.i += 1
        return token

    def expect(self, word: str, context: str) -> None:
        if self.at(self.i) != word:
            raise self.error(self.i, f"expected {word!r} {context}")
        self.i += 1

    def number(self, what: str) -> int:
        """Record the next token as a number; returns its slot."""
        i = self.i
        token = self.next(what)
        if token in ("{", "}", "=") or self.at(self.i) == "=":
            raise self.error(i, f"expected {what}")
        self.numbers.append(token)
        self.number_pos.append(self.pos[i])
        return len(self.numbers) - 1

    def add_number(self, text: str, pos: int) -> int:
        self.numbers.append(text)
        self.number_pos.append(pos)
        return len(self.numbers) - 1

    def field_name(self, context: str) -> tuple[str, int]:
        i = self.i
        name = self.next(f"a field name or '}}' {context}")
        if name in ("{", "=") or not _NAME.match(name):
            raise self.error(i, f"expected a field name or '}}' {context}")
        self.expect("=", f"after {name!r}")
        return name, i

    def generic_value(self) -> list[str]:
        """Tokens of an unknown field: a balanced {...} block or the tokens up to the next field."""
        out: list[str] = []
        if self.at(self.i) == "{":
            depth = 0
            while True:
                token = self.next("a closing '}'")
                out.append(token)
                depth += {"{": 1, "}": -1}.get(token, 0)
                if depth == 0:
                    return out
        while self.i < self.n:
            token = self.tok[self.i]
            if token in ("}", "{") or token == "segment" or self.at(self.i + 1) == "=":
                break
            out.append(self.next("a value"))
        if not out:
            raise self.error(self.i, "expected a value")
        return out

    # -- grammar ------------------------------------------------------------

    def parse(self) -> list[_RawChannel]:
        if self.n == 0:
            raise self.src.error(0, "empty channel block: expected '{' then 'channel NAME { ... }'")
        channels: list[_RawChannel] = []
        while self.i < self.n:
            self.expect("{", "opening a channel block")
            while self.at(self.i) != "}":
                if self.at(self.i) != "channel":
                    raise self.error(self.i, "expected 'channel NAME {' or '}'")
                channels.append(self.channel())
            self.i += 1
        return channels

    def channel(self) -> _RawChannel:
        start_tok = self.i
        self.i += 1
        name_i = self.i
        name = self.next("a channel name")
        if name in ("{", "}", "="):
            raise self.error(name_i, "expected a channel name")
        raw = _RawChannel(name=unescape(name), tok=start_tok)
        self.expect("{", f"after 'channel {name}'")
        while True:
            token = self.at(self.i)
            if token == "}":
                self.i += 1
                return raw
            if token == "segment":
                raw.segments.append(self.segment())
                continue
            key, key_i = self.field_name(f"in channel {raw.name!r}")
            if key in raw.seen:
                raise self.error(
                    key_i, f"duplicate field in channel {raw.name!r}: expected each field once"
                )
            raw.seen.add(key)
            if key == "default":
                raw.default = self.number("a number after 'default ='")
            elif key == "start":
                raw.start = self.number("a time in seconds after 'start ='")
            elif key in ("lefttype", "righttype", "flags", "defaultString", "defaultstring"):
                raw.word_toks[key] = self.i
                raw.words[key] = self.next(f"a value after {key!r}")
            else:
                raw.extra.append([key, self.generic_value(), key_i])

    def segment(self) -> _RawSegment:
        fast = _FAST_SEGMENT.match(self.src.text, self.pos[self.i])
        if fast is not None:
            return self.fast_segment(fast)
        seg = _RawSegment(tok=self.i)
        self.i += 1
        self.expect("{", "after 'segment'")
        while True:
            if self.at(self.i) == "}":
                self.i += 1
                break
            key, key_i = self.field_name("in a segment")
            if key in seg.seen:
                raise self.error(key_i, "duplicate field in segment: expected each field once")
            seg.seen.add(key)
            if key == "length":
                seg.length = self.number("a length in seconds after 'length ='")
            elif key in ("value", "slope", "accel"):
                pair = (
                    self.number(f"two numbers after '{key} ='"),
                    self.number(f"two numbers after '{key} ='"),
                )
                setattr(seg, key, pair)
            elif key == "expr":
                expr_i = self.i
                token = self.next("an expression after 'expr ='")
                if token in ("{", "}"):
                    raise self.error(expr_i, "expected an expression after 'expr ='")
                seg.expr = unescape(token)
            elif key == "language":
                seg.language = self.next("a language after 'language ='")
            elif key == "options":
                seg.options_tok = self.i
                self.expect("{", "after 'options ='")
                words: list[str] = []
                while self.at(self.i) != "}":
                    word = self.next("option words and '}'")
                    if word in ("{", "="):
                        raise self.error(self.i - 1, "expected option words and '}'")
                    words.append(word)
                self.i += 1
                seg.options = words
            else:
                seg.extra.append([key, self.generic_value(), key_i])
        if seg.length < 0:
            raise self.src.error(
                self.pos[seg.tok], "segment without 'length = L': expected a length in seconds"
            )
        if seg.expr is None:
            raise self.src.error(
                self.pos[seg.tok],
                "segment without 'expr = ...': expected an expression such as bezier()",
            )
        return seg

    def fast_segment(self, m: re.Match[str]) -> _RawSegment:
        """A segment in Houdini's own field order, matched by one regular expression."""
        seg = _RawSegment(tok=self.i)
        if m.group("options") is not None:
            seg.options = m.group("options").split()
            seg.options_tok = self.i + 1
        seg.length = self.add_number(m.group("length"), m.start("length"))
        for attr, a, b in (("value", "v0", "v1"), ("slope", "s0", "s1"), ("accel", "a0", "a1")):
            if m.group(a) is not None:
                pair = (
                    self.add_number(m.group(a), m.start(a)),
                    self.add_number(m.group(b), m.start(b)),
                )
                setattr(seg, attr, pair)
        seg.expr = unescape(m.group("expr"))
        seg.language = m.group("language")
        self.i = bisect.bisect_left(self.pos, m.end())
        return seg

    # -- numbers ------------------------------------------------------------

    def convert_numbers(self) -> FloatArray:
        """All numeric tokens in one conversion; the first bad one is reported with its line."""
        if not self.numbers:
            return np.zeros(0)
        if _NUMBER_LINES.fullmatch("\n".join(self.numbers)) is None:
            for slot, token in enumerate(self.numbers):
                if not _NUMBER_RE.fullmatch(token):
                    what = (
                        "a finite number"
                        if token.lower().lstrip("+-") in ("nan", "inf", "infinity")
                        else "a number"
                    )
                    raise self.src.error(self.number_pos[slot], f"expected {what}, got {token!r}")
        return np.array(self.numbers, dtype=np.float64)

    def slot_error(self, slot: int, message: str) -> FormatError:
        return self.src.error(self.number_pos[slot], f"{message}, got {self.numbers[slot]!r}")


# ---------------------------------------------------------------------------
# reading


def _pairs(
    segments: Sequence[_RawSegment], attr: str, numbers: FloatArray
) -> tuple[FloatArray, FloatArray]:
    slots = np.array([getattr(s, attr) or (-1, -1) for s in segments], dtype=np.int64).reshape(
        -1, 2
    )
    values = np.where(slots >= 0, numbers[np.maximum(slots, 0)] if numbers.size else 0.0, np.nan)
    return values[:, 0], values[:, 1]


def frames_from_seconds(seconds: FloatArray, fps: float) -> FloatArray:
    """Houdini frames ``seconds * fps + 1``, snapped to whole frames within :data:`FRAME_SNAP`."""
    frames = np.asarray(seconds, dtype=np.float64) * fps + 1.0
    rounded = np.round(frames)
    return np.where(np.abs(frames - rounded) <= FRAME_SNAP, rounded, frames)


def extrapolation_mode(word: str) -> str | None:
    """curveview's extrapolation mode for a Houdini ``lefttype``/``righttype`` word, or None if unknown."""
    try:
        return HoudiniChannel((), before=unescape(word)).before
    except ValueError:
        return None


def _extrapolation(
    word: str | None, side: str, channel: str, warnings: list[str], where: str
) -> str:
    if word is None:
        return "hold"
    mode = extrapolation_mode(word)
    if mode is None:
        warnings.append(
            f"channel {channel!r} ({where}): unknown {side} {word!r}, kept; evaluated as hold "
            f"(curveview knows {', '.join(EXTRAPOLATIONS)} and extend)"
        )
        return "hold"
    return mode


def expression_warnings(channel: HoudiniChannel, where: str) -> list[str]:
    """Warnings about a channel's expressions that curveview does not evaluate.

    Parameters
    ----------
    channel
        The channel read.
    where
        Location added to each message (``line 12``).

    Returns
    -------
    list of str
        One message per unevaluated segment (drawn as a gap), and one for a
        last key whose expression is not evaluated (a single-key expression
        channel, which Houdini evaluates everywhere, or a closing segment's
        expression).
    """
    out = [f"{message} ({where})" for message in channel.warnings]
    keys = channel.keys
    if keys and function_name(keys[-1].function) is None:
        last = keys[-1]
        if len(keys) == 1:
            out.append(
                f"channel {channel.name!r} ({where}): a single key with expression {last.function!r}; "
                "Houdini evaluates it everywhere, curveview does not evaluate it and shows the stored value"
            )
        else:
            out.append(
                f"channel {channel.name!r} ({where}): the last key (frame {last.frame:g}) carries expression "
                f"{last.function!r}, which curveview does not evaluate; it holds the last value after it"
            )
    return out


def parse_chn_text(
    text: str,
    *,
    path: str | Path,
    node: str,
    fps: float,
    record: str | None = None,
    data_offset: int | None = None,
) -> tuple[list[HoudiniChannel], list[str]]:
    """Parse the text of a chn block into channels.

    This is the one chn parser: :func:`read` uses it for bare ``.chn`` files
    and :mod:`curveview.formats.hip` for the ``*.chn`` records of an archive.

    Parameters
    ----------
    text
        The block, ``{ channel NAME { ... } ... }``.
    path
        The file, for error messages.
    node
        Node path prefixed to each channel name (``obj/geo1/sphere2`` gives
        ``obj/geo1/sphere2/tx``); empty for no prefix.
    fps
        Frame rate used to turn seconds into Houdini frames, ``frame = seconds * fps + 1``.
    record, data_offset
        For a record of a ``.hip`` archive: its name and the byte offset of its
        data, so errors give the byte offset in the archive.

    Returns
    -------
    channels, warnings
        The channels in file order, and messages about content kept but not
        understood (unevaluated expressions, unknown fields and options).

    Raises
    ------
    FormatError
        For any malformed content, with the line (or byte offset) and what was expected.

    Notes
    -----
    Segment ``i`` gives key ``i`` at the segment's start time:
    ``value``/``out_slope``/``out_accel``/``function`` from the segment's start
    (index 0 of its pairs), ``in_slope``/``in_accel`` and the entering value from
    the previous segment's end (index 1).  The last, zero-length segment's end
    pair belongs to the first key's entering side.  A missing ``value`` or
    ``slope`` pair is ``0 0``; a missing ``accel`` pair is Houdini's default
    accel (``None``).
    """
    fps = check_fps(fps)
    source = TextSource(path, text, record, data_offset)
    parser = _Parser(source)
    raw_channels = parser.parse()
    numbers = parser.convert_numbers()
    bad = np.flatnonzero(~np.isfinite(numbers))
    if bad.size:
        raise parser.slot_error(int(bad[0]), "expected a finite number")
    channels: list[HoudiniChannel] = []
    warnings: list[str] = []
    names: set[str] = set()
    for raw in raw_channels:
        full = f"{node}/{raw.name}" if node else raw.name
        if full in names:
            raise source.error(
                parser.pos[raw.tok],
                f"channel {raw.name!r} appears twice: expected each channel once",
            )
        names.add(full)
        channels.append(_build_channel(raw, full, node, fps, numbers, parser, warnings))
    return channels, warnings


def _build_channel(
    raw: _RawChannel,
    full: str,
    node: str,
    fps: float,
    numbers: FloatArray,
    parser: _Parser,
    warnings: list[str],
) -> HoudiniChannel:
    source = parser.src
    where = source.where(parser.pos[raw.tok])
    segs = raw.segments
    n = len(segs)
    lengths = numbers[np.array([s.length for s in segs], dtype=np.int64)] if n else np.zeros(0)
    for i, seg in enumerate(segs):
        if lengths[i] < 0.0:
            raise parser.slot_error(seg.length, "expected a length >= 0 seconds")
        if lengths[i] == 0.0 and i < n - 1:
            raise parser.slot_error(
                seg.length,
                f"segment {i} of channel {raw.name!r} has length 0 but is not the last: expected a length > 0",
            )
    v0, v1 = _pairs(segs, "value", numbers)
    s0, s1 = _pairs(segs, "slope", numbers)
    a0, a1 = _pairs(segs, "accel", numbers)
    v0, v1, s0, s1 = (np.nan_to_num(x, nan=0.0) for x in (v0, v1, s0, s1))
    for pair in (s.accel for s in segs):
        if pair is not None:
            for slot in pair:
                if numbers[slot] < 0.0:
                    raise parser.slot_error(slot, "expected an accel >= 0 (a handle length)")
    start = float(numbers[raw.start]) if raw.start >= 0 else 0.0
    seconds = np.cumsum(np.concatenate([[start], lengths]))
    open_end = n > 0 and lengths[-1] > 0.0
    key_seconds = seconds if open_end else seconds[:n]
    frames = frames_from_seconds(key_seconds, fps)
    if np.any(np.diff(frames) <= 0.0):
        i = int(np.flatnonzero(np.diff(frames) <= 0.0)[0])
        raise parser.slot_error(
            segs[i].length, "segment too short: the keys it joins fall on the same frame"
        )

    keys: list[HoudiniKey] = []
    bezier_without_accel = 0
    # Plain Python floats (None for a missing accel) for the per-key loop.
    fl, v0l, v1l, s0l, s1l = (x.tolist() for x in (frames, v0, v1, s0, s1))
    a0l = [None if math.isnan(x) else x for x in a0.tolist()]
    a1l = [None if math.isnan(x) else x for x in a1.tolist()]
    for i, seg in enumerate(segs):
        prev = i - 1 if i > 0 else (None if open_end else n - 1)
        entering = v1l[prev] if prev is not None else v0l[i]
        metadata: dict[str, Any] = {"chn_options": list(seg.options or ())}
        if seg.options is not None:
            unknown = [w for w in seg.options if w not in KNOWN_OPTIONS]
            if unknown:
                warnings.append(
                    f"channel {full!r} ({source.where(parser.pos[seg.options_tok])}): unknown segment "
                    f"options {unknown}, kept"
                )
        if seg.language is not None:
            metadata["language"] = seg.language
        if seg.extra:
            metadata["chn_extra"] = [[k, v] for k, v, _ in seg.extra]
            for k, _, tok in seg.extra:
                warnings.append(
                    f"channel {full!r} ({source.where(parser.pos[tok])}): unknown segment field {k!r}, kept"
                )
        if (
            seg.accel is None
            and function_name(seg.expr or "") == "bezier"
            and (i < n - 1 or open_end)
        ):
            bezier_without_accel += 1
        keys.append(
            HoudiniKey(
                frame=fl[i],
                value=v0l[i],
                in_slope=s1l[prev] if prev is not None else 0.0,
                out_slope=s0l[i],
                in_accel=a1l[prev] if prev is not None else None,
                out_accel=a0l[i],
                function=seg.expr or "",
                in_value=None if entering == v0l[i] else entering,
                metadata=metadata,
            )
        )
    if open_end:
        last = segs[-1]
        keys.append(
            HoudiniKey(
                frame=float(frames[n]),
                value=float(v1[-1]),
                in_slope=float(s1[-1]),
                out_slope=float(s1[-1]),
                in_accel=None if np.isnan(a1[-1]) else float(a1[-1]),
                out_accel=None,
                function=last.expr or "",
            )
        )
        warnings.append(
            f"channel {full!r} ({where}): the last segment has length {lengths[-1]!r} s instead of 0; "
            "read as ending in a key at its end"
        )

    channel_md: dict[str, Any] = {"node": node, "chn_name": raw.name}
    for word_name, word in raw.words.items():
        channel_md[word_name] = word
    if raw.extra:
        channel_md["chn_extra"] = [[k, v] for k, v, _ in raw.extra]
        for k, _, tok in raw.extra:
            warnings.append(
                f"channel {full!r} ({source.where(parser.pos[tok])}): unknown channel field {k!r}, kept"
            )
    if open_end:
        channel_md["chn_open_end"] = True
    for word_name in ("defaultString", "defaultstring"):
        if word_name in raw.words:
            warnings.append(
                f"channel {full!r} ({where}): string default {unescape(raw.words[word_name])!r} kept; "
                "curveview shows numeric channels only"
            )
    before = _extrapolation(raw.words.get("lefttype"), "lefttype", full, warnings, where)
    after = _extrapolation(raw.words.get("righttype"), "righttype", full, warnings, where)
    try:
        channel = HoudiniChannel(
            tuple(keys),
            fps=fps,
            before=before,
            after=after,
            name=full,
            default=float(numbers[raw.default]) if raw.default >= 0 else 0.0,
            metadata=channel_md,
        )
    except ValueError as error:  # pragma: no cover - every value is checked above
        raise source.error(parser.pos[raw.tok], f"channel {raw.name!r}: {error}") from error
    warnings.extend(expression_warnings(channel, where))
    if bezier_without_accel:
        warnings.append(
            f"channel {full!r} ({where}): {bezier_without_accel} bezier() segment(s) store no accel; "
            "read as Houdini's default accel (L/3)*sqrt(1+S^2) (reconstructed: Houdini's own default "
            "for a missing accel is undocumented)"
        )
    return channel


def read(path: Path, fps: float | None = None) -> Document:
    """Read a bare ``.chn`` file.

    Parameters
    ----------
    path
        The file.  Channel names are ``<file stem>/<channel>``.
    fps
        Frame rate for turning the file's seconds into frames.  A bare ``.chn``
        stores none: when not given, 24 is used and the document says so in a warning.

    Raises
    ------
    FormatError
        For a malformed file, naming the line and what was expected.
    """
    path = Path(path)
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise FormatError(
            path,
            f"not UTF-8 text: byte {data[error.start]:#04x}; expected a chn text block",
            offset=error.start,
        ) from None
    warnings: list[str] = []
    if fps is None:
        rate = DEFAULT_FPS
        warnings.append(
            f"{path.name}: a .chn file stores no frame rate; frames are computed at {rate:g} fps"
        )
    else:
        rate = check_fps(fps)
    channels, more = parse_chn_text(text, path=path, node=path.stem, fps=rate)
    warnings.extend(more)
    return Document(curves=list(channels), fps=rate, source=path, format="chn", warnings=warnings)


# ---------------------------------------------------------------------------
# writing


def format_number(x: float) -> str:
    """Shortest text that reads back as exactly ``x`` (``1`` rather than ``1.0``)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _computed_options(key: HoudiniKey) -> list[str]:
    # Untie the value and slope where they differ at the key.  Houdini's own files
    # show differing in/out accels without any option (sidefxlabs_splatter_sphere2).
    letters = []
    if key.in_value is not None and key.in_value != key.value:
        letters += ["iv", "ov"]
    if key.in_slope != key.out_slope:
        letters += ["is", "os"]
    return ["untie", *letters] if letters else []


def _extrapolation_word(channel: HoudiniChannel, side: str, mode: str) -> str:
    original = channel.metadata.get(side)
    if isinstance(original, str) and (extrapolation_mode(original) or "hold") == mode:
        return original
    return _EXTRAPOLATION_NAMES[mode]


def _extra_fields(extra: Any) -> list[str]:
    out = []
    if isinstance(extra, list):
        for item in extra:
            if isinstance(item, list | tuple) and len(item) == 2:
                name, tokens = item
                out.append(f"{name} = {' '.join(str(t) for t in tokens)}")
    return out


def _channel_token(channel: HoudiniChannel, index: int) -> str:
    original = channel.metadata.get("chn_name")
    base = channel.name.rsplit("/", 1)[-1] if channel.name else ""
    if isinstance(original, str) and original == base:
        return original
    token = _SAFE_CHANNEL.sub("_", base)
    return token or f"channel{index}"


def format_channel(channel: HoudiniChannel, token: str) -> str:
    """One ``channel NAME { ... }`` block for ``channel``.

    Times are written in seconds, each key's function as the expression of the
    segment it starts, and accels as the resolved numbers
    (:attr:`HoudiniChannel.accels`), so Houdini gets exact handles whatever its
    default for a missing accel.
    """
    md = channel.metadata
    lines = [f"    channel {token} {{"]
    lines.append(f"      lefttype = {_extrapolation_word(channel, 'lefttype', channel.before)}")
    lines.append(f"      righttype = {_extrapolation_word(channel, 'righttype', channel.after)}")
    if channel.default != 0.0:
        lines.append(f"      default = {format_number(channel.default)}")
    for word_name in ("defaultString", "defaultstring"):
        if isinstance(md.get(word_name), str):
            lines.append(f"      {word_name} = {md[word_name]}")
    flags = md.get("flags")
    lines.append(f"      flags = {flags if isinstance(flags, str) and flags else '0'}")
    lines.extend(f"      {text}" for text in _extra_fields(md.get("chn_extra")))
    keys = channel.keys
    n = len(keys)
    if n:
        seconds = channel.seconds
        if seconds[0] != 0.0:
            lines.append(f"      start = {format_number(seconds[0])}")
        in_acc, out_acc = channel.accels
        open_end = bool(md.get("chn_open_end")) and n >= 2
        running = float(seconds[0])
        count = n - 1 if open_end else n
        for i in range(count):
            key = keys[i]
            j = (i + 1) % n
            nxt = keys[j]
            if i < n - 1:
                length = float(seconds[i + 1]) - running
                running += length
            else:
                length = 0.0
            parts = []
            options = key.metadata.get("chn_options")
            words = list(options) if isinstance(options, list | tuple) else _computed_options(key)
            if words:
                parts.append(f"options = {{ {' '.join(words)} }}")
            parts.append(f"length = {format_number(length)}")
            va, vb = key.value, nxt.entering_value
            if va != 0.0 or vb != 0.0:
                parts.append(f"value = {format_number(va)} {format_number(vb)}")
            sa, sb = key.out_slope, nxt.in_slope
            if sa != 0.0 or sb != 0.0:
                parts.append(f"slope = {format_number(sa)} {format_number(sb)}")
            parts.append(f"accel = {format_number(out_acc[i])} {format_number(in_acc[j])}")
            parts.append(f"expr = {quote_expression(key.function)}")
            language = key.metadata.get("language")
            if isinstance(language, str) and language:
                parts.append(f"language = {language}")
            parts.extend(_extra_fields(key.metadata.get("chn_extra")))
            lines.append(f"      segment {{ {' '.join(parts)} }}")
    lines.append("    }")
    return "\n".join(lines)


def as_houdini_channels(curves: Iterable[Any]) -> list[HoudiniChannel]:
    """Houdini channels for a document's curves: Maya curves go through :func:`curveview.bridge.to_houdini`."""
    from curveview.bridge import to_houdini
    from curveview.maya import MayaCurve

    out = []
    for curve in curves:
        if isinstance(curve, HoudiniChannel):
            out.append(curve)
        elif isinstance(curve, MayaCurve):
            out.append(to_houdini(curve))
        else:
            raise TypeError(f"cannot write {type(curve).__name__} as a Houdini channel")
    return out


def format_chn(channels: Sequence[HoudiniChannel], path: str | Path = "<chn>") -> str:
    """The text of a chn block holding ``channels`` (all of one node).

    Raises
    ------
    FormatError
        If the channels belong to different nodes, or two would get the same name.
    """
    nodes = {c.name.rsplit("/", 1)[0] for c in channels if "/" in c.name}
    if len(nodes) > 1:
        raise FormatError(
            path,
            f"a .chn block holds the channels of one node, but these come from {len(nodes)} nodes "
            f"({', '.join(sorted(nodes)[:4])}); write hscript (.cmd) instead, which names each node",
        )
    tokens: dict[str, str] = {}
    blocks = []
    for index, channel in enumerate(channels):
        token = _channel_token(channel, index)
        if token in tokens:
            raise FormatError(
                path,
                f"channels {tokens[token]!r} and {channel.name!r} would both be written as {token!r}",
            )
        tokens[token] = channel.name
        blocks.append(format_channel(channel, token))
    return "{\n" + "".join(block + "\n" for block in blocks) + "  }\n"


def write(document: Document, path: Path) -> None:
    """Write a document's curves as a ``.chn`` block.

    Maya curves are converted with :func:`curveview.bridge.to_houdini`.
    Reading the file back (at the same fps) gives the same keys, to float
    precision; default accels come back as the numbers they stand for.

    Raises
    ------
    FormatError
        If the curves cannot be one node's channel block.
    """
    text = format_chn(as_houdini_channels(document.curves), path)
    Path(path).write_text(text, encoding="utf-8")


__all__ = [
    "DEFAULT_FPS",
    "KNOWN_OPTIONS",
    "TextSource",
    "expression_warnings",
    "extrapolation_mode",
    "format_channel",
    "format_chn",
    "format_number",
    "frames_from_seconds",
    "parse_chn_text",
    "quote_expression",
    "read",
    "unescape",
    "write",
]
