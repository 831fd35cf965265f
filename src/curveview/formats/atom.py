"""Maya ATOM ``.atom``: read the animation curves.

The file (FORMATS.md, "Maya .atom"; Autodesk's "ATOM format description")::

    atomVersion 1.0; mayaVersion 2016; mayaSceneFile scene.ma;
    timeUnit film; linearUnit cm; angularUnit deg; startTime 1; endTime 20;
    dagNode {
      pCube1 1 1;
      anim translate.translateX translateX 0;
      animData { input time; output linear; weighted 0; ... keys { 1 0 auto auto 1 1 0; } }
      static rotate.rx rotateX 0;
      { 0 }
    }

``dagNode { name depth children; ... }`` and ``node { name ...; ... }`` blocks
group the curves of one node.  ``anim fullAttr leafAttr attrIndex;`` followed by
``animData { }`` is a curve, read with the ``.anim`` key syntax
(:func:`curveview.formats.anim.parse_anim_data`).  ``static`` channels (values
without animation) are skipped with a note, and other blocks (``animLayers``,
``animLayer``, ``options``...) are skipped with a warning.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from curveview.document import Document, FormatError
from curveview.formats._progress import Progress, ReadProgress
from curveview.formats.anim import (
    PROGRESS_BLOCKS,
    PROGRESS_STRUCTURE,
    Block,
    CurveData,
    Statement,
    build_curves,
    parse_anim_data,
    parse_structure,
    read_units,
)
from curveview.formats.maya_ascii import Source, paused_gc, read_source

_HEADER_WORDS = frozenset(
    {
        "atomVersion",
        "mayaVersion",
        "mayaSceneFile",
        "timeUnit",
        "linearUnit",
        "angularUnit",
        "startTime",
        "endTime",
        "startUnitless",
        "endUnitless",
        "offlineFile",
    }
)
_NODE_BLOCKS = ("dagNode", "node")


def read(path: Path, progress: Progress | None = None) -> Document:
    """Read the animation curves of a Maya ``.atom`` file.

    Parameters
    ----------
    path
        The file.
    progress
        Called now and then with the fraction read (:func:`curveview.formats.load`).

    Returns
    -------
    Document
        One MayaCurve per ``anim`` entry with ``animData``, named ``node.leafAttr``.

    Raises
    ------
    FormatError
        For an empty, binary, truncated or malformed file, with its line.
    """
    path = Path(path)
    src = Source(path, read_source(path, "a Maya .atom file"))
    reading = ReadProgress(progress)
    with paused_gc():
        reading.report(0.0)
        items = parse_structure(src)
        nodes = reading.stage(len(src.data), PROGRESS_STRUCTURE, PROGRESS_BLOCKS)
        nodes.at(0)
        warnings: list[str] = []
        header: dict[str, tuple[list[str], int]] = {}
        skipped_blocks: dict[str, int] = {}
        curves: list[CurveData] = []
        statics: list[str] = []
        units_read: tuple[float, dict[str, str]] | None = None
        for item in items:
            if isinstance(item, Statement):
                if not item.words:
                    continue
                word = item.words[0]
                if units_read is not None:
                    warnings.append(
                        f"line {src.line(item.pos)}: statement {word!r} after the header is skipped"
                    )
                    continue
                header[word] = (item.words[1:], item.pos)
                if word not in _HEADER_WORDS:
                    warnings.append(
                        f"line {src.line(item.pos)}: header statement {word!r} is not interpreted"
                    )
                continue
            if units_read is None:
                if "atomVersion" not in header:
                    raise src.error(
                        items[0].pos, "not a Maya .atom file: expected 'atomVersion' in the header"
                    )
                units_read = read_units(src, header, warnings)
            kind = item.header[0] if item.header else ""
            if kind in _NODE_BLOCKS and len(item.header) == 1:
                _read_node(src, item, units_read[1], curves, statics, warnings)
                nodes.at(item.pos)
            else:
                skipped_blocks[kind or "{ }"] = skipped_blocks.get(kind or "{ }", 0) + 1
        if units_read is None:
            if "atomVersion" not in header:
                raise src.error(
                    items[0].pos if items else 0,
                    "not a Maya .atom file: expected 'atomVersion' in the header",
                )
            units_read = read_units(src, header, warnings)
        fps, units = units_read
        for kind, count in skipped_blocks.items():
            warnings.append(
                f"{count} '{kind}' block(s) skipped: curveview reads dagNode and node blocks only"
            )
        if statics:
            shown = ", ".join(statics[:6]) + (", ..." if len(statics) > 6 else "")
            warnings.append(f"{len(statics)} static (unanimated) channel(s) skipped: {shown}")
        nodes.done()
        try:
            maya_curves = build_curves(curves, fps)
        except ValueError as error:  # pragma: no cover - parse_anim_data checks keys first
            raise FormatError(path, str(error)) from error
        reading.report(1.0)
    return Document(
        curves=list(maya_curves),
        fps=fps,
        source=path,
        format="atom",
        units=units,
        warnings=warnings,
    )


def _read_node(
    src: Source,
    block: Block,
    units: dict[str, str],
    curves: list[CurveData],
    statics: list[str],
    warnings: list[str],
) -> None:
    """The curves of one ``dagNode``/``node`` block."""
    kind = block.header[0]
    children = block.children
    if not children or not isinstance(children[0], Statement) or not children[0].words:
        raise src.error(
            block.pos, f"{kind} block: expected the node's name first ('name depth children;')"
        )
    identity = children[0].words
    node = identity[0]
    node_info: dict[str, Any] = {"node": node, "block": kind}
    if kind == "dagNode" and len(identity) == 3:
        node_info["depth"], node_info["children"] = identity[1], identity[2]
    pending: Statement | None = None
    pending_static: Statement | None = None
    for child in children[1:]:
        if isinstance(child, Block):
            if child.header == ["animData"]:
                if pending is None:
                    raise src.error(
                        child.pos, f"{kind} {node!r}: animData without an 'anim' line before it"
                    )
                name, metadata = _anim_entry(src, pending, node, node_info)
                curves.append(parse_anim_data(src, child, name, units, warnings, metadata))
                pending = None
            elif not child.header and pending_static is not None:
                value = " ".join(
                    w for s in child.children if isinstance(s, Statement) for w in s.words
                )
                words = pending_static.words
                leaf = words[2] if len(words) > 2 else words[1] if len(words) > 1 else "?"
                statics.append(f"{node}.{leaf}={value}")
                pending_static = None
            else:
                header = " ".join(child.header) or "{ }"
                warnings.append(
                    f"line {src.line(child.pos)}: block '{header}' in {kind} {node!r} is skipped"
                )
            continue
        if not child.words:
            continue
        word = child.words[0]
        if pending is not None:
            warnings.append(
                f"line {src.line(pending.pos)}: 'anim' without animData in {kind} {node!r}; skipped"
            )
            pending = None
        if word == "anim":
            pending = child
        elif word == "static":
            pending_static = child
        else:
            warnings.append(
                f"line {src.line(child.pos)}: statement {word!r} in {kind} {node!r} is not interpreted"
            )
    if pending is not None:
        warnings.append(
            f"line {src.line(pending.pos)}: 'anim' without animData in {kind} {node!r}; skipped"
        )


def _anim_entry(
    src: Source, statement: Statement, node: str, node_info: dict[str, Any]
) -> tuple[str, dict[str, Any]]:
    """Name and metadata from ``anim fullAttr leafAttr attrIndex;``."""
    words = statement.words[1:]
    if len(words) != 3:
        raise src.error(
            statement.pos,
            f"'anim' entry has {len(words)} fields; expected fullAttr leafAttr attrIndex",
        )
    full, leaf, index = words
    metadata = {
        "anim": {"full_attr": full, "leaf_attr": leaf, "node": node, "attr_index": index},
        "atom": node_info,
    }
    return f"{node}.{leaf}", metadata


__all__ = ["read"]
