"""The asymmetric orbits born at a symmetry-breaking pitchfork of the symmetric orbit:
switching onto both branches, following each to where it rejoins the symmetric orbit (a
second pitchfork, solved on the extended system of curves.py) or to the range end, and
the pitchfork's criticality from the side they lie on.  For a model of the family with
the symmetry the same in N dimensions (ChainAsymmetricProblem, chain.ChainProblem's
full-period problem, in a field parameter or in one of the model's own).
"""

import math

import numpy as np

from ..common import validate
from ..dynamics import nlink, nshooting, shooting
from ..dynamics.nlink import as_model
from ..dynamics.orbits import CENTERS, find_orbit
from ..model.params import PARAM_INDEX, Params
from ..numerics.continuation import ContinuationResult, continuation, test_names
from .branches import Branch, ShootingProblem, _make_branch, _means
from .chain import ChainProblem, _integ, moved
from .normal_form import chain_pitchfork_coefficient, half_segments


class Asymmetry:
    """What an asymmetric branch's problem (a full-period shooting problem, with
    ``center``, ``side`` and ``theta_mean(lam, seg)``) adds to its base: it watches its
    asymmetry a0 = theta_mean - c, and the branch ends where a0 reaches zero, at the
    pitchfork where it rejoins the symmetric orbit (and not on that orbit, or on its own
    mirror image beyond)."""

    def asymmetry(self, lam, seg):
        return self.side * math.remainder(self.theta_mean(lam, seg) - self.center, 2 * math.pi)

    def test_functions(self, u, lam, seg):
        return np.append(super().test_functions(u, lam, seg), self.asymmetry(lam, seg))

    def stop(self, u, lam, seg):
        a = self.asymmetry(lam, seg)
        if a <= ASYMMETRY_FLOOR:
            return f"rejoined the symmetric orbit (asymmetry {a:.1e})"
        return None


class AsymmetricProblem(Asymmetry, ShootingProblem):
    """Full-period shooting for an asymmetric orbit (theta_mean = c +- a0) of the paper's
    model (Asymmetry)."""

    def __init__(self, params, vary, branch, side, rtol, atol, mesh):
        super().__init__(params, vary, "periodic", branch, rtol, atol, mesh)
        self.side = side
        self.test_names = (*self.test_names, "asymmetry")

    def theta_mean(self, lam, seg):
        return _means(seg, self.at(lam))[0]

    def rejoining_pitchfork(self, lam_asym, lam_sym):
        return _rejoining_pitchfork(self, lam_asym, lam_sym)


#: an asymmetry |theta_mean - c| below this is the symmetric orbit
ASYMMETRY_FLOOR = 1e-7


def _check_pitchfork(params, sp, branch, rtol, atol, tol=1e-6):
    """ValueError unless the symmetric orbit at ``sp`` has M_half with a multiplier +1."""
    try:
        nodes = np.asarray(sp["nodes"], float).reshape(-1, 2)
        mesh = shooting.Mesh(tuple(sp["mesh"]))
        seg = shooting.evaluate(params, nodes, "symmetric", mesh, rtol, atol)
        r = shooting.residual(seg, nodes, "symmetric", CENTERS[branch])
        vals = np.linalg.eigvals(seg.log_monodromy().matrix())
    except (KeyError, TypeError, ValueError, shooting.IntegrationError) as exc:
        raise ValueError(f"special_point is not a pitchfork of this branch ({exc})") from None
    if np.abs(r).max() > 1e-6 or np.min(np.abs(vals - 1.0)) > tol:
        raise ValueError(
            "special_point is not a pitchfork of this branch (no symmetric orbit "
            "with a half-period multiplier +1 there)"
        )


