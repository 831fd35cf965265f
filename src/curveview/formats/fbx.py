"""FBX (ASCII and binary) animation curves, read through the ``ufbx`` package.

What is read
------------
Every animation curve of every animation stack and layer, as a weighted
:class:`~curveview.maya.MayaCurve` at the scene's frame rate
(``scene.settings.frames_per_second``).  A key at ``t`` seconds sits at frame
``t * fps``.

Curve names
-----------
``NODE.PROPERTY.CHANNEL``, e.g. ``pCube1.Lcl Translation.X``: the animated
element's name, the FBX property, and the channel of the property's curve node
(``d|X`` -> ``X``).  A property with a single channel (``d|Visibility``) is
named ``NODE.PROPERTY``.  Curves of the first stack's first layer carry no
prefix; curves of any other stack or layer are prefixed ``STACK/LAYER:``.  A
name that would repeat gets `` #2``, `` #3``...  Each curve's ``metadata["fbx"]``
holds the stack, layer, element, property and channel separately.

Tangents
--------
ufbx gives each key its ``interpolation`` (of the span that follows it) and
its ``left``/``right`` handles ``(dx, dy)`` in seconds and value units; Maya's
internal tangent vector is ``(3 dx, 3 dy)`` (SEMANTICS §1), so

* angle ``= atan2(dy, fps * dx)`` in degrees, weight ``= hypot(fps * dx, dy)``;
* ``CUBIC`` spans get ``fixed`` tangents with those explicit numbers (FBX
  stores weights, so every curve is weighted).  Tangents Maya computes
  (auto, spline, clamped) arrive as numbers ufbx computed from the key flags;
  the Maya tangent type names themselves are not in FBX.  ``clamped`` keys
  use ufbx's ``key_clamp_threshold`` of 0.05, the threshold SEMANTICS §3
  gives (reconstructed);
* ``LINEAR`` spans get ``linear`` on both sides (computed by the model);
* ``CONSTANT_PREV`` is Maya's ``step`` and ``CONSTANT_NEXT`` its
  ``stepnext`` (out type of the key before the span);
* FBX stores no in-tangent for the first key and no out-tangent for the last:
  ufbx reports ``(0, 0)`` there, and curveview copies the other side of the
  key (Maya's tangents are locked by default) and says so in the metadata.

Extrapolation: constant, repeat, mirror, slope and repeat-relative become
Maya's constant, cycle, oscillate, linear and cycle_relative.  A finite FBX
repeat count is kept in the metadata and reported as a warning (Maya repeats
forever).

ufbx's Python binding and memory
--------------------------------
The binding (ufbx 0.0.5) hands out its cached element wrappers without the
reference its cache needs, so dropping a wrapper, or letting the garbage
collector visit one after the scene is freed, crashes the interpreter.
This module therefore (1) checks once per scene whether the binding has that
flaw and, if so, gives each element wrapper it receives the missing reference;
(2) copies every number into plain Python and numpy data while the scene is
alive; (3) frees the scene and drops every ufbx object before it returns; and
(4) keeps the garbage collector paused for that whole window, so that it never
sees a half-torn-down scene.  No ufbx object outlives :func:`read`.
"""

from __future__ import annotations

import ctypes
import gc
import math
import re
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from curveview.document import Document, FormatError
from curveview.maya import MayaCurve, MayaKey
from curveview.units import maya_unit_from_fps

FloatArray = NDArray[np.float64]

#: ufbx interpolation codes (``ufbx.Interpolation``).
_CONSTANT_PREV, _CONSTANT_NEXT, _LINEAR, _CUBIC = 0, 1, 2, 3
_INTERPOLATION_NAMES = {0: "constant_prev", 1: "constant_next", 2: "linear", 3: "cubic"}
#: ufbx extrapolation modes (``ufbx.ExtrapolationMode``) -> Maya infinity modes.
_EXTRAPOLATION = {0: "constant", 1: "cycle", 2: "oscillate", 3: "linear", 4: "cycle_relative"}
_EXTRAPOLATION_NAMES = {0: "constant", 1: "repeat", 2: "mirror", 3: "slope", 4: "repeat_relative"}
#: Maya's clamped-tangent threshold (SEMANTICS §3, reconstructed), passed to ufbx.
KEY_CLAMP_THRESHOLD = 0.05
#: How far (as a fraction of the span) a handle may be from one third and still be Maya's default:
#: FBX writes weights in 1/10000ths, so the default 1/3 arrives as 0.3333.
_DEFAULT_WEIGHT_TOLERANCE = 5e-5

