"""Benchmark: start-up times.

    python benchmarks/startup.py [--repeats N] [--cold-repeats N] [--reproduce]
                                 [--compare CHECKOUT]

Each in a fresh process: ``import swimcore`` (warm), a one-orbit script cold (empty
``NUMBA_CACHE_DIR``: every kernel compiled) and warm (the cache it left), and with
``--reproduce`` also ``python -m swimcore reproduce --quick`` cold (an empty cache of its
own) and warm.  With
``--compare`` the same for another checkout (e.g. a ``git worktree`` of an older commit)
in the same run, alternating, so that the ratios compare like with like on a shared
machine.  Warm figures are medians of ``--repeats``, cold ones of ``--cold-repeats``.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ONE_ORBIT = (
    "import swimcore; o = swimcore.find_orbit(swimcore.Params(10, 1, 10), "
    "branch='backward'); assert o.converged"
)


def timed(args, env, cwd=None):
    t0 = time.perf_counter()
    subprocess.run(
        args, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    return time.perf_counter() - t0


def measure(trees, repeats, reproduce, cold_repeats=1):
    """{measurement: [seconds per tree]}, the trees alternating within each measurement."""
    out = {}
    with tempfile.TemporaryDirectory() as root:
        envs, works = [], []
        for i, (_, checkout) in enumerate(trees):
            cache, work = os.path.join(root, f"cache{i}"), os.path.join(root, f"work{i}")
            os.makedirs(work)
            envs.append({**os.environ, "NUMBA_CACHE_DIR": cache, "PYTHONPATH": checkout})
            works.append(work)
        # run outside any checkout: with -c the current folder comes first on sys.path
        orbit = [sys.executable, "-c", ONE_ORBIT]
        cold = [[] for _ in trees]
        for _ in range(cold_repeats):  # each in an empty cache; the last one stays
            for i, env in enumerate(envs):
                shutil.rmtree(env["NUMBA_CACHE_DIR"], ignore_errors=True)
                cold[i].append(timed(orbit, env, works[i]))
        out["one orbit, cold"] = [statistics.median(c) for c in cold]
        warm = [[] for _ in trees]
        imp = [[] for _ in trees]
        for _ in range(repeats):
            for i, env in enumerate(envs):
                warm[i].append(timed(orbit, env, works[i]))
                imp[i].append(timed([sys.executable, "-c", "import swimcore"], env, works[i]))
        out["one orbit, warm"] = [statistics.median(w) for w in warm]
        out["import swimcore, warm"] = [statistics.median(w) for w in imp]
        if reproduce:  # cold: a cache of its own, not the one the orbits filled
            cmd = [sys.executable, "-m", "swimcore", "reproduce", "--quick", "--out", "q"]
            fresh = [
                {**env, "NUMBA_CACHE_DIR": env["NUMBA_CACHE_DIR"] + "-reproduce"} for env in envs
            ]
            for label in ("reproduce --quick, cold", "reproduce --quick, warm"):
                out[label] = [timed(cmd, env, w) for env, w in zip(fresh, works)]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument(
        "--cold-repeats", type=int, default=1, help="cold one-orbit runs per checkout (median)"
    )
    ap.add_argument("--reproduce", action="store_true")
    ap.add_argument("--compare", default=None, help="another checkout to time beside this one")
    args = ap.parse_args(argv)
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    trees = [("this checkout", here)] + ([("compared", args.compare)] if args.compare else [])
    results = measure(trees, args.repeats, args.reproduce, args.cold_repeats)
    print(
        f"{'':26}"
        + "".join(f"{name:>16}" for name, _ in trees)
        + ("        ratio" if args.compare else "")
    )
    for k, vals in results.items():
        ratio = f"   {vals[0] / vals[1]:8.2f}" if args.compare else ""
        print(f"{k:26}" + "".join(f"{v:14.2f} s" for v in vals) + ratio)


if __name__ == "__main__":
    main()
