"""Fig. 2: the forward, backward and asymmetric orbits at the paper's parameters, their
phase portraits, and the basins of (c) with the saddles' stable manifolds.
"""

import math
import time

import numpy as np

from ..bifurcations.asymmetric import switch_branches
from ..bifurcations.branches import continue_branch
from ..dynamics.orbits import find_orbit
from ..dynamics.simulate import simulate
from ..maps import manifolds
from ..maps.basins import basins
from ..model.params import Params
from . import figures as F
from .claims.rules import record_choice as _choice

#: Fig. 2(c)'s theta(0) window, 2 pi wide (theta is 2 pi-periodic): it starts at -0.5, in
#: the forward basin's interior at every phi(0), so that the backward basin lies whole
#: inside it (on [-pi, pi] it would be split across both edges); checked in the run
#: (data["basins"]["backward_on_theta_edges"])
BASIN_THETA = (-0.5, 2 * math.pi - 0.5)


def _orbit_track(params, z0, n=400):
    return simulate(params, z0, 1, samples_per_period=n)


def fig2(out, cfg, data):
    pa, pb = Params(1.1, 1.0, 2.5), Params(10.0, 1.0, 10.0)
    fa, ba = find_orbit(pa, "forward"), find_orbit(pa, "backward")
    fb, bb = find_orbit(pb, "forward"), find_orbit(pb, "backward")
    F.save(
        F.orbit_plane(
            [
                (_orbit_track(pa, fa.z0), 0.0, F.RED, "-", "forward (stable)"),
                (_orbit_track(pa, ba.z0), math.pi, F.BLUE, "--", "backward (unstable)"),
            ],
            r"Fig. 2(a): $\omega=2.5$, $\gamma=1$, $\beta=1.1$",
        ),
        out,
        "fig2a",
    )
    # the asymmetric orbits of Fig. 2(b): from the pitchfork of the backward branch in beta
    sym = continue_branch(pb.replace(beta=1.0), "beta", 10.0, "backward")
    pf = next(s for s in sym.special_points if s["type"] == "pitchfork")
    asym = switch_branches(sym, pf, to=(1.0, 10.0))[:2]
    tracks = [
        (_orbit_track(pb, fb.z0), 0.0, F.RED, "-", "forward (stable)"),
        (_orbit_track(pb, bb.z0), math.pi, F.BLUE, "-", "backward (stable)"),
    ]
    asym_orbits = []
    for i, br in enumerate(asym):
        o = find_orbit(pb, "backward", guess=br.z0[-1], method="periodic")
        asym_orbits.append(o)
        tracks.append(
            (
                _orbit_track(pb, o.z0),
                math.pi,
                F.PURPLE,
                "--",
                "asymmetric (unstable)" if i == 0 else None,
            )
        )
    F.save(F.orbit_plane(tracks, r"Fig. 2(b): $\omega=10$, $\gamma=1$, $\beta=10$"), out, "fig2b")
    data["fig2"] = {
        "a": {"forward": fa.to_dict(), "backward": ba.to_dict()},
        "b": {
            "forward": fb.to_dict(),
            "backward": bb.to_dict(),
            "asymmetric": [o.to_dict() for o in asym_orbits],
            "pitchfork_beta": pf["value"],
        },
    }
    t0 = time.perf_counter()
    b = basins(pb, cfg["basin_grid"], theta_range=BASIN_THETA, progress=False)
    elapsed = time.perf_counter() - t0
    window = {
        "theta": [float(b.theta[0]), float(b.theta[-1])],
        "phi": [float(b.phi[0]), float(b.phi[-1])],
    }
    # every fixed point of F in the window (the two stable orbits, the saddles: the
    # asymmetric orbits of Fig. 2(b) and any other), and the saddles' stable manifolds,
    # grown to one grid cell's spacing
    fps = manifolds.fixed_points(
        pb, window["theta"], window["phi"], seeds=[o.z0 for o in asym_orbits]
    )
    saddles = [o for o in fps if manifolds.is_saddle(o)]
    cell = (window["theta"][1] - window["theta"][0]) / (cfg["basin_grid"] - 1)
    sides = [
        side for o in saddles for side in manifolds.stable_manifold(pb, o, cell, window["phi"])
    ]
    points = np.vstack([pts for pts, _ in sides] + [np.zeros((0, 2))])
    on_boundary = manifolds.manifold_on_boundary_fraction(b, points)
    near = manifolds.boundary_near_manifold_fraction(b, points)
    grid = cfg["basin_grid"]
    F.save(
        F.basin_map(
            b,
            [(n, z, _orbit_track(pb, z)) for n, z in zip(b.attractor_names, b.attractors)],
            rf"Fig. 2(c): basins at $\beta=10$, $\gamma=1$, $\omega=10$; "
            rf"$\theta(0) \in [{BASIN_THETA[0]:g}, {BASIN_THETA[0]:g} + 2\pi]$, "
            rf"$\phi(0) \in [-\pi, \pi]$, {grid} $\times$ {grid} grid",
            [(o.z0, _orbit_track(pb, o.z0)) for o in saddles],
            [pts for pts, _ in sides],
        ),
        out,
        "fig2c",
    )
    unknown = [o for o in fps if not o.stable and not manifolds.is_saddle(o)]
    data["fig2"]["saddles"] = [o.to_dict() for o in saddles]
    data["fig2"]["fixed_points"] = [o.to_dict() for o in fps]
    data["basins"] = {
        **b.to_dict(),
        "seconds": elapsed,
        "window": window,
        "manifold_on_boundary_fraction": on_boundary,
        "boundary_near_manifold_fraction": near,
        "manifold_points": len(points),
        "manifold_stops": [stop for _, stop in sides],
        "other_unstable_orbits": len(unknown),
    }
    lab = np.asarray(b.labels)
    back = b.attractor_names.index("backward") if "backward" in b.attractor_names else None
    # labels[i, j]: phi[i], theta[j]; the theta edges are the first and last columns
    edges = 0 if back is None else int((lab[:, [0, -1]] == back).sum())
    data["basins"]["backward_on_theta_edges"] = edges
    _choice(
        data,
        "Fig. 2(c) window and grid",
        f"theta(0) in [{BASIN_THETA[0]:g}, {BASIN_THETA[0]:g} + 2 pi], phi(0) in [-pi, pi], "
        f"{grid} x {grid} grid",
        "theta is 2 pi-periodic, so a window 2 pi wide holds every orientation once; it "
        "starts at theta = -0.5, inside the forward basin at every phi, so that the "
        f"backward basin is whole inside it ({edges} backward grid points on its theta "
        "edges; on [-pi, pi] the basin was split across both); phi in [-pi, pi], the "
        "joint's whole range to folding back on itself",
    )
    _choice(
        data,
        "Fig. 2(c) capture",
        "a trajectory is labelled by the stable orbit it reaches: within 1e-3 of it, or "
        "inside its linear capture region (the Lyapunov ellipse of its monodromy, checked "
        "on rings of points at rtol 1e-10), at most 200 periods (basins.py)",
        "the labels equal those of a tight-tolerance run (basins.py) in fewer periods",
    )
    _choice(
        data,
        "Fig. 2(c) orbits drawn",
        f"the fixed points of F found by Newton (full-period shooting) from a 16 x 12 grid "
        f"of starts in the window and from the asymmetric orbits of Fig. 2(b): "
        f"{len(fps)} ({len(fps) - len(saddles) - len(unknown)} stable, {len(saddles)} "
        f"saddles, {len(unknown)} other)",
        "period-1 orbits only (period-k orbits are not "
        "searched); every saddle's stable manifold is drawn",
    )
    _choice(
        data,
        "Fig. 2(c) stable manifolds",
        "each side grown from z* + s v_s by one backward period (F^-1, scipy solve_ivp "
        "DOP853, rtol 1e-10) until it leaves the window in phi, points at most one grid "
        f"cell ({cell:.4f} rad) apart",
        "F^-1 stretches W^s by 1/|lambda_s| = "
        + ", ".join(f"{1 / min(abs(np.asarray(o.multipliers))):.0f}" for o in saddles)
        + " per period, so one period reaches across the window; swimcore's integrator "
        "runs forward only",
    )
    _choice(
        data,
        "manifold_on_boundary_fraction",
        "the share of the manifold points in the window whose nearest grid node and its 8 "
        "neighbours carry the labels of both attractors; boundary_near_manifold_fraction: "
        "the share of boundary nodes (a 4-neighbour with the other label) within 1.5 "
        "cells of a manifold point",
        "the stable manifolds of the saddles are the basin "
        "boundaries when both are near 1, to the grid's resolution",
    )
