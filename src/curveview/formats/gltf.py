"""glTF 2.0 (``.gltf`` and ``.glb``) animations, read through ``pygltflib``.

What is read
------------
Every channel of every animation becomes one curve per component of its
output, named ``NODE.PATH.COMPONENT``: ``Cube.translation.x``,
``Cube.rotation.w`` (the quaternion's x, y, z, w), ``Cube.scale.z``, and
``Cube.weights.0`` ... for morph-target weights.  A node without a name is
``node3`` (its index).  Curves of the first animation carry no prefix; those of
any other animation are prefixed ``ANIMATION:`` (its name, or ``animation2``).
A name that would repeat gets `` #2``.

Interpolation
-------------
* ``LINEAR``: linear tangents on both sides (a linear Maya span).  glTF
  interpolates rotations spherically (slerp); curveview shows each quaternion
  component on its own, which differs between keys: a warning says so.
* ``STEP``: Maya's ``step``.
* ``CUBICSPLINE``: each key stores (in-tangent, value, out-tangent), the
  tangents in value per second, and the span is the Hermite cubic with those
  slopes.  Its handles sit at one third of the span, so it is a non-weighted
  Maya curve with ``angle = atan2(slope, fps)`` in degrees (SEMANTICS §1).

Frame rate
----------
glTF keeps times in seconds and has no frame rate.  Unless the caller passes
``fps``, curveview picks the first of 24, 30, 25, 60, 50, 48, 120 fps at which
every key time lands on a whole frame (within 1e-3 frame; glTF times are
32-bit floats), and 24 fps when none does; either way the document's warnings
say which rate was chosen and why.  Times within 1e-4 frame of a whole frame
are snapped to it.

Validation
----------
Every accessor, buffer view and buffer that a channel uses is checked against
the specification (component types, counts, element sizes, alignment, byte
bounds, strictly increasing times) and a failure raises
:class:`~curveview.document.FormatError` with the JSON path of the offending
object and what was expected (and, in a ``.glb``, the byte offset).
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import struct
import urllib.parse
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from curveview.document import Document, FormatError
from curveview.maya import MayaCurve, MayaKey

FloatArray = NDArray[np.float64]

#: Frame rate used when no candidate rate fits the key times.
DEFAULT_FPS = 24.0
#: Rates tried, in order, for key times that all land on whole frames.
CANDIDATE_FPS: tuple[float, ...] = (24.0, 30.0, 25.0, 60.0, 50.0, 48.0, 120.0)
_FIT_TOLERANCE_FRAMES = 1e-3
_SNAP_TOLERANCE_FRAMES = 1e-4

_COMPONENT_TYPES: dict[int, tuple[str, str]] = {
    5120: ("<i1", "BYTE"),
    5121: ("<u1", "UNSIGNED_BYTE"),
    5122: ("<i2", "SHORT"),
    5123: ("<u2", "UNSIGNED_SHORT"),
    5125: ("<u4", "UNSIGNED_INT"),
    5126: ("<f4", "FLOAT"),
}
_TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
#: Output element type and allowed component types of each animated path (glTF 2.0 §3.11).
_PATHS: dict[str, tuple[str, tuple[int, ...]]] = {
    "translation": ("VEC3", (5126,)),
    "rotation": ("VEC4", (5126, 5120, 5121, 5122, 5123)),
    "scale": ("VEC3", (5126,)),
    "weights": ("SCALAR", (5126, 5120, 5121, 5122, 5123)),
}
_INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")
_GLB_MAGIC = b"glTF"
_CHUNK_JSON = 0x4E4F534A
_CHUNK_BIN = 0x004E4942


@dataclass
class _Channel:
    """One animation channel, with its sampler's data read and checked."""

    animation: int
    animation_name: str
    channel: int
    sampler: int
    node: int
    node_name: str
    path: str
    interpolation: str
    seconds: FloatArray  # (n,)
    values: FloatArray  # (n, k) or (n, 3, k) for CUBICSPLINE: in-tangent, value, out-tangent
    input_accessor: int
    output_accessor: int