_BINARY_MAGIC = b"Kaydara FBX Binary  \x00"
_STRINGS_AND_COMMENTS = re.compile(r'"[^"\n]*"|;[^\n]*')

_incref = ctypes.pythonapi.Py_IncRef
_incref.argtypes = [ctypes.py_object]
_incref.restype = None


# -- plain data copied out of ufbx ------------------------------------------------


@dataclass
class _RawCurve:
    """One ufbx animation curve, copied into plain data."""

    stack: str
    layer: str
    element: str
    element_type: str
    prop: str
    channel: str
    single_channel: bool
    keys: FloatArray  # (n, 7): time_seconds, value, interpolation, left dx, left dy, right dx, right dy
    pre_mode: int
    pre_repeat: int
    post_mode: int
    post_repeat: int


@dataclass
class _RawLayer:
    stack: str
    name: str
    weight: float
    blended: bool
    additive: bool


@dataclass
class _RawScene:
    fps: float
    time_mode: str
    unit_meters: float
    version: int
    creator: str
    exporter: str
    curves: list[_RawCurve] = field(default_factory=list)
    layers: list[_RawLayer] = field(default_factory=list)
    stacks: list[str] = field(default_factory=list)


# -- reading ----------------------------------------------------------------------


def read(path: Path) -> Document:
    """Read the animation curves of an FBX file.

    Parameters
    ----------
    path
        An ASCII or binary ``.fbx`` file.

    Returns
    -------
    Document
        One weighted :class:`MayaCurve` per FBX animation curve, at the
        scene's frame rate, named as the module docstring describes.

    Raises
    ------
    FormatError
        If ufbx cannot read the file (with ufbx's message and, for binary
        files, the byte offset of the first broken record when one can be
        found), or if a curve holds numbers Maya cannot represent.
    """
    path = Path(path)
    raw = _read_raw(path)
    _check_ascii_complete(path)
    return _document(path, raw)


def _check_ascii_complete(path: Path) -> None:
    """ufbx accepts some truncated ASCII files: reject those whose blocks are not all closed."""
    data = path.read_bytes()
    if data.startswith(_BINARY_MAGIC):
        return
    text = data.decode("utf-8", errors="replace")
    bare = _STRINGS_AND_COMMENTS.sub("", text)
    opened, closed = bare.count("{"), bare.count("}")
    if opened == 0:
        raise FormatError(
            path,
            "the file has no FBX blocks ('Name: ... {'); expected an ASCII FBX document (truncated?)",
            line=1,
        )
    if opened != closed:
        line, what = _ascii_problem(data)
        raise FormatError(
            path, what or f"{opened} '{{' but {closed} '}}'; expected every block closed", line=line
        )


def _read_raw(path: Path) -> _RawScene:
    """Load with ufbx and copy everything out, with the garbage collector paused."""
    collector_was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _load_and_copy(path)
    finally:
        if collector_was_enabled:
            gc.enable()


def _load_and_copy(path: Path) -> _RawScene:
    import ufbx  # imported here so that other formats do not need the package

    try:
        scene = ufbx.load_file(
            str(path),
            ignore_geometry=True,
            ignore_embedded=True,
            load_external_files=False,
            key_clamp_threshold=KEY_CLAMP_THRESHOLD,
            file_format=ufbx.FileFormat.FBX,
        )
    except ufbx.UfbxError as error:
        message = f"{type(error).__name__}: {error}"
    except (OSError, ValueError, RuntimeError) as error:
        message = f"{type(error).__name__}: {error}"
    else:
        message = ""
    if message:
        # No ufbx object exists here: the load failed.
        raise _load_error(path, message)

    holder = _Holder()
    holder.keep(scene)
    failure: tuple[str, type[BaseException] | None] | None = None
    raw: _RawScene | None = None
    try:
        holder.borrowing = _binding_borrows(scene, holder)
        raw = _copy_scene(scene, holder)
    except FormatError as error:
        failure = (error.message, None)
    except Exception as error:  # any failure inside ufbx's object graph
        failure = (f"cannot read the scene through ufbx: {type(error).__name__}: {error}", None)
    except BaseException as error:  # KeyboardInterrupt, SystemExit: re-raised after cleanup
        failure = (str(error), type(error))
    finally:
        scene.free()
        del scene
        holder.release()
    # Raised only now, outside every except block, so that no traceback keeps a
    # frame (and its ufbx locals) alive past the scene.
    if failure is not None:
        message, base = failure
        if base is not None:
            raise base(message)
        raise FormatError(path, message)
    assert raw is not None
    return raw


