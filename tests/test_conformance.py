"""The Maya evaluator against Autodesk AnimX: ../shared/conformance/maya_animx_cases.json.

Every case must match AnimX within 1e-9 relative to max(1, |value|), built
once with the explicit tangents and once with the ``tangents_computed``
tangents left to curveview, whose computed tangents must match AnimX's too.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import curveview as cv

TOLERANCE = 1e-9


def build(case: dict[str, Any], leave_computed: bool) -> cv.MayaCurve:
    keys = []
    for key in case["keys"]:
        spec: dict[str, Any] = {
            "frame": key["frame"],
            "value": key["value"],
            "in_type": key["in_type"],
            "out_type": key["out_type"],
        }
        for side in ("in", "out"):
            if not (leave_computed and key["tangents_computed"][side]):
                spec[f"{side}_angle"] = key[f"{side}_angle"]
                spec[f"{side}_weight"] = key[f"{side}_weight"]
        keys.append(cv.MayaKey(**spec))
    return cv.MayaCurve(
        keys,
        fps=case["fps"],
        weighted=case["weighted"],
        pre_infinity=case["pre_infinity"],
        post_infinity=case["post_infinity"],
    )


def relative_errors(curve: cv.MayaCurve, case: dict[str, Any]) -> np.ndarray:
    expected = np.array(case["values"])
    got = curve.evaluate(np.array(case["frames"]))
    return np.abs(got - expected) / np.maximum(1.0, np.abs(expected))


def test_case_file_is_complete(conformance_cases: list[dict[str, Any]]) -> None:
    assert len(conformance_cases) == 300
    assert sum(len(c["values"]) for c in conformance_cases) == 17156


@pytest.mark.parametrize("leave_computed", [False, True], ids=["explicit", "computed"])
def test_every_case_matches_animx(
    conformance_cases: list[dict[str, Any]], leave_computed: bool
) -> None:
    failures = []
    worst = 0.0
    for case in conformance_cases:
        errors = relative_errors(build(case, leave_computed), case)
        worst = max(worst, float(errors.max()))
        if errors.max() > TOLERANCE:
            i = int(errors.argmax())
            failures.append(f"{case['id']}: frame {case['frames'][i]} off by {errors[i]:.3g}")
    assert not failures, f"{len(failures)} cases off (worst {worst:.3g}): {failures[:10]}"


def test_few_frames_solved_with_houdini_match_animx(
    conformance_cases: list[dict[str, Any]],
) -> None:
    """Frames evaluated a few at a time beside the Houdini conversion (one kernel pass, as a drag does) match AnimX too."""
    failures = []
    fused = 0
    for case in conformance_cases:
        curve = build(case, leave_computed=False)
        channel = cv.to_houdini(curve)
        frames = np.array(case["frames"])
        expected = np.array(case["values"])
        inside = (frames >= curve.frames[0]) & (frames <= curve.frames[-1])
        order = np.flatnonzero(inside)[np.argsort(frames[inside], kind="stable")]
        for chunk in np.array_split(order, max(1, order.size // 6)):
            if chunk.size == 0:
                continue
            fused += channel.kernel_job(frames[chunk]) is not None
            got, _ = cv.bridge.evaluate_both(curve, channel, frames[chunk])
            error = np.abs(got - expected[chunk]) / np.maximum(1.0, np.abs(expected[chunk]))
            if error.max() > TOLERANCE:
                failures.append(f"{case['id']}: off by {error.max():.3g}")
    assert fused > 1000
    assert not failures, failures[:10]


def test_computed_tangents_match_animx(conformance_cases: list[dict[str, Any]]) -> None:
    checked = 0
    failures = []
    for case in conformance_cases:
        tangents = build(case, leave_computed=True).tangents
        for i, key in enumerate(case["keys"]):
            for side in ("in", "out"):
                if not key["tangents_computed"][side]:
                    continue
                got = np.array(
                    [getattr(tangents, f"{side}_x")[i], getattr(tangents, f"{side}_y")[i]]
                )
                want = np.array([key[f"{side}_x"], key[f"{side}_y"]])
                error = np.abs(got - want).max() / max(1.0, np.abs(want).max())
                checked += 1
                if error > TOLERANCE:
                    failures.append(
                        f"{case['id']} key {i} {side} ({key[f'{side}_type']}): {got} != {want}"
                    )
                assert getattr(tangents, f"{side}_computed")[i]
    assert checked > 1000
    assert not failures, failures[:10]


def test_explicit_tangents_are_not_marked_computed(conformance_cases: list[dict[str, Any]]) -> None:
    tangents = build(conformance_cases[0], leave_computed=False).tangents
    assert not tangents.in_computed.any() and not tangents.out_computed.any()
