"""Pitchforks of the symmetric orbit of a model of the family with the half-period symmetry,
in N dimensions (issue 19): their criticality, the cubic normal-form coefficient of the
half-period map H(z) = S F_half(z) (normal_form.py's, for N links: q and p the right and
left Floquet vectors of M_half for +1, B and C central differences of H), and branch
switching onto the asymmetric full-period orbits born there (asymmetric.py's, the
problem chain.ChainProblem's on the full period, for a branch in a field parameter or in
one of the model's own).
"""
import math

import numpy as np

from ..common import validate
from ..dynamics import nlink, nshooting
from ..dynamics.shooting import IntegrationError
from ..model.params import PARAM_INDEX
from . import normal_form
from .asymmetric import Asymmetry, full_period
from .chain import ChainProblem, _integ, moved

#: the integration tolerances of the normal form's differences (normal_form's defaults)
NORMAL_FORM_TOL = (1e-13, 1e-15)


def half_map(model, params, center, integ):
    """H(z) = S F_half(z) of ``model`` at ``params`` (one integration over T/2)."""
    flow, t1 = model.package.flow, params.period / 2

    def H(z):
        y, _ = nlink._integrate(model, params, z, t1, flow.STATE, integ["rtol"],
                                integ["atol"], integ["max_steps"])
        return nlink._reflect(y[:model.n_links], center)
    return H


def _half_segments(model, params, special_point, integ):
    """(nodes, mesh, segments) of the symmetric orbit of ``special_point``."""
    mesh = nshooting.Mesh(tuple(special_point["mesh"]))
    nodes = np.asarray(special_point["nodes"], float).reshape(mesh.K, model.n_links)
    return nodes, mesh, nshooting.evaluate(model, params, nodes, "symmetric", mesh, integ,
                                           False)


def pitchfork_coefficient(model, params, special_point, center, rtol=NORMAL_FORM_TOL[0],
                          atol=NORMAL_FORM_TOL[1]):
    """normal_form.pitchfork_coefficient for ``model`` (N links): the coefficient c of the
    pitchfork of the symmetric orbit (theta mean ``center``) at ``special_point`` (its
    nodes and mesh, at ``params``), its error estimate and the criticality it gives."""
    integ = _integ(rtol, atol)
    try:
        nodes, _, seg = _half_segments(model, params, special_point, integ)
        P, s = seg.product()
        with np.errstate(over="ignore", invalid="ignore"):
            Mh = P * math.exp(s) if math.isfinite(s) and s < 709.0 else P * math.nan
        return normal_form.half_map_coefficient(half_map(model, params, center, integ),
                                                nodes[0], Mh, rtol)
    except (IntegrationError, np.linalg.LinAlgError) as exc:
        return normal_form.undetermined(exc)


class ChainAsymmetricProblem(Asymmetry, ChainProblem):
    """Full-period shooting for an asymmetric orbit of a model of the family
    (asymmetric.Asymmetry): theta_mean from the flow's integral of z."""

    def __init__(self, model, params, vary, branch, center, integ, mesh):
        super().__init__(model, params, vary, "periodic", branch, center, integ, mesh)
        self.side = 1.0
        self.test_names = self.test_names + ("asymmetry",)

    def theta_mean(self, lam, seg):
        return float(np.sum(seg.z_integral[:, 0])) / self.at(lam).period

    def classify(self, result, crossing):
        """ChainProblem's, but a turning point on the symmetric orbit is no fold: there
        the branch rejoins the symmetric one at a pitchfork (branches._classify's rule)."""
        if crossing.name == "turning_point" and abs(self.asymmetry(
                crossing.point.lam, crossing.point.info)) < SYMMETRIC_TOLERANCE:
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


def switching(branch, special_point, model, rtol, atol):
    """asymmetric.switch_branches' pieces for a branch of a model of the family: (the
    asymmetric problem on a mesh, the full-period mesh, nodes and directions, the
    normal-form coefficient).  ``model``: the branch's Model (for a branch in a model
    parameter, the model at any value of it); a one-line error naming ``model`` where it
    is missing or another, ``special_point`` where no symmetric orbit with a half-period
    multiplier +1 is there."""
    info = branch.model
    if model is None:
        raise validate.ArgumentError("model", f"is required for a branch of model "
                                              f"{info['name']!r} ({info['n_links']} links): "
                                              f"without it, switching is the paper's "
                                              f"model's only")
    model, vary = nlink.as_model(model), branch.vary
    first = (model if vary in PARAM_INDEX else
             moved(model, branch.params(0), vary, float(branch.values[0]))[0])
    if first.content_hash != info["model_hash"]:
        raise validate.ArgumentError("model", f"is not the branch's model {info['name']!r} "
                                              f"(another content hash)")
    lam_star = float(special_point["value"])
    model_star, params = moved(model, branch.params(0), vary, lam_star)
    integ = _integ(rtol, atol)
    center = float(nlink.static_equilibrium(model_star, params.gamma, branch.label)[0])
    try:
        nodes, half, seg = _half_segments(model_star, params, special_point, integ)
        r = nshooting.residual(seg, nodes, "symmetric", center)
        phase, logs = seg.floquet()
    except (KeyError, TypeError, ValueError, IntegrationError) as exc:
        raise validate.ArgumentError("special_point", f"is not a pitchfork of this branch "
                                                      f"({exc})") from None
    mu = nshooting.multipliers(phase, logs)
    if np.abs(r).max() > 1e-6 or np.min(np.abs(mu - 1.0)) > PITCHFORK_TOLERANCE:
        raise validate.ArgumentError("special_point", "is not a pitchfork of this branch (no "
                                                      "symmetric orbit with a half-period "
                                                      "multiplier +1 there)")
    P, s = seg.product()
    v = np.linalg.svd(P * math.exp(s) - np.eye(model.n_links))[2][-1]   # M_half v = v
    sym = np.array([nlink._reflect(z, center) for z in nodes])
    mesh, full_nodes, dirs = full_period(half, nodes, sym, seg.jacobians, v)
    return (lambda mesh: ChainAsymmetricProblem(model, params, vary, branch.label, center,
                                                integ, mesh),
            mesh, full_nodes, dirs,
            lambda: pitchfork_coefficient(model_star, params, special_point, center))
