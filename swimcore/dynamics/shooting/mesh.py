"""Placing the shooting nodes: a mesh whose segments' monodromies grow (or decay) by at most
the targets, the nodes sampled on a new mesh from an old one, and re-meshing as the
orbit's growth changes (continuation).
"""

import math

import numpy as np

from ..integrate import STATUS_MESSAGES, SUCCESS, run
from .segments import (
    GROWTH_MAX,
    GROWTH_TARGET,
    MAX_SEGMENTS,
    SINGLE,
    IntegrationError,
    Mesh,
    evaluate,
    node_times,
    strain,
)


def sample_nodes(params, nodes, kind, mesh, new_mesh, rtol=1e-11, atol=1e-13, max_steps=200_000):
    """States at the nodes of ``new_mesh``, each integrated from the latest node of
    ``mesh`` at or before it (short, mild pieces of trajectory)."""
    nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
    t_old = node_times(params, kind, mesh)
    t_new = node_times(params, kind, new_mesh)[:-1]
    out = np.empty((len(t_new), 2))
    for i, t in enumerate(t_new):
        k = int(np.searchsorted(t_old, t, side="right")) - 1
        k = min(max(k, 0), mesh.K - 1)
        if t - t_old[k] <= 1e-14 * max(1.0, t):
            out[i] = nodes[k]
            continue
        r = run(params, nodes[k], t, rtol=rtol, atol=atol, max_steps=max_steps, t0=t_old[k])
        if r["status"] != SUCCESS:
            raise IntegrationError(STATUS_MESSAGES[r["status"]])
        out[i] = r["y"][0:2]
    return out


def coarsen(fine, g):
    """The nodes of the mesh ``fine`` to keep so that each merged segment's growth, the sum
    of its fine segments' log strains ``g``, stays under GROWTH_TARGET: (indices, Mesh)."""
    keep, acc = [0], 0.0
    for k in range(1, fine.K):
        acc += g[k - 1]
        if acc + g[k] > math.log(GROWTH_TARGET):
            keep.append(k)
            acc = 0.0
    return keep, Mesh((*(fine.fractions[k] for k in keep), 1.0))


def mesh_for_growth(params, nodes, kind, mesh, rtol=1e-11, atol=1e-13, max_steps=200_000, probe=64):
    """A mesh whose segments each grow by about GROWTH_TARGET, and the states at its
    nodes, from the trajectory pieces through ``nodes`` on ``mesh``.

    The interval is cut into ``probe`` equal pieces (each integrated from the nearest
    earlier node), the growth log ||M|| of each is measured (``strain``: decay counts
    too, weighted), and consecutive pieces are merged while their summed growth stays
    below log GROWTH_TARGET.  A piece that grows by more than GROWTH_MAX (or decays by
    the weighted equivalent) makes the probe finer.
    """
    while True:
        fine = Mesh.uniform(probe)
        fine_nodes = sample_nodes(params, nodes, kind, mesh, fine, rtol, atol, max_steps)
        seg = evaluate(params, fine_nodes, kind, fine, rtol, atol, max_steps, need="monodromy")
        g = strain(seg.jacobians)
        if g.max() <= math.log(GROWTH_MAX) or probe >= MAX_SEGMENTS:
            break
        probe *= 4
    keep, new = coarsen(fine, g)
    if new.K > MAX_SEGMENTS:
        raise IntegrationError(
            f"the orbit needs {new.K} shooting segments, more than {MAX_SEGMENTS}"
        )
    return new, fine_nodes[keep]


#: continuation re-places the shooting nodes when a segment grows by more than this
#: (``strain``: or decays by the weighted equivalent)
REFINE_GROWTH = 5 * GROWTH_TARGET


def remesh(params, nodes, kind, seg, rtol=1e-11, atol=1e-13, max_steps=200_000):
    """A new (mesh, nodes) for a continued point whose evaluation is ``seg``, where a
    segment grows by more than REFINE_GROWTH or half as many segments would do (one
    segment: single shooting again); None where the mesh should stay."""
    mesh = seg.mesh
    g = strain(seg.jacobians)
    total = g.sum() / math.log(GROWTH_TARGET)
    needed = max(1, math.ceil(total)) if math.isfinite(total) else MAX_SEGMENTS
    refine = g.max() > math.log(REFINE_GROWTH)
    if not refine and not (mesh.K > 1 and 2 * needed <= mesh.K):
        return None
    if needed == 1 and not refine:
        return SINGLE, np.asarray(nodes, float).reshape(-1, 2)[:1]
    try:
        new, new_nodes = mesh_for_growth(params, nodes, kind, mesh, rtol, atol, max_steps)
    except IntegrationError:
        return None
    return None if new == mesh else (new, new_nodes)