class _Holder:
    """Keeps every ufbx object alive until the scene is freed, then drops them all."""

    def __init__(self) -> None:
        self.objects: list[Any] = []
        self.borrowing = True

    def keep(self, obj: Any) -> Any:
        """Hold a non-element object (a list, a struct wrapper)."""
        self.objects.append(obj)
        return obj

    def element(self, obj: Any) -> Any:
        """Hold an element wrapper just returned by ufbx, adding the reference its cache lacks."""
        if obj is not None:
            if self.borrowing:
                _incref(obj)
            self.objects.append(obj)
        return obj

    def release(self) -> None:
        self.objects.clear()


def _binding_borrows(scene: Any, holder: _Holder) -> bool:
    """Whether this ufbx binding returns cached element wrappers without a new reference.

    The root node is fetched twice, through two different accessors; a correct
    binding adds one reference for the second fetch, the flawed one none.
    """
    import sys

    root = scene.root_node
    nodes = holder.keep(scene.nodes)
    if root is None or len(nodes) == 0:
        holder.element(root)
        return True
    before = sys.getrefcount(root)
    again = nodes[0]
    after = sys.getrefcount(root)
    borrowing = again is root and after == before
    holder.borrowing = borrowing
    holder.element(root)
    holder.element(again)
    return borrowing


def _copy_scene(scene: Any, holder: _Holder) -> _RawScene:
    settings = holder.keep(scene.settings)
    metadata = holder.keep(scene.metadata)
    raw = _RawScene(
        fps=float(settings.frames_per_second),
        time_mode=str(getattr(settings.time_mode, "name", settings.time_mode)),
        unit_meters=float(settings.unit_meters),
        version=int(metadata.version),
        creator=str(metadata.creator),
        exporter=f"{getattr(metadata.exporter, 'name', metadata.exporter)} {metadata.exporter_version}",
    )
    seen_values: set[int] = set()
    for stack_name, layer, anim_prop in _anim_props(scene, holder, raw):
        element = holder.element(anim_prop.element)
        value = holder.element(anim_prop.anim_value)
        prop_name = str(anim_prop.prop_name)
        if value is None or element is None:
            continue
        value_id = int(value.element_id)
        if value_id in seen_values:  # one curve node driving two properties: read it once
            continue
        seen_values.add(value_id)
        curves = holder.keep(value.curves)
        for curve in curves:
            holder.element(curve)
        props = holder.keep(holder.keep(value.props).props)
        channels = []
        for i in range(len(props)):
            name = str(holder.keep(props[i]).name)
            if name.startswith("d|"):
                channels.append(name[2:])
        for index, curve in enumerate(curves):
            if curve is None:
                continue
            channel = channels[index] if index < len(channels) else "XYZ"[index]
            raw.curves.append(
                _copy_curve(
                    curve,
                    holder,
                    stack_name,
                    layer,
                    element,
                    prop_name,
                    channel,
                    len(channels) == 1,
                )
            )
    return raw


def _anim_props(scene: Any, holder: _Holder, raw: _RawScene) -> Iterator[tuple[str, str, Any]]:
    stacks = holder.keep(scene.anim_stacks)
    seen_layers: set[int] = set()
    for i in range(len(stacks)):
        stack = holder.element(stacks[i])
        stack_name = str(stack.name)
        raw.stacks.append(stack_name)
        layers = holder.keep(stack.layers)
        for j in range(len(layers)):
            layer = holder.element(layers[j])
            layer_id = int(layer.element_id)
            layer_name = str(layer.name)
            raw.layers.append(
                _RawLayer(
                    stack_name,
                    layer_name,
                    float(layer.weight),
                    bool(layer.blended),
                    bool(layer.additive),
                )
            )
            if layer_id in seen_layers:  # a layer shared by two stacks: its props once
                continue
            seen_layers.add(layer_id)
            props = holder.keep(layer.anim_props)
            for k in range(len(props)):
                yield stack_name, layer_name, holder.keep(props[k])


