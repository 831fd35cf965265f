"""Maya binary ``.mb``: out of scope; reading it gives a clear error."""

from __future__ import annotations

from pathlib import Path

from curveview.document import Document, FormatError


def read(path: Path) -> Document:
    """Always raises: curveview reads Maya ASCII (``.ma``), not binary scenes.

    Raises
    ------
    FormatError
        Always, saying how to get a readable file.
    """
    raise FormatError(
        path,
        "Maya binary scenes (.mb) are not supported; save the scene as Maya ASCII (.ma) "
        "or export the curves with animImportExport (.anim)",
        offset=0,
    )