def read(path: Path, fps: float | None = None) -> Document:
    """Read the animations of a glTF 2.0 file.

    Parameters
    ----------
    path
        A ``.gltf`` (JSON, with data URIs or ``.bin`` files beside it) or
        ``.glb`` (binary) file.
    fps
        Frame rate to show the keys at; ``None`` to choose one from the key
        times (see the module docstring).

    Returns
    -------
    Document
        One :class:`MayaCurve` per animated component.

    Raises
    ------
    FormatError
        For malformed JSON or GLB containers, and for any accessor, buffer
        view or buffer that breaks the specification, naming the JSON path
        and what was expected.
    """
    path = Path(path)
    reader = _Reader(path)
    channels = reader.channels()
    all_seconds = np.concatenate([c.seconds for c in channels]) if channels else np.zeros(0)
    notes = list(reader.warnings)
    if fps is None:
        fps, why = _choose_fps(all_seconds)
        notes.append(
            f"glTF has no frame rate; showing keys at {fps:g} fps ({why}); pass fps= to choose another"
        )
    else:
        if not (math.isfinite(fps) and fps > 0):
            raise FormatError(path, f"fps must be finite and > 0, got {fps!r}")
        fps = float(fps)
    curves: list[MayaCurve] = []
    used: dict[str, int] = {}
    rotation_warned = False
    for channel in channels:
        if channel.path == "rotation" and channel.interpolation != "STEP" and not rotation_warned:
            rotation_warned = True
            notes.append(
                "rotation channels are quaternions that glTF interpolates spherically (LINEAR: slerp; "
                "CUBICSPLINE: normalised after interpolation); curveview shows each component on its own, "
                "which differs from glTF between keys"
            )
        for component, curve in enumerate(_channel_curves(path, channel, fps)):
            label = str(component) if channel.path == "weights" else "xyzw"[component]
            base = f"{channel.node_name}.{channel.path}.{label}"
            if channel.animation > 0:
                base = f"{channel.animation_name}:{base}"
            count = used.get(base, 0) + 1
            used[base] = count
            name = base if count == 1 else f"{base} #{count}"
            curves.append(curve.replace(name=name))
    if not curves:
        notes.append("the file has no animation channels")
    units = {"time": "seconds", "linear": "m", "angular": "quaternion"}
    return Document(
        curves=list(curves), fps=fps, source=path, format="gltf", units=units, warnings=notes
    )


def _choose_fps(seconds: FloatArray) -> tuple[float, str]:
    if seconds.size == 0:
        return DEFAULT_FPS, "no keys"
    for rate in CANDIDATE_FPS:
        frames = seconds * rate
        if np.all(np.abs(frames - np.round(frames)) <= _FIT_TOLERANCE_FRAMES):
            return rate, f"every key time is a whole frame at {rate:g} fps"
    return (
        DEFAULT_FPS,
        f"key times fit none of {', '.join(f'{r:g}' for r in CANDIDATE_FPS)} fps; using {DEFAULT_FPS:g}",
    )


def _channel_curves(path: Path, channel: _Channel, fps: float) -> list[MayaCurve]:
    frames = channel.seconds * fps
    snapped = np.where(
        np.abs(frames - np.round(frames)) <= _SNAP_TOLERANCE_FRAMES, np.round(frames), frames
    )
    if frames.size < 2 or np.all(np.diff(snapped) > 0):
        frames = snapped
    where = f"animations[{channel.animation}].channels[{channel.channel}]"
    metadata_base = {
        "animation": channel.animation_name,
        "channel": channel.channel,
        "sampler": channel.sampler,
        "node": channel.node,
        "path": channel.path,
        "interpolation": channel.interpolation,
        "input_accessor": channel.input_accessor,
        "output_accessor": channel.output_accessor,
    }
    curves = []
    components = channel.values.shape[-1]
    for j in range(components):
        keys: list[MayaKey] = []
        try:
            if channel.interpolation == "CUBICSPLINE":
                in_slope = channel.values[:, 0, j]
                value = channel.values[:, 1, j]
                out_slope = channel.values[:, 2, j]
                in_angle = np.degrees(np.arctan2(in_slope, fps))
                out_angle = np.degrees(np.arctan2(out_slope, fps))
                for i in range(frames.size):
                    keys.append(
                        MayaKey(
                            float(frames[i]),
                            float(value[i]),
                            "fixed",
                            "fixed",
                            in_angle=float(in_angle[i]),
                            out_angle=float(out_angle[i]),
                        )
                    )
            else:
                kind = "linear" if channel.interpolation == "LINEAR" else "step"
                value = channel.values[:, j]
                for i in range(frames.size):
                    keys.append(MayaKey(float(frames[i]), float(value[i]), kind, kind))
            curve = MayaCurve(
                keys, fps=fps, weighted=False, metadata={"gltf": dict(metadata_base, component=j)}
            )
        except ValueError as error:
            raise FormatError(path, f"{where} component {j}, key {len(keys)}: {error}") from None
        curves.append(curve)
    return curves


