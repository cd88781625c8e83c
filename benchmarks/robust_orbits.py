"""Benchmark: orbits where single shooting fails.

    python benchmarks/robust_orbits.py [--repeats N]

Prints the median time of
- the continuation of the backward orbit at beta 1, gamma 0.5 from omega = 2 down to
  0.05 (spectral radius up to e^100; multiple shooting with nodes re-placed as it grows);
- the gamma = 0.1 pitchfork curve from omega = 20 around the nose (omega ~ 0.73) and up
  the upper boundary to beta = 6;
- single against multiple shooting on a mild orbit (Fig. 2(b), backward): find_orbit's
  automatic choice, forced single shooting, and forced multiple shooting on 4 and 16
  segments, all from the same guess 0.02 away, with their ratios to the automatic one.
"""

import argparse
import math

import numpy as np
from timing import median_time

from swimcore import Params, find_orbit
from swimcore.bifurcations.branches import continue_branch
from swimcore.bifurcations.curves import transition_curve
from swimcore.dynamics import shooting


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    n = ap.parse_args().repeats

    continue_branch(Params(1.0, 0.5, 2.0), "omega", 1.5, "backward")  # compile
    t, b = median_time(lambda: continue_branch(Params(1.0, 0.5, 2.0), "omega", 0.05, "backward"), n)
    print(
        f"continuation omega 2 -> 0.05 (beta 1, gamma 0.5, backward): {t:.2f} s, "
        f"{len(b)} points ({b.stop_reason}); segments {b.segments.min()}..{b.segments.max()}, "
        f"log spectral radius at the end {b.log_spectral_radius[-1]:.6f}"
    )

    t, c = median_time(
        lambda: transition_curve(
            Params(1.0, 0.1, 20.0), "beta", "omega", 0.5, near=1.0, vary_range=(0.3, 6.0)
        ),
        n,
    )
    turns = [s for s in c.special_points if s["type"] == "turning point" and s["in"] == "omega"]
    print(
        f"pitchfork curve gamma 0.1 from omega 20 around the nose: {t:.2f} s, "
        f"{len(c.points)} points ({c.stop_reason}); nose at omega = "
        f"{turns[0]['omega']:.8f}, beta = {turns[0]['beta']:.8f}"
        if turns
        else f"pitchfork curve: {t:.2f} s, no nose found ({c.stop_reason})"
    )

    p = Params(10.0, 1.0, 10.0)
    exact = find_orbit(p, "backward")
    guess = exact.z0 + 0.02
    center = math.pi

    def forced(K):
        mesh = shooting.Mesh.uniform(K)
        nodes = shooting.sample_nodes(p, guess[None, :], "symmetric", shooting.SINGLE, mesh)
        return shooting.solve(p, nodes, "symmetric", center, mesh=mesh, auto=False)

    rows = [
        ("find_orbit (automatic choice)", lambda: find_orbit(p, "backward", guess=guess)),
        ("single shooting, forced", lambda: forced(1)),
        ("multiple shooting, 4 segments", lambda: forced(4)),
        ("multiple shooting, 16 segments", lambda: forced(16)),
    ]
    for _, fn in rows:
        fn()  # compile
    base = None
    print(
        f"\nmild orbit (Fig. 2(b) backward, spectral radius {exact.spectral_radius:.3g}), "
        f"guess 0.02 away, median of {max(n, 20)}:"
    )
    for label, fn in rows:
        t, out = median_time(fn, max(n, 20))
        base = base or t
        segs = (
            out.segments
            if hasattr(out, "segments") and isinstance(out.segments, int)
            else out.mesh.K
        )
        ok = out.converged
        print(
            f"  {label:32} {t * 1e3:8.3f} ms  ({segs} segment(s), converged {ok}) x{t / base:.2f}"
        )
    auto = find_orbit(p, "backward", guess=guess).shooting.nodes[0]
    diff = np.abs(forced(16).nodes[0] - auto).max()
    print(f"\nrelative z0 difference, 16 segments vs automatic: {diff:.1e}")


if __name__ == "__main__":
    main()
