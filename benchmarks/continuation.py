"""Benchmark: continuation and bifurcation analysis.

    python benchmarks/continuation.py

Prints the median time of a 200-point branch with Floquet multipliers (warm numba
cache), of the two-parameter transition curve of Fig. 3(a) from omega = 20 to 1, the
transition values of the three methods for the Fig. 4 settings, and the error of the
N-harmonic balance of Eq. 4 against shooting as harmonics are added.
"""

import numpy as np
from timing import median_time

from swimcore import Params, find_orbit
from swimcore.approximations.harmonic import transition_asymptotic, transition_hb
from swimcore.approximations.hbnum import harmonic_balance_orbit
from swimcore.bifurcations.branches import continue_branch, transition_numeric
from swimcore.bifurcations.curves import transition_curve


def main():
    continue_branch(Params(0.5, 0.1, 2.0), "beta", 0.6, "backward")  # warm up
    t, b = median_time(
        lambda: continue_branch(
            Params(0.5, 0.1, 2.0), "beta", 5.0, "backward", step_max=0.02, max_points=200
        ),
        5,
    )
    print(
        f"200-point branch (beta 0.5 -> 5, gamma 0.1, omega 2) with multipliers: "
        f"{t:.3f} s for {len(b)} points ({t / len(b) * 1e3:.2f} ms/point)"
    )
    t, c = median_time(
        lambda: transition_curve(Params(1.0, 0.1, 20.0), "beta", "omega", 1.0, criticality=False), 3
    )
    print(
        f"Fig. 3(a) transition curve, omega 20 -> 1 by pseudo-arclength: {t:.2f} s for "
        f"{len(c.points)} points ({c.stop_reason})"
    )
    print("\ntransition of the backward orbit, three methods:")
    print(f"  {'setting':28} {'numeric':>14} {'hb (Eq. 15)':>14} {'asymptotic':>14}")
    for label, p, vary, near in (
        ("beta  (omega 2, gamma 0.1)", Params(1, 0.1, 2), "beta", 0.9),
        ("gamma (beta 1, omega 10)", Params(1, 0.07, 10), "gamma", 0.07),
        ("omega (beta 1, gamma 0.06)", Params(1, 0.06, 12), "omega", 12),
    ):
        num = transition_numeric(p, vary, near)["value"]
        hb = transition_hb(p, vary, num)[0]
        asym = transition_asymptotic(p, vary, num)[0]
        print(
            f"  {label:28} {num:14.10f} {hb:14.10f} {asym:14.10f}   "
            f"(hb {100 * (hb / num - 1):+.2f} %, asymptotic {100 * (asym / num - 1):+.2f} %)"
        )
    print("\nN-harmonic balance of Eq. 4 against shooting, max |z0 error|:")
    cases = (
        ("beta 0.95, gamma 0.1, omega 2", Params(0.95, 0.1, 2.0)),
        ("beta 10, gamma 1, omega 10", Params(10.0, 1.0, 10.0)),
    )
    print(f"  {'N':>3} " + " ".join(f"{c[0]:>30}" for c in cases))
    refs = [find_orbit(p, "backward", rtol=1e-13, atol=1e-15, tol=1e-12).z0 for _, p in cases]
    for n in (1, 3, 5, 7, 9, 13, 17, 25, 33):
        errs = [np.abs(harmonic_balance_orbit(p, n).z0 - z).max() for (_, p), z in zip(cases, refs)]
        print(f"  {n:3d} " + " ".join(f"{e:30.2e}" for e in errs))


if __name__ == "__main__":
    main()
