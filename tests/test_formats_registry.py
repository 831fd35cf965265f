"""The format registry: suffix lookup, atomic saves, clear errors for files that are not there."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

import curveview as cv
from curveview.demo import demo_document
from curveview.formats import FORMATS, atomic_write, spec_for


def test_every_registered_module_imports_and_reads() -> None:
    for spec in FORMATS:
        module = spec.load_module()
        assert callable(module.read), spec.name
        assert callable(getattr(module, "write", None)) == spec.writable, spec.name


def test_suffix_lookup_and_override(tmp_path: Path) -> None:
    assert spec_for("a/b/scene.MA").name == "ma"
    assert spec_for("x.anything", format="chn").name == "chn"
    with pytest.raises(cv.FormatError, match=r"unknown file suffix '\.xyz'"):
        spec_for("x.xyz")
    with pytest.raises(cv.FormatError, match="unknown format 'nope'"):
        spec_for("x.ma", format="nope")


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="no such file"):
        cv.load(tmp_path / "missing.anim")
    folder = tmp_path / "folder.anim"
    folder.mkdir()
    with pytest.raises(cv.FormatError, match="is a directory"):
        cv.load(folder)


def test_save_into_a_missing_folder_is_a_format_error(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="cannot write"):
        cv.save(demo_document(), tmp_path / "no" / "such" / "out.chn")


def test_atomic_write_keeps_the_old_file_when_writing_fails(tmp_path: Path) -> None:
    target = tmp_path / "keys.chn"
    target.write_text("old contents")

    def half_then_fail(tmp: Path) -> None:
        tmp.write_text("half a fi")
        raise RuntimeError("disk went away")

    with pytest.raises(RuntimeError):
        atomic_write(target, half_then_fail)
    assert target.read_text() == "old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["keys.chn"]


@pytest.mark.parametrize("suffix", [".chn", ".cmd"])
def test_a_curve_houdini_cannot_hold_is_named_and_the_old_file_kept(
    tmp_path: Path, suffix: str
) -> None:
    """Spline keys 1e308 a frame apart: 2.4e309 a second at 24 fps, past the largest double."""
    keys = [cv.MayaKey(f, v, "spline", "spline") for f, v in ((1, 0.0), (2, 1e308), (3, 0.0))]
    steep = cv.MayaCurve(keys, fps=24.0, weighted=False, name="cube.translateX")
    target = tmp_path / f"keys{suffix}"
    target.write_text("old contents")
    with pytest.raises(
        cv.bridge.ConversionError, match=r"^cube\.translateX cannot be converted to Houdini: "
    ):
        cv.save(cv.Document(curves=[steep], fps=24.0), target)
    assert target.read_text() == "old contents"
    assert [p.name for p in tmp_path.iterdir()] == [target.name]


def test_saved_file_gets_an_ordinary_mode(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    try:
        new = tmp_path / "new.chn"
        cv.save(demo_document(), new)
        assert stat.S_IMODE(new.stat().st_mode) == 0o644
        existing = tmp_path / "existing.chn"
        existing.write_text("x")
        existing.chmod(0o640)
        cv.save(demo_document(), existing)
        assert stat.S_IMODE(existing.stat().st_mode) == 0o640
    finally:
        os.umask(umask)


def test_unwritable_format_is_refused(tmp_path: Path) -> None:
    with pytest.raises(cv.FormatError, match="cannot be written"):
        cv.save(demo_document(), tmp_path / "out.fbx")