def _copy_curve(
    curve: Any,
    holder: _Holder,
    stack: str,
    layer: str,
    element: Any,
    prop: str,
    channel: str,
    single_channel: bool,
) -> _RawCurve:
    keyframes = holder.keep(curve.keyframes)
    rows = [(k[0], k[1], int(k[2]), k[3][0], k[3][1], k[4][0], k[4][1]) for k in keyframes]
    keys = np.array(rows, dtype=np.float64).reshape(-1, 7)
    pre = holder.keep(curve.pre_extrapolation)
    post = holder.keep(curve.post_extrapolation)
    return _RawCurve(
        stack=stack,
        layer=layer,
        element=str(element.name),
        element_type=type(element).__name__,
        prop=prop,
        channel=channel,
        single_channel=single_channel,
        keys=keys,
        pre_mode=int(pre.mode),
        pre_repeat=int(pre.repeat_count),
        post_mode=int(post.mode),
        post_repeat=int(post.repeat_count),
    )


# -- building curveview's model ---------------------------------------------------


def _document(path: Path, raw: _RawScene) -> Document:
    fps = raw.fps
    if not (math.isfinite(fps) and fps > 0.0):
        raise FormatError(
            path,
            f"the scene's frame rate is {fps!r}; expected a finite rate > 0 (time mode {raw.time_mode})",
        )
    warnings: list[str] = []
    first = (raw.layers[0].stack, raw.layers[0].name) if raw.layers else ("", "")
    combos = {(layer.stack, layer.name) for layer in raw.layers}
    if len(combos) > 1:
        warnings.append(
            f"{len(raw.stacks)} animation stack(s) and {len(raw.layers)} layer(s): each layer's curves are listed "
            f"separately (prefixed STACK/LAYER:), not blended"
        )
    for layer in raw.layers[1:]:
        if layer.weight != 1.0 or layer.additive:
            warnings.append(
                f"layer {layer.stack}/{layer.name} has weight {layer.weight:g}"
                f"{' and is additive' if layer.additive else ''}; curves are shown unweighted"
            )
    curves: list[MayaCurve] = []
    used: dict[str, int] = {}
    for rc in raw.curves:
        base = (
            f"{rc.element}.{rc.prop}"
            if rc.single_channel
            else f"{rc.element}.{rc.prop}.{rc.channel}"
        )
        if (rc.stack, rc.layer) != first:
            base = f"{rc.stack}/{rc.layer}:{base}"
        count = used.get(base, 0) + 1
        used[base] = count
        name = base if count == 1 else f"{base} #{count}"
        curve, notes = _maya_curve(path, rc, fps, name)
        curves.append(curve)
        warnings.extend(notes)
    if not curves:
        warnings.append("the file has no animation curves")
    units = {
        "time": maya_unit_from_fps(fps),
        "linear": _linear_unit(raw.unit_meters),
        "angular": "deg",
    }
    return Document(
        curves=list(curves), fps=fps, source=path, format="fbx", units=units, warnings=warnings
    )


def _linear_unit(unit_meters: float) -> str:
    names = {0.001: "mm", 0.01: "cm", 1.0: "m", 1000.0: "km", 0.0254: "in", 0.3048: "ft"}
    for meters, name in names.items():
        if math.isclose(unit_meters, meters, rel_tol=1e-9):
            return name
    return f"{unit_meters:g} m"


