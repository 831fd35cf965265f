"""The built-in demo: a curve with one segment for each case of SEMANTICS §2.

The window opens on it when no file is given, and ``curveview report`` prints
its comparison.  A Maya curve is either weighted or not, so the non-weighted
case is a second, non-weighted curve in the same document.

Segments of ``demo.weighted`` (24 fps, weighted, post-infinity cycle):

====  ==========  ==================================================
seg   frames      case
====  ==========  ==================================================
0     1 - 13      exact: fixed weighted tangents, handles inside the span
1     13 - 19     regressing handle: the out-handle reaches past the span
2     19 - 25     step span -> constant()
3     25 - 31     stepnext span -> constant() with an untied value
4     31 - 37     linear span -> linear()
5     37 - 49     auto tangents, computed by Maya before conversion
post  49 -        cycle infinity -> cycle (Houdini's folding reconstructed)
====  ==========  ==================================================
"""

from __future__ import annotations

import numpy as np

from curveview.document import Document
from curveview.maya import MayaCurve, MayaKey

DEMO_FPS = 24.0


def demo_curves() -> list[MayaCurve]:
    """The demo's curves: ``demo.weighted`` and ``demo.nonweighted``."""
    weighted = MayaCurve(
        [
            MayaKey(
                1,
                0.0,
                "fixed",
                "fixed",
                in_angle=0.0,
                in_weight=4.0,
                out_angle=35.0,
                out_weight=5.0,
            ),
            MayaKey(
                13,
                6.0,
                "fixed",
                "fixed",
                in_angle=-10.0,
                in_weight=3.0,
                out_angle=20.0,
                out_weight=9.0,
            ),
            MayaKey(19, 2.0, "fixed", "step", in_angle=-40.0, in_weight=2.5),
            MayaKey(25, 4.5, "flat", "stepnext"),
            MayaKey(31, 1.0, "flat", "linear"),
            MayaKey(37, 3.0, "linear", "auto"),
            MayaKey(43, 7.0, "auto", "auto"),
            MayaKey(49, 0.0, "auto", "auto"),
        ],
        fps=DEMO_FPS,
        weighted=True,
        pre_infinity="constant",
        post_infinity="cycle",
        name="demo.weighted",
    )
    nonweighted = MayaCurve(
        [
            MayaKey(1, 0.0, "auto", "auto"),
            MayaKey(9, 4.0, "fixed", "fixed", in_angle=30.0, out_angle=30.0),
            MayaKey(17, 1.0, "spline", "spline"),
            MayaKey(25, 3.0, "auto", "auto"),
        ],
        fps=DEMO_FPS,
        weighted=False,
        name="demo.nonweighted",
    )
    return [weighted, nonweighted]


def demo_document() -> Document:
    """The demo as a :class:`Document`."""
    return Document(curves=list(demo_curves()), fps=DEMO_FPS, format="demo", units={"time": "film"})


def long_curve(
    n_keys: int,
    seed: int = 11,
    auto_every: int = 5,
    max_angle: float = 50.0,
    name: str = "long",
) -> MayaCurve:
    """A long generated weighted curve, the same for a given seed (benchmarks, tests, screenshots).

    Keys 2 to 7 frames apart with values on a random walk; every
    ``auto_every``-th key has auto tangents, the others fixed tangents with
    angles in ``±max_angle`` degrees and weights in [0.5, 2].
    """
    rng = np.random.default_rng(seed)
    frames = np.cumsum(rng.integers(2, 8, n_keys)).astype(float)
    values = np.cumsum(rng.normal(0, 2, n_keys))
    keys = []
    for i, (frame, value) in enumerate(zip(frames.tolist(), values.tolist(), strict=True)):
        if i % auto_every == auto_every - 1:
            keys.append(MayaKey(frame, value, "auto", "auto"))
        else:
            a_in, a_out = rng.uniform(-max_angle, max_angle, 2).tolist()
            w_in, w_out = rng.uniform(0.5, 2.0, 2).tolist()
            keys.append(MayaKey(frame, value, "fixed", "fixed", a_in, w_in, a_out, w_out))
    return MayaCurve(keys, fps=DEMO_FPS, weighted=True, name=name)