def _full_period_nodes(params, sp, branch, rtol, atol):
    """The symmetric orbit at a pitchfork on a full-period mesh with the direction in
    which the asymmetric orbits branch off (full_period)."""
    center = CENTERS[branch]
    nodes = np.asarray(sp["nodes"], float).reshape(-1, 2)
    half = shooting.Mesh(tuple(sp["mesh"]))
    seg = shooting.evaluate(params, nodes, "symmetric", half, rtol, atol)
    vals, vecs = np.linalg.eig(seg.log_monodromy().P)
    v = np.real(vecs[:, np.argmax(np.real(vals))])
    sym = np.array([shooting.symmetry(z, center) for z in nodes])
    return full_period(half, nodes, sym, seg.jacobians, v)


def full_period(half, nodes, sym, jacobians, v):
    """(mesh, nodes, directions) of the symmetric orbit on a full-period mesh: its
    half-period nodes z_k on ``half`` and S z_k (``sym``) half a period later, with the
    Floquet vector ``v`` of M_half for +1 carried to every node by the segments'
    ``jacobians`` (M_half v = v: the same directions in the second half)."""
    dirs = [v]
    for M in jacobians[:-1]:
        dirs.append(M @ dirs[-1])
    dirs = np.array(dirs) / np.linalg.norm(v)
    full = shooting.Mesh(
        tuple(0.5 * f for f in half.fractions[:-1]) + tuple(0.5 + 0.5 * f for f in half.fractions)
    )
    return full, np.vstack([nodes, sym]), np.vstack([dirs, dirs])


def switch_branches(
    branch,
    special_point,
    to=None,
    eps=0.02,
    step=0.02,
    max_points=300,
    rtol=1e-11,
    atol=1e-13,
    model=None,
):
    """The two asymmetric branches (theta_mean = c +- a0) born at a pitchfork of ``branch``.

    The asymmetric orbits are fixed points of the full-period map near z* + eps v, with v
    the eigenvector of M_half for the eigenvalue +1 (antisymmetric under S); each is
    corrected on the hyperplane through z* + eps v normal to v, then continued away from
    the pitchfork to the end of the parameter range on its side (``to``: a pair (lo, hi),
    by default the branch's own range), or to the pitchfork where it rejoins the symmetric
    orbit, whichever comes first (``stop_reason`` says which, and the rejoining
    pitchfork is the branch's last special point).  Returns (branch_plus, branch_minus,
    criticality): the pitchfork is subcritical when the asymmetric orbits lie on the side
    where the symmetric orbit is stable (where that side is unknown, the normal form's
    criticality where its coefficient decides, else "undecided"); the cubic normal-form
    coefficient of the pitchfork (normal_form.py), the method ("criticality_method") and
    whether the two agree ("criticality_agrees") are added to ``special_point``.  A
    branch of a model of the family (its ``model`` set) needs that Model as ``model``,
    and switches in N dimensions (_chain_switching; the rejoining pitchfork is not solved there).
    """
    from ..numerics.continuation import _correct

    width = branch.model["n_links"] if getattr(branch, "model", None) else 2
    validate.special_point("special_point", special_point, "pitchfork", width)
    eps, step = validate.positive("eps", eps), validate.positive("step", step)
    max_points = validate.max_points(max_points)
    to = None if to is None else validate.interval("to", to)
    rtol, atol = validate.tolerances(rtol, atol)
    if not isinstance(branch, Branch) or branch.kind != "symmetric":
        raise ValueError("branch must be a symmetric Branch from continue_branch")
    vary = branch.vary
    lam_star = special_point["value"]
    lo, hi = to if to is not None else (float(branch.values.min()), float(branch.values.max()))
    if not lo < lam_star < hi:
        raise ValueError(
            f"to = ({validate.show(lo)}, {validate.show(hi)}) must contain the "
            f"pitchfork at {vary} = {validate.show(lam_star)}"
        )
    if branch.model is not None:
        make, mesh, nodes, dirs, coefficient = _chain_switching(
            branch, special_point, model, rtol, atol
        )
    else:
        make, mesh, nodes, dirs, coefficient = _switching(branch, special_point, model, rtol, atol)
    w_star = np.append(nodes.ravel(), lam_star)
    d = np.append(dirs.ravel(), 0.0)
    out = []
    for sign, label in ((1, "asymmetric+"), (-1, "asymmetric-")):
        problem = make(mesh)
        res = _correct(problem, w_star + sign * eps * d, d, 1e-10, 12)
        if res is None:
            raise RuntimeError("branch switching failed: no asymmetric orbit near the pitchfork")
        w, (_, _, _, seg), _ = res
        problem.side = math.copysign(1.0, problem.asymmetry(w[-1], seg))
        end = hi if w[-1] > lam_star else lo
        # steps of at most 0.5: an asymmetric branch bends sharply where it rejoins, and
        # a longer step could land on the symmetric orbit or on the mirror branch
        result = continuation(
            problem,
            w[:-1],
            w[-1],
            end,
            step=step,
            max_points=max_points,
            tol=1e-10,
            seed=w - w_star,
            bounds=(lo, hi),
            step_max=min(0.5, max(0.05, abs(hi - lo) / 20)),
        )
        out.append(_asymmetric_branch(problem, result, label, w_star))
    # the sign of the +1 eigenvector is LAPACK's choice: "asymmetric+" is the branch
    # whose theta mean lies above the centre c (theta_mean = c + a0, a0 > 0)
    if min(len(out[0]), len(out[1])) > 1 and out[0].theta_mean[1] < out[1].theta_mean[1]:
        out[0].label, out[1].label = out[1].label, out[0].label
        out.reverse()
    side = "above" if out[0].values[1] > lam_star else "below"  # [0] is the pitchfork
    stable_side = special_point.get("stable_side", "neither")
    by_side = (
        "subcritical"
        if side == stable_side
        else ("supercritical" if stable_side != "neither" else "undecided")
    )
    nf = coefficient()
    special_point.update(nf)
    special_point.update(_combined(by_side, nf["normal_form_criticality"]))
    return out[0], out[1], special_point["criticality"]


