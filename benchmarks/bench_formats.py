"""Benchmark: load a ~100 MB Maya ASCII scene of 20,000 animCurves with ``curveview.load``.

Run::

    .venv/bin/python benchmarks/bench_formats.py [--megabytes 100] [--curves 20000] [--runs 3] [--profile]

The scene is generated in a temporary folder, as Maya writes scenes:

* half the curves are "baked" (``.ktv`` only, ``.tan 18`` auto, ``.wgt no``), the
  kind of curve a bake or a mocap export writes;
* the other half are hand-keyed weighted curves with every key array
  (``.ktv``, ``.kit``, ``.kot``, ``.kix``, ``.kiy``, ``.kox``, ``.koy``);
* numbers are written with 17 significant digits as Maya does, lines are wrapped
  with ``\\n\\t\\t`` as Maya does, and every curve is connected to an attribute.

Each run loads the file in a fresh Python process, so the peak memory
(``ru_maxrss``, minus the process's size before loading) belongs to that run only.
The script prints the median MB/s of the runs and the peak memory as a multiple of
the file size, for ``curveview.load`` (the target: 50 MB/s and less than 5x the
file size) and for the parser alone (``maya_ascii.read_arrays``: the file-wide key
arrays, without the ``MayaKey`` objects), which shows how the time divides.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

_CHILD = r"""
import json, resource, sys, time
import curveview
from curveview.formats import load, maya_ascii
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
start = time.perf_counter()
if sys.argv[2] == "load":
    document = load(sys.argv[1])
    curves, keys = len(document.curves), sum(len(c.keys) for c in document.curves)