def _maya_curve(path: Path, rc: _RawCurve, fps: float, name: str) -> tuple[MayaCurve, list[str]]:
    keys = rc.keys
    n = len(keys)
    where = f"curve {name!r}"
    if not np.all(np.isfinite(keys)):
        row, col = np.argwhere(~np.isfinite(keys))[0]
        what = ("time", "value", "interpolation", "left dx", "left dy", "right dx", "right dy")[col]
        raise FormatError(
            path,
            f"{where}: key {row} has a non-finite {what} ({keys[row, col]!r}); expected a finite number",
        )
    seconds, values = keys[:, 0], keys[:, 1]
    interpolation = keys[:, 2].astype(np.int64)
    left_dx, left_dy, right_dx, right_dy = keys[:, 3], keys[:, 4], keys[:, 5], keys[:, 6]
    frames = seconds * fps
    rounded = np.round(frames)
    frames = np.where(
        np.abs(frames - rounded) <= 1e-9 * np.maximum(1.0, np.abs(rounded)), rounded, frames
    )
    if n > 1:
        steps = np.diff(frames)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0)) + 1
            raise FormatError(
                path,
                f"{where}: key {i} at {seconds[i]!r} s does not come after key {i - 1} at {seconds[i - 1]!r} s; "
                "expected strictly increasing key times",
            )
    for side, dx in (("left", left_dx), ("right", right_dx)):
        if np.any(dx < 0.0):
            i = int(np.argmax(dx < 0.0))
            raise FormatError(
                path,
                f"{where}: key {i} has a {side} handle pointing backwards in time (dx = {dx[i]!r} s); expected dx >= 0",
            )
    unknown = ~np.isin(interpolation, (_CONSTANT_PREV, _CONSTANT_NEXT, _LINEAR, _CUBIC))
    if np.any(unknown):
        i = int(np.argmax(unknown))
        raise FormatError(
            path, f"{where}: key {i} has interpolation code {interpolation[i]}; expected 0-3"
        )
    in_angle = np.degrees(np.arctan2(left_dy, fps * left_dx))
    in_weight = np.hypot(fps * left_dx, left_dy)
    out_angle = np.degrees(np.arctan2(right_dy, fps * right_dx))
    out_weight = np.hypot(fps * right_dx, right_dy)
    if not (np.all(np.isfinite(in_weight)) and np.all(np.isfinite(out_weight))):
        raise FormatError(path, f"{where}: a tangent handle is too long to represent (overflow)")

    # FBX keeps weights as 1/10000ths: Maya's default one-third handle is written 0.3333.
    # A handle within that rounding of one third of its span is the default handle.
    in_default = np.zeros(n, dtype=bool)
    out_default = np.zeros(n, dtype=bool)
    if n > 1:
        span = np.diff(seconds)
        in_default[1:] = np.abs(left_dx[1:] / span - 1.0 / 3.0) <= _DEFAULT_WEIGHT_TOLERANCE
        out_default[:-1] = np.abs(right_dx[:-1] / span - 1.0 / 3.0) <= _DEFAULT_WEIGHT_TOLERANCE

    out_types = [_out_type(int(code)) for code in interpolation]
    in_types = ["fixed"] + [_in_type(int(code)) for code in interpolation[:-1]]
    notes: list[str] = []
    copied: list[str] = []
    # FBX stores no in-tangent for the first key and no out-tangent for the last.
    if n and left_dx[0] == 0.0 and left_dy[0] == 0.0:
        in_types[0] = out_types[0] if out_types[0] in ("fixed", "linear") else "flat"
        in_angle[0], in_weight[0], in_default[0] = out_angle[0], out_weight[0], out_default[0]
        copied.append("first key's in-tangent copied from its out-tangent")
    if n and right_dx[-1] == 0.0 and right_dy[-1] == 0.0 and out_types[-1] == "fixed":
        out_types[-1] = in_types[-1] if in_types[-1] in ("fixed", "linear") else "flat"
        out_angle[-1], out_weight[-1], out_default[-1] = in_angle[-1], in_weight[-1], in_default[-1]
        copied.append("last key's out-tangent copied from its in-tangent")
    if n and in_types[0] == "fixed" and in_weight[0] == 0.0:
        in_types[0] = "flat"
    if n and out_types[-1] == "fixed" and out_weight[-1] == 0.0:
        out_types[-1] = "flat"

    maya_keys = []
    try:
        for i in range(n):
            in_fixed = in_types[i] == "fixed"
            out_fixed = out_types[i] == "fixed"
            maya_keys.append(
                MayaKey(
                    frame=float(frames[i]),
                    value=float(values[i]),
                    in_type=in_types[i],
                    out_type=out_types[i],
                    in_angle=float(in_angle[i]) if in_fixed else None,
                    in_weight=float(in_weight[i]) if in_fixed and not in_default[i] else None,
                    out_angle=float(out_angle[i]) if out_fixed else None,
                    out_weight=float(out_weight[i]) if out_fixed and not out_default[i] else None,
                )
            )
    except ValueError as error:
        raise FormatError(path, f"{where}: key {len(maya_keys)}: {error}") from None
    pre = _EXTRAPOLATION.get(rc.pre_mode)
    post = _EXTRAPOLATION.get(rc.post_mode)
    for label, mode, repeat in (
        ("pre", rc.pre_mode, rc.pre_repeat),
        ("post", rc.post_mode, rc.post_repeat),
    ):
        if mode not in _EXTRAPOLATION:
            notes.append(
                f"{where}: unknown FBX {label}-extrapolation mode {mode}; kept in metadata, shown as constant"
            )
        elif mode in (1, 2, 4) and repeat >= 0:
            notes.append(
                f"{where}: FBX {label}-extrapolation repeats {repeat} time(s); Maya (and curveview) repeat forever"
            )
    metadata = {
        "fbx": {
            "stack": rc.stack,
            "layer": rc.layer,
            "element": rc.element,
            "element_type": rc.element_type,
            "property": rc.prop,
            "channel": rc.channel,
            "interpolation": [_INTERPOLATION_NAMES[int(c)] for c in interpolation],
            "pre_extrapolation": _EXTRAPOLATION_NAMES.get(rc.pre_mode, str(rc.pre_mode)),
            "post_extrapolation": _EXTRAPOLATION_NAMES.get(rc.post_mode, str(rc.post_mode)),
            "pre_repeat_count": rc.pre_repeat,
            "post_repeat_count": rc.post_repeat,
        },
        "tangents": "fixed numbers from ufbx (FBX keeps no Maya tangent type names)",
        "notes": copied,
    }
    curve = MayaCurve(
        keys=tuple(maya_keys),
        fps=fps,
        weighted=True,
        pre_infinity=pre or "constant",
        post_infinity=post or "constant",
        name=name,
        metadata=metadata,
    )
    return curve, notes