class _Reader:
    """Loads the file with pygltflib and reads the animation data, checking every step."""

    def __init__(self, path: Path):
        self.path = path
        self.warnings: list[str] = []
        self.bin_chunk: bytes | None = None
        self.bin_offset = 0
        self.is_glb = False
        self._buffers: dict[int, bytes] = {}
        self._accessors: dict[int, FloatArray] = {}
        raw_json = self._container()
        self.json = self._parse_json(raw_json)
        self.gltf = self._pygltflib(raw_json)
        required = self.json.get("extensionsRequired") or []
        if isinstance(required, list) and required:
            self.warnings.append(
                f"the file requires extensions {', '.join(map(str, required))}; curveview reads only "
                "core glTF animation data and ignores them"
            )

    # -- container and JSON -------------------------------------------------------

    def _error(
        self, message: str, offset: int | None = None, line: int | None = None
    ) -> FormatError:
        return FormatError(self.path, message, line=line, offset=offset)

    def _container(self) -> str:
        data = self.path.read_bytes()
        if not data:
            raise self._error(
                "the file is empty; expected a glTF JSON document or a GLB container", offset=0
            )
        if data[:4] == _GLB_MAGIC or self.path.suffix.lower() == ".glb":
            return self._glb(data)
        try:
            return data.decode("utf-8-sig")
        except UnicodeDecodeError as error:
            raise self._error(
                f"not UTF-8 text ({error.reason}); expected a glTF JSON document",
                offset=error.start,
            ) from None

    def _glb(self, data: bytes) -> str:
        self.is_glb = True
        if len(data) < 12:
            raise self._error(
                f"the GLB header needs 12 bytes, the file has {len(data)}", offset=len(data)
            )
        magic, version, length = data[:4], *struct.unpack_from("<II", data, 4)
        if magic != _GLB_MAGIC:
            raise self._error(f"GLB magic is {magic!r}; expected b'glTF'", offset=0)
        if version != 2:
            raise self._error(f"GLB container version {version}; expected 2", offset=4)
        if length != len(data):
            raise self._error(
                f"the GLB header gives a length of {length} bytes, the file has {len(data)}",
                offset=8,
            )
        offset = 12
        json_text: str | None = None
        index = 0
        while offset < length:
            if offset + 8 > length:
                raise self._error(
                    f"chunk {index}: header runs past the end of the file", offset=offset
                )
            chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
            start = offset + 8
            end = start + chunk_length
            if end > length:
                raise self._error(
                    f"chunk {index}: {chunk_length} bytes run past the end of the file ({length} bytes)",
                    offset=offset,
                )
            if index == 0 and chunk_type != _CHUNK_JSON:
                raise self._error(
                    f"chunk 0 has type 0x{chunk_type:08x}; expected the JSON chunk (0x4e4f534a)",
                    offset=offset + 4,
                )
            if chunk_type == _CHUNK_JSON:
                if index != 0:
                    raise self._error(
                        f"chunk {index} is a second JSON chunk; expected only one, first",
                        offset=offset,
                    )
                try:
                    json_text = data[start:end].decode("utf-8")
                except UnicodeDecodeError as error:
                    raise self._error(
                        f"the JSON chunk is not UTF-8 ({error.reason})", offset=start + error.start
                    ) from None
            elif chunk_type == _CHUNK_BIN:
                if index != 1:
                    raise self._error(
                        f"chunk {index} is a BIN chunk; expected it to be chunk 1", offset=offset
                    )
                self.bin_chunk = data[start:end]
                self.bin_offset = start
            else:
                self.warnings.append(
                    f"GLB chunk {index} has unknown type 0x{chunk_type:08x}; skipped"
                )
            offset = end
            index += 1
        if json_text is None:
            raise self._error("the GLB container has no JSON chunk", offset=12)
        return json_text

    def _parse_json(self, text: str) -> dict[str, Any]:
        try:
            document = json.loads(text)
        except json.JSONDecodeError as error:
            if self.is_glb:
                raise self._error(
                    f"JSON chunk: {error.msg} at line {error.lineno} column {error.colno}"
                ) from None
            raise self._error(
                f"{error.msg} (column {error.colno}); expected glTF JSON", line=error.lineno
            ) from None
        except RecursionError:
            raise self._error("JSON nested too deeply") from None
        if not isinstance(document, dict):
            raise self._error(
                f"the JSON document is a {type(document).__name__}; expected an object"
            )
        _Check(self, document).all()
        return document

    def _pygltflib(self, text: str) -> Any:
        import pygltflib

        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                gltf = pygltflib.GLTF2.gltf_from_json(text)
        except Exception as error:  # pygltflib raises whatever its dataclass decoder meets
            raise self._error(
                f"pygltflib cannot map the JSON: {type(error).__name__}: {error}"
            ) from None
        return gltf

    # -- buffers and accessors ---------------------------------------------------

    def buffer(self, index: int) -> bytes:
        if index in self._buffers:
            return self._buffers[index]
        where = f"buffers[{index}]"
        buffer = self.gltf.buffers[index]
        uri = buffer.uri
        if uri is None:
            if not self.is_glb or index != 0:
                raise self._error(
                    f"{where} has no uri; expected one (only buffer 0 of a .glb uses the BIN chunk)"
                )
            if self.bin_chunk is None:
                raise self._error(f"{where} refers to the GLB BIN chunk, but the file has none")
            data = self.bin_chunk
        elif uri.startswith("data:"):
            header, _, payload = uri.partition(",")
            if not header.endswith(";base64"):
                raise self._error(
                    f"{where}.uri is a data URI without ';base64'; expected base64-encoded bytes"
                )
            try:
                data = base64.b64decode(payload, validate=True)
            except (binascii.Error, ValueError) as error:
                raise self._error(f"{where}.uri: bad base64 data ({error})") from None
        else:
            relative = urllib.parse.unquote(uri)
            file = self.path.parent / relative
            try:
                data = file.read_bytes()
            except OSError as error:
                raise self._error(
                    f"{where}.uri {uri!r}: cannot read {file}: {error.strerror or error}"
                ) from None
        if len(data) < buffer.byteLength:
            raise self._error(
                f"{where} has byteLength {buffer.byteLength}, but its data has only {len(data)} bytes"
            )
        self._buffers[index] = data
        return data

    def accessor(self, index: int, where: str) -> FloatArray:
        """Accessor ``index`` as float64, shape (count, components), normalised integers dequantised."""
        if index in self._accessors:
            return self._accessors[index]
        acc = self.gltf.accessors[index]
        here = f"accessors[{index}] ({where})"
        dtype = np.dtype(_COMPONENT_TYPES[acc.componentType][0])
        components = _TYPE_COMPONENTS[acc.type]
        count = acc.count
        if acc.bufferView is None:
            values = np.zeros((count, components), dtype=dtype)
        else:
            values = self._view_array(
                acc.bufferView, acc.byteOffset or 0, count, dtype, components, here
            )
        if acc.sparse is not None:
            values = self._sparse(values, acc.sparse, dtype, components, count, here)
        result = values.astype(np.float64)
        if acc.normalized:
            if acc.componentType == 5126:
                raise self._error(
                    f"{here} is normalized FLOAT; normalized applies to integer types only"
                )
            info = np.iinfo(dtype)
            result = np.maximum(result / info.max, -1.0) if info.min < 0 else result / info.max
        self._accessors[index] = result
        return result

    def _view_array(
        self,
        view_index: int,
        byte_offset: int,
        count: int,
        dtype: np.dtype[Any],
        components: int,
        here: str,
    ) -> NDArray[Any]:
        view = self.gltf.bufferViews[view_index]
        vwhere = f"bufferViews[{view_index}]"
        element = dtype.itemsize * components
        stride = view.byteStride or element
        if view.byteStride is not None and view.byteStride < element:
            raise self._error(
                f"{vwhere}.byteStride {view.byteStride} is smaller than {here}'s element ({element} bytes)"
            )
        view_offset = view.byteOffset or 0
        if (view_offset + byte_offset) % dtype.itemsize:
            raise self._error(
                f"{here} starts at byte {view_offset + byte_offset} of its buffer; expected a multiple of "
                f"{dtype.itemsize} (its component size)"
            )
        needed = byte_offset + stride * (count - 1) + element
        if needed > view.byteLength:
            raise self._error(
                f"{here} needs {needed} bytes of {vwhere} ({count} elements of {element} bytes, stride {stride}, "
                f"offset {byte_offset}), which has byteLength {view.byteLength}",
                offset=self._file_offset(view.buffer, view_offset + byte_offset),
            )
        data = self.buffer(view.buffer)
        if view_offset + view.byteLength > len(data):
            raise self._error(
                f"{vwhere} spans bytes {view_offset}-{view_offset + view.byteLength} of buffers[{view.buffer}], "
                f"which has {len(data)} bytes",
                offset=self._file_offset(view.buffer, view_offset),
            )
        start = view_offset + byte_offset
        array = np.ndarray(
            shape=(count, components),
            dtype=dtype,
            buffer=data,
            offset=start,
            strides=(stride, dtype.itemsize),
        )
        return array.copy()

    def _sparse(
        self,
        values: NDArray[Any],
        sparse: Any,
        dtype: np.dtype[Any],
        components: int,
        count: int,
        here: str,
    ) -> NDArray[Any]:
        n = sparse.count
        if n > count:
            raise self._error(f"{here}.sparse.count {n} exceeds the accessor's count {count}")
        index_type = sparse.indices.componentType
        if index_type not in (5121, 5123, 5125):
            raise self._error(
                f"{here}.sparse.indices.componentType {index_type}; expected 5121, 5123 or 5125"
            )
        indices = self._view_array(
            sparse.indices.bufferView,
            sparse.indices.byteOffset or 0,
            n,
            np.dtype(_COMPONENT_TYPES[index_type][0]),
            1,
            f"{here}.sparse.indices",
        )[:, 0].astype(np.int64)
        if np.any(np.diff(indices) <= 0) or (n and (indices[0] < 0 or indices[-1] >= count)):
            raise self._error(f"{here}.sparse.indices must be strictly increasing and < {count}")
        substitutes = self._view_array(
            sparse.values.bufferView,
            sparse.values.byteOffset or 0,
            n,
            dtype,
            components,
            f"{here}.sparse.values",
        )
        values = values.copy()
        values[indices] = substitutes
        return values

    def _file_offset(self, buffer_index: int, offset: int) -> int | None:
        if self.is_glb and buffer_index == 0 and self.gltf.buffers[0].uri is None:
            return self.bin_offset + offset
        return None

    # -- animations --------------------------------------------------------------

    def channels(self) -> list[_Channel]:
        gltf = self.gltf
        result: list[_Channel] = []
        for a, animation in enumerate(gltf.animations):
            name = animation.name or f"animation{a}"
            for c, channel in enumerate(animation.channels):
                where = f"animations[{a}].channels[{c}]"
                target = channel.target
                if target.node is None:
                    extensions = sorted((target.extensions or {}).keys())
                    self.warnings.append(
                        f"{where} targets no node (extensions {extensions or 'none'}); kept out of the curves"
                    )
                    continue
                if target.path not in _PATHS:
                    self.warnings.append(
                        f"{where} animates {target.path!r}, which curveview does not read; skipped"
                    )
                    continue
                sampler = animation.samplers[channel.sampler]
                result.append(
                    self._channel(a, name, c, channel.sampler, target.node, target.path, sampler)
                )
        return result

    def _channel(
        self, a: int, name: str, c: int, s: int, node: int, path: str, sampler: Any
    ) -> _Channel:
        where = f"animations[{a}].samplers[{s}]"
        interpolation = sampler.interpolation or "LINEAR"
        if interpolation not in _INTERPOLATIONS:
            raise self._error(
                f"{where}.interpolation is {interpolation!r}; expected one of {', '.join(_INTERPOLATIONS)}"
            )
        in_acc = self.gltf.accessors[sampler.input]
        if in_acc.type != "SCALAR" or in_acc.componentType != 5126:
            raise self._error(
                f"{where}.input -> accessors[{sampler.input}] is {in_acc.type} of component type "
                f"{in_acc.componentType}; expected SCALAR FLOAT (5126) times in seconds"
            )
        seconds = self.accessor(sampler.input, f"{where}.input")[:, 0]
        if not np.all(np.isfinite(seconds)):
            raise self._error(
                f"{where}.input -> accessors[{sampler.input}] holds a non-finite time"
            )
        if np.any(np.diff(seconds) <= 0):
            i = int(np.argmax(np.diff(seconds) <= 0)) + 1
            raise self._error(
                f"{where}.input -> accessors[{sampler.input}]: time {i} ({float(seconds[i])!r} s) does not come after "
                f"time {i - 1} ({float(seconds[i - 1])!r} s); expected strictly increasing times"
            )
        out_acc = self.gltf.accessors[sampler.output]
        expected_type, allowed = _PATHS[path]
        if out_acc.type != expected_type or out_acc.componentType not in allowed:
            names = "/".join(_COMPONENT_TYPES[t][1] for t in allowed)
            raise self._error(
                f"{where}.output -> accessors[{sampler.output}] is {out_acc.type} of component type "
                f"{out_acc.componentType}; expected {expected_type} of {names} for {path}"
            )
        if out_acc.componentType != 5126 and not out_acc.normalized:
            raise self._error(
                f"{where}.output -> accessors[{sampler.output}] is an integer type; expected normalized: true"
            )
        output = self.accessor(sampler.output, f"{where}.output")
        n = seconds.size
        per_key = 3 if interpolation == "CUBICSPLINE" else 1
        width = output.shape[1]
        if output.shape[0] % (n * per_key):
            raise self._error(
                f"{where}.output -> accessors[{sampler.output}] has {output.shape[0]} elements; expected a multiple of "
                f"{n * per_key} ({n} keys{' x 3 for CUBICSPLINE' if per_key == 3 else ''})"
            )
        targets = output.shape[0] // (n * per_key)
        if path != "weights" and targets != 1:
            raise self._error(
                f"{where}.output -> accessors[{sampler.output}] has {output.shape[0]} elements; expected "
                f"{n * per_key} ({n} keys{' x 3 for CUBICSPLINE' if per_key == 3 else ''})"
            )
        if not np.all(np.isfinite(output)):
            raise self._error(
                f"{where}.output -> accessors[{sampler.output}] holds a non-finite value"
            )
        values: FloatArray
        if per_key == 3:
            values = output.reshape(n, 3, targets * width)
        else:
            values = output.reshape(n, targets * width)
        node_name = self.gltf.nodes[node].name or f"node{node}"
        return _Channel(
            a,
            name,
            c,
            s,
            node,
            node_name,
            path,
            interpolation,
            seconds,
            values,
            sampler.input,
            sampler.output,
        )


