"""The seed's formulas (KeysToHoudini), vectorised, and accel ratios.

Maya describes a tangent by an angle and a weight in (frames, value) space;
Houdini by a slope (value per second) and an accel (handle length in
(seconds, value) space).  The formulas are exactly those of the seed
document ``KeysToHoudini.txt``::

    S = FPS * tan(Angle)
    A = sqrt(Weight^2 * (S^2 + 1) / (FPS^2 + S^2))
    Angle = atan2(S, FPS)
    Weight = sqrt(A^2 * (FPS^2 + S^2) / (S^2 + 1))
    A = AR * SEGLEN,  AR = A / SEGLEN
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from curveview.units import check_fps


def _as_array(name: str, value: ArrayLike) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of numbers, got {value!r}") from None
    if not np.isfinite(array).all():
        bad = float(array[~np.isfinite(array)].ravel()[0])
        raise ValueError(f"{name} must be finite, got {bad!r}")
    return array


def _check_length(name: str, array: np.ndarray) -> None:
    if (array < 0.0).any():
        bad = float(array[array < 0.0].ravel()[0])
        raise ValueError(f"{name} is a length and must be >= 0, got {bad!r}")


def _out(array: np.ndarray) -> Any:
    return array[()] if array.ndim == 0 else array


def maya_to_houdini(
    angle: ArrayLike, weight: ArrayLike, fps: float, degrees: bool = True
) -> tuple[Any, Any]:
    """Convert a Maya tangent (angle, weight) to a Houdini tangent (slope, accel).

    Parameters
    ----------
    angle
        Maya tangent angle in (frames, value) space; degrees unless ``degrees`` is False.
    weight
        Maya tangent weight: the handle's length in (frames, value) space, >= 0.
    fps
        Frame rate in frames per second, > 0.
    degrees
        Whether ``angle`` is in degrees (True) or radians.

    Returns
    -------
    slope, accel
        Houdini slope in value per second, and accel (handle length in
        (seconds, value) space).  Scalars for scalar input, arrays otherwise.

    Raises
    ------
    ValueError
        For a negative weight, a non-finite input, or fps <= 0.

    Notes
    -----
    A vertical angle (±90°) has no finite slope: the result is then
    ``±inf`` slope and the accel limit ``weight`` (the handle is all value).
    Nothing divides by zero.
    """
    rate = check_fps(fps)
    angle_array = _as_array("angle", angle)
    weight_array = _as_array("weight", weight)
    _check_length("weight", weight_array)
    vertical_array = np.abs(angle_array) >= (90.0 if degrees else np.pi / 2.0)
    radians = np.radians(angle_array) if degrees else angle_array
    if radians.shape == weight_array.shape:
        angle_array, vertical = radians, vertical_array
    else:
        angle_array, weight_array, vertical = np.broadcast_arrays(
            radians, weight_array, vertical_array
        )
    slope = np.where(vertical, np.copysign(np.inf, np.sin(angle_array)), rate * np.tan(angle_array))
    with np.errstate(over="ignore", invalid="ignore"):
        accel = np.sqrt(weight_array**2 * (slope**2 + 1.0) / (rate**2 + slope**2))
    accel = np.where(vertical, weight_array, accel)
    return _out(np.asarray(slope)), _out(np.asarray(accel))


def houdini_to_maya(
    slope: ArrayLike, accel: ArrayLike, fps: float, degrees: bool = True
) -> tuple[Any, Any]:
    """Convert a Houdini tangent (slope, accel) to a Maya tangent (angle, weight).

    Parameters
    ----------
    slope
        Houdini slope in value per second.
    accel
        Houdini accel: the handle's length in (seconds, value) space, >= 0.
    fps
        Frame rate in frames per second, > 0.
    degrees
        Return the angle in degrees (True) or radians.

    Returns
    -------
    angle, weight
        Maya angle in (frames, value) space and weight (handle length in
        (frames, value) space).

    Raises
    ------
    ValueError
        For a negative accel, a non-finite input, or fps <= 0.
    """
    rate = check_fps(fps)
    slope_array = _as_array("slope", slope)
    accel_array = _as_array("accel", accel)
    _check_length("accel", accel_array)
    if slope_array.shape != accel_array.shape:
        slope_array, accel_array = np.broadcast_arrays(slope_array, accel_array)
    angle = np.arctan2(slope_array, rate)
    weight = np.sqrt(accel_array**2 * (rate**2 + slope_array**2) / (slope_array**2 + 1.0))
    if degrees:
        angle = np.degrees(angle)
    return _out(np.asarray(angle)), _out(np.asarray(weight))


def accel_from_ratio(ratio: ArrayLike, seglen: ArrayLike) -> Any:
    """Absolute accel from an accel ratio: ``A = AR * SEGLEN``.

    Parameters
    ----------
    ratio
        Accel ratio (fraction of the segment length), >= 0.
    seglen
        Segment length in seconds, > 0.

    Raises
    ------
    ValueError
        If a segment length is zero or negative, or an input is not finite.
    """
    ratio_array = _as_array("accel ratio", ratio)
    _check_length("accel ratio", ratio_array)
    seglen_array = _check_seglen(seglen)
    return _out(np.asarray(ratio_array * seglen_array))


def ratio_from_accel(accel: ArrayLike, seglen: ArrayLike) -> Any:
    """Accel ratio from an absolute accel: ``AR = A / SEGLEN``.

    Parameters
    ----------
    accel
        Houdini accel, >= 0.
    seglen
        Segment length in seconds, > 0.

    Raises
    ------
    ValueError
        If a segment length is zero or negative (never divides by it), or an input is not finite.
    """
    accel_array = _as_array("accel", accel)
    _check_length("accel", accel_array)
    seglen_array = _check_seglen(seglen)
    return _out(np.asarray(accel_array / seglen_array))


def _check_seglen(seglen: ArrayLike) -> np.ndarray:
    array = _as_array("segment length", seglen)
    if np.any(array <= 0.0):
        bad = array[array <= 0.0].ravel()[0]
        raise ValueError(f"segment length must be > 0 seconds for an accel ratio, got {bad!r}")
    return array