def _out_type(code: int) -> str:
    return {_CONSTANT_PREV: "step", _CONSTANT_NEXT: "stepnext", _LINEAR: "linear"}.get(
        code, "fixed"
    )


def _in_type(previous_code: int) -> str:
    """In type of a key, from the interpolation of the span entering it."""
    return "linear" if previous_code == _LINEAR else "fixed"


# -- locating the damage when ufbx fails --------------------------------------------


def _load_error(path: Path, message: str) -> FormatError:
    """A FormatError for a failed load, with a byte offset or line when one can be found."""
    try:
        data = path.read_bytes()
    except OSError as error:
        return FormatError(
            path, f"ufbx cannot read it ({message}); and reading the file failed: {error}"
        )
    if not data:
        return FormatError(
            path,
            f"ufbx cannot read it ({message}): the file is empty; expected an FBX file",
            offset=0,
        )
    if data.startswith(_BINARY_MAGIC):
        problem = _binary_problem(data)
        if problem is not None:
            offset, what = problem
            return FormatError(path, f"ufbx cannot read it ({message}): {what}", offset=offset)
        return FormatError(
            path, f"ufbx cannot read it ({message}); expected a binary FBX file ({len(data)} bytes)"
        )
    if data.lstrip()[:1] in (b";", b"F") or b"FBXHeaderExtension" in data[:4096]:
        line, what = _ascii_problem(data)
        if line is not None:
            return FormatError(path, f"ufbx cannot read it ({message}): {what}", line=line)
        return FormatError(
            path,
            f"ufbx cannot read it ({message}); expected an ASCII FBX file (ufbx gives no position)",
        )
    return FormatError(
        path,
        f"ufbx cannot read it ({message}); expected an FBX file: binary files start with "
        "'Kaydara FBX Binary', ASCII files with '; FBX' comments and 'FBXHeaderExtension'",
        offset=0,
    )


_PROPERTY_SIZES = {b"Y": 2, b"C": 1, b"I": 4, b"F": 4, b"D": 8, b"L": 8}
_ARRAY_SIZES = {b"f": 4, b"d": 8, b"l": 8, b"i": 4, b"b": 1}


