"""The bench's clock: the median wall time of repeated calls."""

from __future__ import annotations

import time

import numpy as np


def median_time(fn, repeats: int) -> float:
    """The median of ``repeats`` timings of ``fn()`` (s): robust to a noisy machine."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))
