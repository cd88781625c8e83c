"""Benchmark: the 256 x 256 basin grid of Fig. 2(c) (issue 5).

    python benchmarks/basins.py [--grid N] [--repeats R]

Prints the median wall time (warm numba cache, both cores), the cost per trajectory
and the mean number of periods followed.
"""
import argparse
import statistics
import time

import numba

from swimcore import Params
from swimcore.basins import basins


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    p = Params(10.0, 1.0, 10.0)
    basins(p, 8, progress=False)                                   # compile / load the cache
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        b = basins(p, args.grid, progress=False)
        times.append(time.perf_counter() - t0)
    t = statistics.median(times)
    n = args.grid ** 2
    print(f"{args.grid} x {args.grid} basin grid at (beta, gamma, omega) = (10, 1, 10) on "
          f"{numba.get_num_threads()} threads: median {t:.2f} s ({t / n * 1e6:.0f} us per "
          f"trajectory wall, {t / n * numba.get_num_threads() * 1e6:.0f} us per trajectory and "
          f"core), {b.periods.mean():.2f} periods on average; fractions {b.fractions()}")


if __name__ == "__main__":
    main()
