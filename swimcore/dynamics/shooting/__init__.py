"""Single and multiple shooting for periodic orbits (Section 3.1).

The shooting interval is tau = T/2 for symmetric orbits, z(T/2) = S z(0) with
S(theta, phi) = (2c - theta, -phi) (docs/design.md, 'Symmetry'), and tau = T for any
orbit, z(T) = z(0).  It is cut at the nodes t_k = s_k tau, 0 = s_0 < ... < s_K = 1 (a
``Mesh``); the unknowns are the states z_k at the nodes and the conditions are

    r_k     = phi(t_{k+1}; t_k, z_k) - z_{k+1}      k = 0 .. K-2
    r_{K-1} = phi(tau; t_{K-1}, z_{K-1}) - S z_0    (symmetric;  z_0 when periodic)

whose Jacobian is block-bidiagonal (M_k on the diagonal, -I above it) plus one corner
block (+I symmetric, since dS = -I; -I periodic).  K = 1 is single shooting, the fast
path wherever the orbit is mild; where the monodromy grows (an unstable orbit over a long
period), the nodes are placed so that no segment's monodromy grows by more than
``GROWTH_TARGET``, which keeps each segment's error near the integration tolerance
instead of rtol times the spectral radius; where it decays (a strongly stable orbit over
a long period), so that none decays by more than ``DECAY_TARGET``, far from underflow.  The linear
system is solved in O(K) by
orthogonal (Householder) elimination of one block column at a time (``solve_cyclic``).

The parts: ``segments`` (mesh, segment flows, residual, Jacobian, growth), ``kernel`` (the
compiled Newton iteration and the block solver), ``mesh`` (node placement); ``solve`` here
puts them together.  The names other modules use are exported here.
"""

import math

import numpy as np

from .kernel import ShootingResult, newton, newton_python, single_orbit, solve_cyclic
from .mesh import mesh_for_growth, remesh, sample_nodes
from .segments import (
    DECAY_TARGET,
    GROWTH_MAX,
    GROWTH_TARGET,
    SINGLE,
    IntegrationError,
    Mesh,
    Segments,
    corner,
    dense_jacobian,
    evaluate,
    evaluate_segment,
    node_times,
    noise_floor,
    residual,
    strain,
    symmetry,
)

__all__ = [
    "DECAY_TARGET",
    "GROWTH_MAX",
    "GROWTH_TARGET",
    "SINGLE",
    "IntegrationError",
    "Mesh",
    "Segments",
    "ShootingResult",
    "corner",
    "dense_jacobian",
    "evaluate",
    "evaluate_segment",
    "mesh_for_growth",
    "newton",
    "newton_python",
    "node_times",
    "noise_floor",
    "remesh",
    "residual",
    "sample_nodes",
    "settled",
    "single_orbit",
    "solve",
    "solve_cyclic",
    "strain",
    "symmetry",
]


def settled(res, strain):
    """Whether a shooting result needs no other mesh: converged, no segment growing by more
    than GROWTH_MAX (``strain``, its log, the result's ``segments.strain()``)."""
    return res.converged and strain <= math.log(GROWTH_MAX)


def solve(
    params,
    nodes,
    kind,
    center,
    mesh=None,
    auto=True,
    tol=None,
    max_iter=30,
    rtol=1e-11,
    atol=1e-13,
    max_steps=200_000,
    max_remesh=4,
    first=None,
):
    """Shooting from ``nodes`` on ``mesh`` (by default uniform, K = len(nodes): one node
    is single shooting).  With ``auto`` the mesh follows the growth of the monodromy:
    where Newton fails, or converges with a segment that grows by more than GROWTH_MAX
    (or decays by the weighted equivalent, ``strain``: its monodromy near underflow),
    the nodes are re-placed (``mesh_for_growth``) and Newton runs again.
    ``first``: the outcome of ``newton`` from ``nodes`` on ``mesh`` where the caller has
    it (a ShootingResult, or the IntegrationError it raised), not computed again.
    Raises IntegrationError only when no mesh allows an evaluation."""
    integ = {"tol": tol, "max_iter": max_iter, "rtol": rtol, "atol": atol, "max_steps": max_steps}
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    mesh = (
        mesh
        if mesh is not None
        else (SINGLE if nodes.shape[0] == 1 else Mesh.uniform(nodes.shape[0]))
    )
    first_error = None
    try:
        if isinstance(first, IntegrationError):
            raise first
        res = first if first is not None else newton(params, nodes, kind, center, mesh, **integ)
    except IntegrationError as exc:
        if not auto:
            raise
        res, first_error = None, str(exc)
    if not auto:
        return res
    nfev = 0 if res is None else res.nfev
    for _ in range(max_remesh):
        if res is not None and settled(res, res.segments.strain()):
            break
        if res is not None and (res.converged or res.mesh.K > 1):
            base_nodes, base_mesh = res.nodes, res.mesh
        else:  # the guess held at every node of a fine mesh
            base_mesh = Mesh.uniform(64)
            base_nodes = nodes[
                np.minimum(
                    np.searchsorted(mesh.fractions, base_mesh.fractions[:-1], side="right") - 1,
                    mesh.K - 1,
                )
            ]
        try:
            new_mesh, new_nodes = mesh_for_growth(
                params, base_nodes, kind, base_mesh, rtol, atol, max_steps
            )
            if res is not None and new_mesh == res.mesh:
                break
            res = newton(params, new_nodes, kind, center, new_mesh, **integ)
        except IntegrationError:
            break
        nfev += res.nfev
    if res is None:
        raise IntegrationError(f"{first_error}; multiple shooting from the guess failed too")
    res.nfev = nfev
    return res
