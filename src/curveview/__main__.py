"""``python -m curveview``: the same as the ``curveview`` command."""

from curveview.cli import main

raise SystemExit(main())