class _Check:
    """Checks the raw JSON fields the reader uses, naming the JSON path of a bad one."""

    def __init__(self, reader: _Reader, document: dict[str, Any]):
        self.reader = reader
        self.doc = document

    def fail(self, where: str, expected: str, got: Any) -> FormatError:
        text = json.dumps(got)[:80] if _jsonable(got) else repr(got)
        return self.reader._error(f"{where}: expected {expected}, got {text}")

    def array(self, key: str) -> list[Any]:
        value = self.doc.get(key, [])
        if not isinstance(value, list):
            raise self.fail(key, "an array", value)
        for i, item in enumerate(value):
            if not isinstance(item, dict):
                raise self.fail(f"{key}[{i}]", "an object", item)
        return value

    def integer(
        self,
        obj: dict[str, Any],
        key: str,
        where: str,
        *,
        minimum: int = 0,
        required: bool = True,
        below: int | None = None,
        what: str = "",
    ) -> None:
        if key not in obj:
            if required:
                raise self.reader._error(
                    f"{where}.{key} is missing; expected {what or 'an integer'}"
                )
            return
        value = obj[key]
        if not isinstance(value, int) or isinstance(value, bool) or value < minimum:
            raise self.fail(f"{where}.{key}", f"an integer >= {minimum}", value)
        if below is not None and value >= below:
            raise self.fail(f"{where}.{key}", f"an index below {below} ({what})", value)

    def all(self) -> None:
        doc = self.doc
        asset = doc.get("asset")
        if not isinstance(asset, dict) or not isinstance(asset.get("version"), str):
            raise self.fail("asset", 'an object with a "version" string', asset)
        if not asset["version"].startswith("2."):
            raise self.fail("asset.version", 'glTF "2.x"', asset["version"])
        buffers = self.array("buffers")
        views = self.array("bufferViews")
        accessors = self.array("accessors")
        nodes = self.array("nodes")
        animations = self.array("animations")
        for i, buf in enumerate(buffers):
            self.integer(buf, "byteLength", f"buffers[{i}]", minimum=1)
            if "uri" in buf and not isinstance(buf["uri"], str):
                raise self.fail(f"buffers[{i}].uri", "a string", buf["uri"])
        for i, view in enumerate(views):
            w = f"bufferViews[{i}]"
            self.integer(view, "buffer", w, below=len(buffers), what=f"{len(buffers)} buffers")
            self.integer(view, "byteOffset", w, required=False)
            self.integer(view, "byteLength", w, minimum=1)
            if "byteStride" in view:
                stride = view["byteStride"]
                if (
                    not isinstance(stride, int)
                    or isinstance(stride, bool)
                    or not 4 <= stride <= 252
                    or stride % 4
                ):
                    raise self.fail(f"{w}.byteStride", "a multiple of 4 in [4, 252]", stride)
        for i, acc in enumerate(accessors):
            w = f"accessors[{i}]"
            self.integer(
                acc,
                "bufferView",
                w,
                required=False,
                below=len(views),
                what=f"{len(views)} bufferViews",
            )
            self.integer(acc, "byteOffset", w, required=False)
            self.integer(acc, "count", w, minimum=1)
            if acc.get("componentType") not in _COMPONENT_TYPES:
                raise self.fail(
                    f"{w}.componentType",
                    f"one of {sorted(_COMPONENT_TYPES)}",
                    acc.get("componentType"),
                )
            if acc.get("type") not in _TYPE_COMPONENTS:
                raise self.fail(
                    f"{w}.type", f"one of {', '.join(_TYPE_COMPONENTS)}", acc.get("type")
                )
            if "normalized" in acc and not isinstance(acc["normalized"], bool):
                raise self.fail(f"{w}.normalized", "true or false", acc["normalized"])
            if "sparse" in acc:
                self._sparse(acc["sparse"], f"{w}.sparse", len(views))
        for i, node in enumerate(nodes):
            if "name" in node and not isinstance(node["name"], str):
                raise self.fail(f"nodes[{i}].name", "a string", node["name"])
        for a, anim in enumerate(animations):
            w = f"animations[{a}]"
            samplers = anim.get("samplers", [])
            channels = anim.get("channels", [])
            if not isinstance(samplers, list) or not all(isinstance(s, dict) for s in samplers):
                raise self.fail(f"{w}.samplers", "an array of objects", samplers)
            if not isinstance(channels, list) or not all(isinstance(c, dict) for c in channels):
                raise self.fail(f"{w}.channels", "an array of objects", channels)
            if "name" in anim and not isinstance(anim["name"], str):
                raise self.fail(f"{w}.name", "a string", anim["name"])
            for s, sampler in enumerate(samplers):
                sw = f"{w}.samplers[{s}]"
                self.integer(
                    sampler, "input", sw, below=len(accessors), what=f"{len(accessors)} accessors"
                )
                self.integer(
                    sampler, "output", sw, below=len(accessors), what=f"{len(accessors)} accessors"
                )
                if "interpolation" in sampler and not isinstance(sampler["interpolation"], str):
                    raise self.fail(f"{sw}.interpolation", "a string", sampler["interpolation"])
            for c, channel in enumerate(channels):
                cw = f"{w}.channels[{c}]"
                self.integer(
                    channel, "sampler", cw, below=len(samplers), what=f"{len(samplers)} samplers"
                )
                target = channel.get("target")
                if not isinstance(target, dict):
                    raise self.fail(f"{cw}.target", "an object", target)
                self.integer(
                    target,
                    "node",
                    f"{cw}.target",
                    required=False,
                    below=len(nodes),
                    what=f"{len(nodes)} nodes",
                )
                if not isinstance(target.get("path"), str):
                    raise self.fail(f"{cw}.target.path", "a string", target.get("path"))

    def _sparse(self, sparse: Any, where: str, n_views: int) -> None:
        if not isinstance(sparse, dict):
            raise self.fail(where, "an object", sparse)
        self.integer(sparse, "count", where, minimum=1)
        for part in ("indices", "values"):
            obj = sparse.get(part)
            if not isinstance(obj, dict):
                raise self.fail(f"{where}.{part}", "an object", obj)
            self.integer(
                obj, "bufferView", f"{where}.{part}", below=n_views, what=f"{n_views} bufferViews"
            )
            self.integer(obj, "byteOffset", f"{where}.{part}", required=False)
        self.integer(sparse["indices"], "componentType", f"{where}.indices")


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value)
    except (TypeError, ValueError):
        return False
    return True


__all__ = ["CANDIDATE_FPS", "DEFAULT_FPS", "read"]
