"""The one timing helper of the benchmark scripts (run as `python benchmarks/NAME.py`, so
this folder is first on sys.path)."""
import statistics
import time


def median_time(fn, repeats):
    """(median wall time of ``repeats`` calls of fn, the last call's result)."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out