def _combined(by_side, normal_form):
    """The criticality from the branches' side where it is known, else the normal form's
    where its coefficient decides (normal_form.DECIDED), else undecided; the method, and
    whether the two agree where both decide (None where either does not)."""
    known = ("subcritical", "supercritical")
    if by_side in known:
        crit, method = by_side, "asymmetric branches"
    elif normal_form in known:
        crit, method = normal_form, "normal form"
    else:
        crit, method = "undecided", None
    agree = by_side == normal_form if by_side in known and normal_form in known else None
    return {"criticality": crit, "criticality_method": method, "criticality_agrees": agree}


def _switching(branch, special_point, model, rtol, atol):
    """switch_branches' pieces for a branch of the paper's model: (the asymmetric
    problem on a mesh, the full-period mesh, nodes and directions, the normal-form
    coefficient)."""
    from .normal_form import pitchfork_coefficient

    if model is not None and not as_model(model).is_paper:
        raise validate.ArgumentError(
            "model", f"is {as_model(model).name!r}, not the branch's (the paper's model)"
        )
    params = Params(**{**branch.fixed, branch.vary: special_point["value"]})
    _check_pitchfork(params, special_point, branch.label, rtol, atol)
    mesh, nodes, dirs = _full_period_nodes(params, special_point, branch.label, rtol, atol)
    return (
        lambda mesh: AsymmetricProblem(params, branch.vary, branch.label, 1.0, rtol, atol, mesh),
        mesh,
        nodes,
        dirs,
        lambda: pitchfork_coefficient(params, special_point, branch.label),
    )