else:  # the parser alone: file-wide key arrays, no MayaKey objects
    arrays, document = maya_ascii.read_arrays(sys.argv[1])
    curves, keys = len(arrays.names), len(arrays.frames)
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"seconds": seconds, "curves": curves, "keys": keys, "peak_kib": peak - before}))
"""


def _numbers(values: np.ndarray) -> list[str]:
    """Maya-style number text: integers without a point, others with 17 significant digits."""
    return [f"{v:.17g}" for v in values.tolist()]


def _wrapped(tokens: list[str], per_line: int = 12) -> str:
    """Tokens joined as Maya wraps long setAttr lines."""
    lines = [" ".join(tokens[i : i + per_line]) for i in range(0, len(tokens), per_line)]
    return "\n\t\t ".join(lines)


def write_scene(path: Path, megabytes: float = 100.0, curves: int = 20_000, seed: int = 1) -> int:
    """Write a Maya ASCII scene of ``curves`` animCurves, about ``megabytes`` MB; returns its key count."""
    rng = np.random.default_rng(seed)
    per_curve = megabytes * 1e6 / curves
    # Bytes per key, measured on this generator's own output: ~24 for .ktv only,
    # ~120 with all seven key arrays.
    baked_keys = max(2, int(per_curve / 24.5))
    keyed_keys = max(2, int(per_curve / 121.0))
    kinds = ("TL", "TA", "TU")
    total_keys = 0
    with open(path, "w", encoding="ascii", newline="\n") as out:
        out.write(
            "//Maya ASCII 2023 scene\n//Name: bench.ma\n//Codeset: 1252\n"
            'requires maya "2023";\ncurrentUnit -l centimeter -a degree -t film;\n'
            'fileInfo "application" "maya";\n'
        )
        for c in range(curves):
            kind = kinds[c % 3]
            keyed = c % 2 == 1
            n = keyed_keys if keyed else baked_keys
            total_keys += n
            frames = np.arange(1, n + 1, dtype=np.float64)
            values = np.cumsum(rng.normal(size=n))
            out.write(f'createNode animCurve{kind} -n "curve{c}";\n')
            out.write(f'\trename -uid "{c:08X}-465C-F630-EA7F-7A960B6B0B4D";\n')
            out.write('\tsetAttr ".tan" 18;\n')
            if not keyed:
                out.write('\tsetAttr ".wgt" no;\n')
            pairs = [
                t for pair in zip(_numbers(frames), _numbers(values), strict=True) for t in pair
            ]
            out.write(f'\tsetAttr -s {n} ".ktv[0:{n - 1}]"  {_wrapped(pairs)};\n')
            if keyed:
                codes = ["1"] * n
                for attr in ("kit", "kot"):
                    out.write(f'\tsetAttr -s {n} ".{attr}[0:{n - 1}]"  {_wrapped(codes, 24)};\n')
                for attr in ("kix", "kiy", "kox", "koy"):
                    if attr.endswith("x"):
                        numbers = rng.uniform(0.01, 0.1, size=n)
                    else:
                        numbers = rng.normal(size=n)
                    out.write(
                        f'\tsetAttr -s {n} ".{attr}[0:{n - 1}]"  {_wrapped(_numbers(numbers))};\n'
                    )
        for c in range(curves):
            out.write(f'connectAttr "curve{c}.o" "node{c // 9}.attr{c % 9}";\n')
        out.write("// End\n")
    return total_keys


_PROFILE = r"""
import cProfile, pstats, sys
from curveview.formats import load
cProfile.run("load(sys.argv[1])", sys.argv[2])
pstats.Stats(sys.argv[2]).sort_stats("tottime").print_stats(int(sys.argv[3]))
"""


def profile_once(path: Path, top: int = 15) -> str:
    """cProfile of ``curveview.load(path)`` in a fresh process: the ``top`` functions by own time.

    Profiling slows Python-level calls down far more than numpy's, so the shares are
    a guide to where the time goes, not the unprofiled figures.
    """
    stats = path.with_suffix(".prof")
    result = subprocess.run(
        [sys.executable, "-c", _PROFILE, str(path), str(stats), str(top)],
        check=True,
        capture_output=True,
        text=True,
    )
    return result.stdout


def run_once(path: Path, mode: str = "load") -> dict[str, float]:
    """Load ``path`` in a fresh process (``mode`` "load" or "arrays"); its time, counts and peak memory."""
    result = subprocess.run(
        [sys.executable, "-c", _CHILD, str(path), mode], check=True, capture_output=True, text=True
    )
    return json.loads(result.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def _report(label: str, runs: list[dict[str, float]], size: int) -> tuple[float, float]:
    for i, run in enumerate(runs, 1):
        print(
            f"{label} run {i}: {run['seconds']:.2f} s, {size / 1e6 / run['seconds']:.1f} MB/s, "
            f"peak +{run['peak_kib'] / 1024:.0f} MiB"
        )
    seconds = statistics.median(r["seconds"] for r in runs)
    peak = statistics.median(r["peak_kib"] for r in runs) * 1024
    return size / 1e6 / seconds, peak / size


def main(argv: list[str] | None = None) -> int:
    """Generate the scene, load it ``--runs`` times and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--megabytes", type=float, default=100.0)
    parser.add_argument("--curves", type=int, default=20_000)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument(
        "--profile", action="store_true", help="also print a cProfile of one load (top 15)"
    )
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="curveview-bench-") as tmp:
        path = Path(tmp) / "bench.ma"
        keys = write_scene(path, args.megabytes, args.curves)
        size = path.stat().st_size
        print(
            f"scene: {size / 1e6:.1f} MB, {args.curves} animCurves, {keys} keys ({size / keys:.1f} bytes a key)"
        )
        runs = [run_once(path) for _ in range(args.runs)]
        parser_runs = [run_once(path, "arrays") for _ in range(args.runs)]
        profile = profile_once(path) if args.profile else ""
    for run in runs + parser_runs:
        if run["curves"] != args.curves or run["keys"] != keys:
            print("error: the loaded document does not have the generated curves and keys")
            return 1
    speed, ratio = _report("curveview.load", runs, size)
    parse_speed, parse_ratio = _report("maya_ascii.read_arrays", parser_runs, size)
    print(
        f"curveview.load: median {speed:.1f} MB/s (target >= 50), "
        f"peak memory {ratio:.2f}x the file size (target < 5)"
    )
    print(
        f"parser alone (read_arrays, no MayaKey objects): median {parse_speed:.1f} MB/s, "
        f"peak memory {parse_ratio:.2f}x the file size"
    )
    if profile:
        print(profile)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
