"""Benchmark: the stability atlas.

    python benchmarks/atlas.py [--grid NB NO] [--scaling-grid NB NO] [--repeats R] [--dask]
    python benchmarks/atlas.py --compare CHECKOUT [--grid NB NO] [--repeats R]

Times the NB x NO (default 200 x 200) atlas at gamma = 0.1, beta in [0.5, 6], omega in
[0.5, 20] on all local cores (median of R runs, wall clock, warm numba cache) with the
converged fractions of both orbits, then the scaling from 1 to 2 local worker processes
on the scaling grid (default the same grid; goal 1.8x), and with --dask the same atlas on
a dask LocalCluster of 2 processes.  Each run's CPU seconds inside the tiles are printed
too: on a machine shared with other work the wall clock follows the load, the ratio of
CPU seconds to wall seconds shows how much of both cores the run had.

With ``--compare`` (e.g. a ``git worktree`` of the previous commit), the same atlas by this
checkout and by the other one, each in a fresh process on all local cores, alternating
within each of R rounds (so that the load falls on both alike): the medians, their ratio
(goal: at most 0.5) and the largest difference between the two datasets (goal: 1e-10).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from swimcore.maps.atlas import atlas

WINDOW = dict(gamma=0.1, beta=(0.5, 6.0), omega=(0.5, 20.0))


def _cpu(ds):
    """CPU seconds of each worker process, and the speed-up they bound: the total over
    the largest (what the run would take on free cores, start-up aside)."""
    w = [float(v) for v in np.atleast_1d(ds.attrs["worker_cpu_seconds"])]
    return (
        f"{' + '.join(f'{v:.1f}' for v in w)} s by worker, bound {sum(w) / max(w):.2f}x "
        f"on free cores"
    )


def timed(grid, workers=None, scheduler=None):
    t0 = time.perf_counter()
    ds = atlas(**WINDOW, grid=grid, workers=workers, scheduler=scheduler, progress=False)
    wall = time.perf_counter() - t0
    return wall, ds


#: one atlas in a fresh process of a checkout: warm its numba cache, then time the atlas
#: and write it (argv: the window as JSON, the grid, the .nc file)
CHILD = (
    "import json, sys, time; from swimcore.maps.atlas import atlas; "
    "w = json.loads(sys.argv[1]); g = tuple(json.loads(sys.argv[2])); "
    "atlas(**w, grid=(4, 4), workers=0, progress=False); t0 = time.perf_counter(); "
    "ds = atlas(**w, grid=g, progress=False); print(time.perf_counter() - t0); "
    "ds.to_netcdf(sys.argv[3], engine='scipy')"
)


def largest_difference(a, b):
    """max |a - b| over the float variables (inf where their NaNs differ or an integer or
    boolean variable differs)."""
    worst = 0.0
    for name in a.data_vars:
        x, y = a[name].values, b[name].values
        if x.dtype.kind != "f":
            worst = max(worst, 0.0 if np.array_equal(x, y) else np.inf)
        elif not np.array_equal(np.isnan(x), np.isnan(y)):
            worst = np.inf
        elif (~np.isnan(x)).any():
            worst = max(worst, float(np.max(np.abs(x[~np.isnan(x)] - y[~np.isnan(y)]))))
    return worst


def compare(other, grid, repeats):
    import xarray as xr

    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    trees = {"this checkout": here, "compared": os.path.abspath(other)}
    walls = {k: [] for k in trees}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeats):
            for k, tree in trees.items():
                out = os.path.join(tmp, f"{k.replace(' ', '_')}.nc")
                res = subprocess.run(
                    [sys.executable, "-c", CHILD, json.dumps(WINDOW), json.dumps(list(grid)), out],
                    env={**os.environ, "PYTHONPATH": tree},
                    cwd=tmp,
                    check=True,
                    capture_output=True,
                    text=True,
                )
                walls[k].append(float(res.stdout.split()[-1]))
                print(
                    f"  round {r + 1}, {k}: {walls[k][-1]:.1f} s (load average "
                    f"{os.getloadavg()[0]:.2f})"
                )
        with (
            xr.open_dataset(os.path.join(tmp, "this_checkout.nc")) as a,
            xr.open_dataset(os.path.join(tmp, "compared.nc")) as b,
        ):
            diff = largest_difference(a.load(), b.load())
    m = {k: statistics.median(v) for k, v in walls.items()}
    print(
        f"{grid[0]} x {grid[1]} atlas at gamma = 0.1, all cores, median of {repeats}: this "
        f"checkout {m['this checkout']:.1f} s, compared {m['compared']:.1f} s, ratio "
        f"{m['this checkout'] / m['compared']:.2f} (goal: at most 0.5); paired ratios "
        f"{', '.join(f'{a / b:.2f}' for a, b in zip(walls['this checkout'], walls['compared']))}"
        f"; largest difference of the datasets {diff:.1e} (goal: 1e-10)"
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, nargs=2, default=(200, 200))
    ap.add_argument("--scaling-grid", type=int, nargs=2, default=None)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dask", action="store_true", help="also time a LocalCluster")
    ap.add_argument(
        "--compare",
        default=None,
        help="another checkout: time its atlas beside this one's, nothing else",
    )
    args = ap.parse_args(argv)
    grid = tuple(args.grid)
    if args.compare:
        return compare(args.compare, grid, args.repeats)
    sgrid = tuple(args.scaling_grid) if args.scaling_grid else grid
    print(f"{os.cpu_count()} cores; load average before: {os.getloadavg()[0]:.2f}")
    atlas(**WINDOW, grid=(4, 4), workers=0, progress=False)  # numba cache
    walls = []
    for _ in range(args.repeats):
        wall, ds = timed(grid)
        walls.append(wall)
        print(
            f"  {grid[0]} x {grid[1]} atlas, all cores: {wall:.1f} s "
            f"(forward converged {100 * ds.attrs['forward_converged_fraction']:.2f} %, "
            f"backward {100 * ds.attrs['backward_converged_fraction']:.2f} %, "
            f"{ds.attrs['solves']} solves, {ds.attrs['cold_starts']} cold; "
            f"{ds.attrs['tile_seconds']:.0f} s inside the tiles, CPU "
            f"{_cpu(ds)}; "
            f"load average {os.getloadavg()[0]:.2f})"
        )
    print(
        f"{grid[0]} x {grid[1]} atlas at gamma = 0.1: median {statistics.median(walls):.1f} s "
        f"over {len(walls)} runs ({statistics.median(walls) / (grid[0] * grid[1]) * 1e3:.2f} "
        f"ms per grid point, both orbits)"
    )
    one, two = [], []
    for _ in range(args.repeats):
        w1, d1 = timed(sgrid, workers=1)
        w2, d2 = timed(sgrid, workers=2)
        one.append(w1)
        two.append(w2)
        print(
            f"  {sgrid[0]} x {sgrid[1]}: 1 worker {w1:.1f} s (CPU {_cpu(d1)}), "
            f"2 workers {w2:.1f} s (CPU {_cpu(d2)}; load average {os.getloadavg()[0]:.2f})"
        )
    m1, m2 = statistics.median(one), statistics.median(two)
    print(
        f"scaling 1 -> 2 local workers on {sgrid[0]} x {sgrid[1]}: {m1:.1f} s -> {m2:.1f} s, "
        f"{m1 / m2:.2f}x (median of {len(one)}; goal 1.8x); paired ratios "
        f"{', '.join(f'{a / b:.2f}' for a, b in zip(one, two))}"
    )
    if args.dask:
        from distributed import Client, LocalCluster

        with (
            LocalCluster(
                n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
            ) as c,
            Client(c),
        ):
            timed(sgrid, scheduler=c.scheduler_address)  # workers' numba cache
            w = [timed(sgrid, scheduler=c.scheduler_address)[0] for _ in range(args.repeats)]
        print(
            f"{sgrid[0]} x {sgrid[1]} on a LocalCluster of 2 processes: median "
            f"{statistics.median(w):.1f} s"
        )


if __name__ == "__main__":
    main()