def _asymmetric_branch(problem, result, label, w_star):
    """The branch from the pitchfork it is born at (``w_star``, on the full-period mesh)
    to where its asymmetry vanishes.  Points at or past that (on the symmetric orbit, or
    on the mirror branch beyond) are dropped, and the pitchfork of the symmetric orbit
    where the branch rejoins it, solved on the extended system (orbit +
    det(M_half - I) = 0), ends the branch."""
    from ..numerics.continuation import RawPoint

    k = test_names(problem).index("asymmetry")
    mesh, problem.mesh = problem.mesh, result.points[0].info.mesh
    _, _, _, seg = problem.residual(w_star[:-1], w_star[-1])
    problem.mesh = mesh
    born = RawPoint(
        w_star[:-1],
        float(w_star[-1]),
        seg,
        problem.test_functions(w_star[:-1], w_star[-1], seg),
        np.zeros(w_star.size),
    )
    result.points = [born, *result.points]
    result.crossings = [c.__class__(c.name, c.index + 1, c.point) for c in result.crossings]
    pts = result.points
    cut = next((i for i, p in enumerate(pts[1:], 1) if p.tests[k] <= ASYMMETRY_FLOOR), None)
    if cut is None:
        b = _make_branch(problem, result, label)
        b.stable[0], b.stability[0] = False, "marginal"  # born at a pitchfork: multiplier 1
        return b
    pts = pts[:cut]
    crossings = [c for c in result.crossings if c.name != "asymmetry" and c.index < cut]
    end = problem.rejoining_pitchfork(pts[-1].lam, result.points[cut].lam)
    if end is None:
        reason = (
            f"reached the symmetric orbit between {problem.vary} = {pts[-1].lam:.10g} "
            f"and {result.points[cut].lam:.10g} (the pitchfork there was not solved)"
        )
    else:
        pts = [*pts, end]
        reason = f"rejoined the symmetric orbit at the pitchfork {problem.vary} = {end.lam:.10g}"
    b = _make_branch(
        problem, ContinuationResult(pts, crossings, reason, result.steps_rejected), label
    )
    # the end points are pitchforks: a multiplier is 1 there (neutral, not stable)
    b.stable[0], b.stability[0] = False, "marginal"
    if end is not None and len(b) == len(pts):
        b.stable[-1], b.stability[-1] = False, "marginal"
        b.special_points.append(
            {
                "type": "pitchfork",
                "value": end.lam,
                "index": len(pts) - 1,
                "z0": end.u[:2].tolist(),
                "vary": problem.vary,
                "rejoins": True,
            }
        )
    return b


def _rejoining_pitchfork(problem, lam_asym, lam_sym):
    """The pitchfork of the symmetric orbit between the last asymmetric point (at
    lam_asym) and the first one on the symmetric orbit, as a point of the full-period
    problem (u on its mesh), or None."""
    from ..numerics.continuation import RawPoint
    from .curves import CurveProblem

    over = next(n for n in PARAM_INDEX if n != problem.vary)
    for guess in (lam_asym, 0.5 * (lam_asym + lam_sym), lam_sym):
        p = problem.at(guess)
        o = find_orbit(p, problem.branch, **problem.integ)
        if not o.converged:
            continue
        sol = o.shooting
        cp = CurveProblem(
            p,
            problem.vary,
            over,
            problem.branch,
            "pitchfork",
            mesh=sol.mesh,
            criticality=False,
            **problem.integ,
        )
        got = cp.solve_point(np.append(sol.nodes.ravel(), guess), getattr(p, over))
        if got is None:
            continue
        u, seg_half = got
        lam = float(u[-1])
        # the branch meets the symmetric orbit at the extreme of a parabola in lam, so
        # the pitchfork need not lie between the two points: near them is enough
        if abs(lam - lam_asym) > max(2 * abs(lam_sym - lam_asym), 0.05 * abs(lam_asym)):
            continue
        sp = {"nodes": u[:-1].tolist(), "mesh": list(seg_half.mesh.fractions)}
        mesh, nodes, _ = _full_period_nodes(problem.at(lam), sp, problem.branch, **problem.integ)
        problem.mesh = mesh
        try:
            _r, _Ju, _Jl, seg = problem.residual(nodes.ravel(), lam)
        except shooting.IntegrationError:
            return None
        return RawPoint(
            nodes.ravel(),
            lam,
            seg,
            problem.test_functions(nodes.ravel(), lam, seg),
            np.zeros(nodes.size + 1),
        )
    return None


