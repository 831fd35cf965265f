"""Evaluation speed: samples per second for a 100-key curve at 1,000,000 sorted frames.

Prints the median of 5 runs for weighted and non-weighted curves, Maya and
Houdini, single-threaded numpy.  Targets (issue "Core"): >= 10 M samples/s
weighted, >= 40 M samples/s non-weighted.

Run: ``python benchmarks/bench_eval.py``
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import curveview as cv

N_KEYS = 100
N_SAMPLES = 1_000_000
RUNS = 5


def make_curve(weighted: bool, seed: int = 7) -> cv.MayaCurve:
    rng = np.random.default_rng(seed)
    frames = np.cumsum(rng.uniform(2.0, 12.0, N_KEYS))
    values = rng.uniform(-10, 10, N_KEYS)
    keys = []
    for frame, value in zip(frames, values, strict=True):
        angle_in, angle_out = rng.uniform(-60, 60, 2)
        keys.append(
            cv.MayaKey(
                frame,
                value,
                "fixed",
                "fixed",
                angle_in,
                rng.uniform(0.5, 2.5),
                angle_out,
                rng.uniform(0.5, 2.5),
            )
        )
    return cv.MayaCurve(keys, fps=24.0, weighted=weighted)


def median_rate(evaluate, frames: np.ndarray) -> float:  # type: ignore[no-untyped-def]
    evaluate(frames[:1000])  # warm caches (span polynomials)
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        evaluate(frames)
        times.append(time.perf_counter() - start)
    return N_SAMPLES / statistics.median(times)


def main() -> None:
    print(f"{N_KEYS}-key curve, {N_SAMPLES:,} sorted samples, median of {RUNS} runs")
    for weighted in (True, False):
        curve = make_curve(weighted)
        frames = np.linspace(curve.frames[0], curve.frames[-1], N_SAMPLES)
        channel = cv.to_houdini(curve)
        maya_rate = median_rate(curve.evaluate, frames)
        houdini_rate = median_rate(channel.evaluate, frames)
        label = "weighted    " if weighted else "non-weighted"
        print(
            f"  {label}  Maya {maya_rate / 1e6:7.1f} M samples/s   Houdini {houdini_rate / 1e6:7.1f} M samples/s"
        )


if __name__ == "__main__":
    main()
