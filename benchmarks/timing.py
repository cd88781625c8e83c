"""The one timing helper of the benchmark scripts (run as `python benchmarks/<name>.py`, so
this folder is first on sys.path)."""

import statistics
import time


def median_times(fns, repeats):
    """([median wall time of each fn], [its last result]) over ``repeats`` rounds, each
    round calling every fn once in turn: on a shared machine the load then falls on all
    of them alike, and their ratios hold."""
    times, out = [[] for _ in fns], [None] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            out[i] = fn()
            times[i].append(time.perf_counter() - t0)
    return [statistics.median(t) for t in times], out


def median_time(fn, repeats):
    """(median wall time of ``repeats`` calls of fn, the last call's result)."""
    (t,), (out,) = median_times([fn], repeats)
    return t, out