def _binary_problem(data: bytes) -> tuple[int, str] | None:
    """The offset and description of the first structural fault of a binary FBX, or None."""
    size = len(data)
    if size < 27:
        return size, f"the file ends inside the 27-byte header ({size} bytes)"
    version = struct.unpack_from("<I", data, 23)[0]
    wide = version >= 7500
    header = 25 if wide else 13
    fmt = "<QQQB" if wide else "<IIIB"

    def walk(offset: int, end: int, depth: int) -> tuple[int, str] | None:
        while True:
            if depth > 64:
                return offset, "records nested more than 64 deep"
            if offset + header > end:
                if depth == 0 and offset < size:
                    return None  # the footer follows the top-level list
                return (
                    offset,
                    f"the file ends inside a record header (needs {header} bytes, {end - offset} left)",
                )
            record_end, count, list_len, name_len = struct.unpack_from(fmt, data, offset)
            if record_end == 0:
                return None  # the null record closing this list
            if record_end > end or record_end <= offset:
                return (
                    offset,
                    f"a record claims to end at byte {record_end}, outside its parent (ends at {end})",
                )
            cursor = offset + header + name_len
            props_end = cursor + list_len
            if props_end > record_end:
                return (
                    offset,
                    f"a record's properties ({list_len} bytes) run past its end at byte {record_end}",
                )
            for _ in range(count):
                problem = property_problem(cursor, props_end)
                if isinstance(problem, tuple):
                    return problem
                cursor = problem
            if props_end < record_end:
                problem2 = walk(props_end, record_end, depth + 1)
                if problem2 is not None:
                    return problem2
            offset = record_end

    def property_problem(cursor: int, end: int) -> int | tuple[int, str]:
        if cursor >= end:
            return cursor, "a record has fewer property bytes than its property count needs"
        code = data[cursor : cursor + 1]
        if code in _PROPERTY_SIZES:
            nxt = cursor + 1 + _PROPERTY_SIZES[code]
        elif code in _ARRAY_SIZES:
            if cursor + 13 > end:
                return cursor, "an array property's header runs past its record"
            length, encoding, stored = struct.unpack_from("<III", data, cursor + 1)
            nxt = cursor + 13 + stored
            if nxt > end:
                return cursor, f"an array property's {stored} bytes run past its record"
            if encoding == 0 and stored != length * _ARRAY_SIZES[code]:
                return (
                    cursor,
                    f"an array of {length} items stores {stored} bytes; expected {length * _ARRAY_SIZES[code]}",
                )
            if encoding == 1:
                try:
                    inflated = zlib.decompress(data[cursor + 13 : nxt])
                except zlib.error as error:
                    return cursor, f"a compressed array does not inflate: {error}"
                if len(inflated) != length * _ARRAY_SIZES[code]:
                    return (
                        cursor,
                        f"a compressed array inflates to {len(inflated)} bytes; expected {length * _ARRAY_SIZES[code]}",
                    )
            elif encoding not in (0, 1):
                return (
                    cursor,
                    f"an array property has encoding {encoding}; expected 0 (raw) or 1 (zlib)",
                )
        elif code in (b"S", b"R"):
            if cursor + 5 > end:
                return cursor, "a string property's length runs past its record"
            nxt = cursor + 5 + struct.unpack_from("<I", data, cursor + 1)[0]
        else:
            return (
                cursor,
                f"unknown property type code {code!r}; expected one of Y C I F D L f d l i b S R",
            )
        if nxt > end:
            return cursor, "a property runs past its record"
        return nxt

    return walk(27, size, 0)


def _ascii_problem(data: bytes) -> tuple[int | None, str]:
    """The line of an unclosed or unmatched brace in an ASCII FBX, if there is one."""
    text = data.decode("utf-8", errors="replace")
    depth_lines: list[int] = []
    for number, line in enumerate(text.splitlines(), start=1):
        in_string = False
        for char in line:
            if char == '"':
                in_string = not in_string
            elif in_string:
                continue
            elif char == ";":
                break
            elif char == "{":
                depth_lines.append(number)
            elif char == "}":
                if not depth_lines:
                    return number, "a '}' closes a block that was never opened"
                depth_lines.pop()
    if depth_lines:
        return depth_lines[-1], "the file ends inside the block opened on this line (truncated?)"
    return None, ""


__all__ = ["KEY_CLAMP_THRESHOLD", "read"]
