"""Benchmark: the 256 x 256 basin grid of Fig. 2(c).

    python benchmarks/basins.py [--grid N] [--repeats R]

Prints, in one run, the median wall time (warm numba cache, all threads) of the grid with
the linear capture regions (the default) and without them (capture within 1e-3 of an
orbit only), the mean number of periods followed, whether their labels
agree, and the ratio of each to the time of 2e7 bare ``generated.model.rhs`` calls in a
numba loop (one thread; the issue's yardstick).  The machine may be shared: medians of
several rounds, each timing the three in turn, and the ratios are what to compare.
"""

import argparse

import numba
import numpy as np
from timing import median_times

from generated.model import rhs
from swimcore import Params
from swimcore.maps.basins import basins


@numba.njit(cache=False)
def _bare_rhs(n, beta, gamma, omega):
    """n evaluations of the right-hand side at n different states and times (varied, so
    that the compiler cannot hoist the trigonometric functions out of the loop)."""
    s, th, ph = 0.0, 0.3, 0.1
    for i in range(n):
        f = rhs(1e-4 * i, th, ph, beta, gamma, omega)
        th += 1e-9 * f[0]
        ph -= 1e-9 * f[1]
        s += f[0]
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    p = Params(10.0, 1.0, 10.0)
    basins(p, 8, progress=False)  # compile / load the cache
    basins(p, 8, progress=False, linear_capture=False)
    _bare_rhs(10, *p.as_tuple())
    (t_rhs, t_new, t_old), (_, b, b_old) = median_times(
        [
            lambda: _bare_rhs(20_000_000, *p.as_tuple()),
            lambda: basins(p, args.grid, progress=False),
            lambda: basins(p, args.grid, progress=False, linear_capture=False),
        ],
        args.repeats,
    )
    n = args.grid**2
    same = int(np.count_nonzero(b.labels != b_old.labels))
    print(
        f"{args.grid} x {args.grid} basin grid at (beta, gamma, omega) = (10, 1, 10) on "
        f"{numba.get_num_threads()} threads, medians of {args.repeats}:"
    )
    print(f"  2e7 bare rhs calls (1 thread): {t_rhs:.2f} s")
    for label, t, res in (
        ("linear capture regions", t_new, b),
        ("1e-3 ball only (before)", t_old, b_old),
    ):
        print(
            f"  {label:24}: {t:.2f} s ({t / n * 1e6:.1f} us per trajectory), "
            f"{res.periods.mean():.2f} periods on average, {t / t_rhs:.2f} x the bare calls"
        )
    print(f"  speed-up {t_old / t_new:.2f}x; labels that differ: {same}; fractions {b.fractions()}")


if __name__ == "__main__":
    main()