class ChainAsymmetricProblem(Asymmetry, ChainProblem):
    """Full-period shooting for an asymmetric orbit of a model of the family
    (Asymmetry): theta_mean from the flow's integral of z."""

    def __init__(self, model, params, vary, branch, center, integ, mesh):
        super().__init__(model, params, vary, "periodic", branch, center, integ, mesh)
        self.side = 1.0
        self.test_names = (*self.test_names, "asymmetry")

    def theta_mean(self, lam, seg):
        return float(np.sum(seg.z_integral[:, 0])) / self.at(lam).period

    def classify(self, result, crossing):
        """ChainProblem's, but a turning point on the symmetric orbit is no fold: there
        the branch rejoins the symmetric one at a pitchfork (branches._classify's rule)."""
        if (
            crossing.name == "turning_point"
            and abs(self.asymmetry(crossing.point.lam, crossing.point.info)) < SYMMETRIC_TOLERANCE
        ):
            return None
        return super().classify(result, crossing)

    def rejoining_pitchfork(self, lam_asym, lam_sym):
        """Not solved in N dimensions: the branch ends where its asymmetry vanishes."""
        return None


#: an asymmetry below this at a turning point: on the symmetric orbit (branches'
#: _is_symmetric tolerance)
SYMMETRIC_TOLERANCE = 1e-3
#: how near +1 a multiplier of M_half must be at a special point to switch there
PITCHFORK_TOLERANCE = 1e-6


def _chain_switching(branch, special_point, model, rtol, atol):
    """switch_branches' pieces for a branch of a model of the family: (the
    asymmetric problem on a mesh, the full-period mesh, nodes and directions, the
    normal-form coefficient).  ``model``: the branch's Model (for a branch in a model
    parameter, the model at any value of it); a one-line error naming ``model`` where it
    is missing or another, ``special_point`` where no symmetric orbit with a half-period
    multiplier +1 is there."""
    info = branch.model
    if model is None:
        raise validate.ArgumentError(
            "model",
            f"is required for a branch of model "
            f"{info['name']!r} ({info['n_links']} links): "
            f"without it, switching is the paper's "
            f"model's only",
        )
    model, vary = nlink.as_model(model), branch.vary
    first = (
        model
        if vary in PARAM_INDEX
        else moved(model, branch.params(0), vary, float(branch.values[0]))[0]
    )
    if first.content_hash != info["model_hash"]:
        raise validate.ArgumentError(
            "model", f"is not the branch's model {info['name']!r} (another content hash)"
        )
    lam_star = float(special_point["value"])
    model_star, params = moved(model, branch.params(0), vary, lam_star)
    integ = _integ(rtol, atol)
    center = float(nlink.static_equilibrium(model_star, params.gamma, branch.label)[0])
    try:
        nodes, half, seg = half_segments(model_star, params, special_point, integ)
        r = nshooting.residual(seg, nodes, "symmetric", center)
        phase, logs = seg.floquet()
    except (KeyError, TypeError, ValueError, shooting.IntegrationError) as exc:
        raise validate.ArgumentError(
            "special_point", f"is not a pitchfork of this branch ({exc})"
        ) from None
    mu = nshooting.multipliers(phase, logs)
    if np.abs(r).max() > 1e-6 or np.min(np.abs(mu - 1.0)) > PITCHFORK_TOLERANCE:
        raise validate.ArgumentError(
            "special_point",
            "is not a pitchfork of this branch (no "
            "symmetric orbit with a half-period "
            "multiplier +1 there)",
        )
    P, s = seg.product()
    v = np.linalg.svd(P * math.exp(s) - np.eye(model.n_links))[2][-1]  # M_half v = v
    sym = np.array([nlink._reflect(z, center) for z in nodes])
    mesh, full_nodes, dirs = full_period(half, nodes, sym, seg.jacobians, v)
    return (
        lambda mesh: ChainAsymmetricProblem(model, params, vary, branch.label, center, integ, mesh),
        mesh,
        full_nodes,
        dirs,
        lambda: chain_pitchfork_coefficient(model_star, params, special_point, center),
    )
