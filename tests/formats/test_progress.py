"""Progress of the readers of big files (.ma is tested in test_maya_ascii.py): .anim, .atom, .chn, .hip."""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import curveview as cv
from curveview import formats
from curveview.demo import long_curve
from curveview.formats import chn
from curveview.formats._progress import ReadProgress


class StopError(ValueError):
    """A ValueError, as a reader's own would be: load must still raise it as it is."""


def _anim(tmp_path: Path) -> Path:
    path = tmp_path / "many.anim"
    curves = [long_curve(60, seed=i, name=f"node{i}.translateX") for i in range(40)]
    formats.save(cv.Document(curves=curves, fps=24.0), path)
    return path


def _atom(tmp_path: Path) -> Path:
    """An ATOM file of 40 dagNodes (the corpus's header, each node one curve of 60 keys)."""
    from curveview.formats.anim import key_lines

    path = tmp_path / "many.atom"
    parts = ["atomVersion 1.0;\nmayaVersion 2016;\ntimeUnit film;\nlinearUnit cm;\n"]
    parts.append("angularUnit deg;\nstartTime 1;\nendTime 400;\n")
    for i in range(40):
        parts.append(
            f"dagNode {{\n  node{i} 1 0;\n  anim translate.translateX translateX 0;\n"
            "  animData {\n    input time;\n    output linear;\n    weighted 1;\n"
            "    preInfinity constant;\n    postInfinity constant;\n    keys {\n"
        )
        parts.extend(f"      {line.strip()}\n" for line in key_lines(long_curve(60, seed=i)))
        parts.append("    }\n  }\n}\n")
    path.write_text("".join(parts))
    assert len(formats.load(path).curves) == 40
    return path


def _chn(tmp_path: Path) -> Path:
    path = tmp_path / "many.chn"
    curves = [cv.to_houdini(long_curve(60, seed=i, name=f"c{i}")) for i in range(40)]
    path.write_text(chn.format_chn(curves))
    return path


def _hip(tmp_path: Path, corpus: Path) -> Path:
    path = tmp_path / "scene.hip"
    shutil.copy(corpus / "houdini" / "sidefxlabs_simple_shapes.1.0.hip", path)
    return path


def _check_progress_and_stop(path: Path) -> None:
    fractions: list[float] = []
    with_progress = formats.load(path, progress=fractions.append)
    assert formats.reader_reports_progress(formats.spec_for(path))
    assert len(fractions) >= 6, fractions
    assert all(0.0 <= f <= 1.0 for f in fractions)
    assert fractions == sorted(fractions)  # never goes back
    assert fractions[0] < 0.2 and fractions[-1] == 1.0
    # Spread over the read, not all at its end.
    assert len({round(f, 1) for f in fractions}) >= 5, fractions
    plain = formats.load(path)
    assert [c.name for c in with_progress.curves] == [c.name for c in plain.curves]
    assert all(
        np.array_equal(a.frames, b.frames) and np.array_equal(a.values, b.values)
        for a, b in zip(with_progress.curves, plain.curves, strict=True)
    )
    calls: list[float] = []

    def stop_on_fourth(fraction: float) -> None:
        calls.append(fraction)
        if len(calls) == 4:
            raise StopError("enough")

    with pytest.raises(StopError, match="enough"):
        formats.load(path, progress=stop_on_fourth)
    assert len(calls) == 4  # nothing ran on after it


@pytest.mark.parametrize("make", [_anim, _atom, _chn], ids=["anim", "atom", "chn"])
def test_a_big_text_read_reports_its_progress_and_can_be_stopped(
    tmp_path: Path, make: Callable[[Path], Path]
) -> None:
    _check_progress_and_stop(make(tmp_path))


def test_a_hip_read_reports_its_progress_and_can_be_stopped(tmp_path: Path, corpus: Path) -> None:
    _check_progress_and_stop(_hip(tmp_path, corpus))


def test_a_chn_read_again_to_locate_an_error_never_reports_less(tmp_path: Path) -> None:
    path = _chn(tmp_path)
    lines = path.read_text().splitlines(keepends=True)
    # A bad accel in the last channel: the fast parse finds it, the slow one says where.
    bad = max(i for i, line in enumerate(lines) if "accel = " in line) - 2
    lines[bad] = re.sub(r"accel = \S+", "accel = -1", lines[bad], count=1)
    path.write_text("".join(lines))
    fractions: list[float] = []
    with pytest.raises(cv.FormatError) as caught:
        formats.load(path, progress=fractions.append)
    assert caught.value.line == bad + 1
    assert fractions == sorted(fractions) and fractions[-1] > 0.5
    # The second parse went on calling (so that a cancel could still stop it).
    assert fractions.count(fractions[-1]) >= 2


def test_a_nested_read_covers_its_part_of_the_whole() -> None:
    given: list[float] = []
    reading = ReadProgress(given.append)
    part = reading.part(0.25, 0.75)
    for fraction in (0.0, 0.5, 1.0, 0.2):
        part(fraction)
    assert given == [0.25, 0.5, 0.75, 0.75]
    stage = reading.stage(200, 0.75, 1.0)
    for position in range(0, 201):
        stage.at(position)
    stage.done()
    assert 90 <= len(given) - 4 <= 102  # about every 1 % of the stage
    assert given[-1] == 1.0 and given == sorted(given)
