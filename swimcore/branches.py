"""Continuation of periodic orbits in one parameter, their stability along the branch,
detection and location of bifurcations, and branch switching at pitchforks.

Problems for the driver in continuation.py:
- ``ShootingProblem(kind="symmetric")``: G(z, lam) = F_half(z) - S z (DESIGN.md).  With
  M_h = dF_half/dz the monodromy is M = M_h^2 (orbits.orbit_from_map), so a multiplier of
  M through +1 is either M_h -> -1 (G_z = M_h + I singular: a fold of the symmetric
  branch) or M_h -> +1 (G_z regular: a symmetry-breaking pitchfork, where a pair of
  asymmetric orbits branches off); M through -1 is M_h -> +-i (period doubling).
- ``ShootingProblem(kind="periodic")``: G(z, lam) = F(z) - z for any orbit; a multiplier
  +1 is a fold where the branch turns in lam, otherwise a branch point.
A complex pair through the unit circle (Neimark-Sacker) is watched by det M - 1.
"""
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import validate
from .continuation import continuation
from .orbits import CENTERS, find_orbit, flow_map, orbit_from_map, shooting_residual
from .params import PARAM_INDEX, Params


def _check_vary(vary):
    if vary not in PARAM_INDEX:
        raise ValueError(f"vary must be one of beta, gamma, omega, got {vary!r}")


class ShootingProblem:
    """Periodic orbits of the swimmer as zeros of G(z, lam), lam = one of beta, gamma, omega."""

    def __init__(self, params, vary, kind="symmetric", branch="backward", rtol=1e-11,
                 atol=1e-13):
        _check_vary(vary)
        self.params, self.vary, self.kind, self.branch = params, vary, kind, branch
        self.center = CENTERS[branch]
        self.integ = {"rtol": rtol, "atol": atol}
        self.test_names = (("fold", "pitchfork", "period_doubling", "neimark_sacker")
                           if kind == "symmetric" else
                           ("fold", "period_doubling", "neimark_sacker"))

    def at(self, lam):
        return self.params.replace(**{self.vary: float(lam)})

    def residual(self, u, lam):
        r, Ju, dp, m = shooting_residual(self.at(lam), u, self.kind, self.center, **self.integ)
        return r, Ju, dp[:, PARAM_INDEX[self.vary]], m

    def test_functions(self, u, lam, m):
        M = m.jacobian
        I = np.eye(2)
        if self.kind == "symmetric":
            full = M @ M
            return np.array([np.linalg.det(M + I), np.linalg.det(M - I),
                             np.linalg.det(full + I), np.linalg.det(full) - 1.0])
        return np.array([np.linalg.det(M - I), np.linalg.det(M + I), np.linalg.det(M) - 1.0])

    def orbit(self, u, lam, m):
        return orbit_from_map(self.at(lam), self.branch, self.kind, u, m)


@dataclass
class Branch:
    """A continued branch: arrays over its points and the special points found on it."""
    vary: str
    fixed: dict
    label: str
    kind: str
    values: np.ndarray
    z0: np.ndarray
    theta_mean: np.ndarray
    phi_mean: np.ndarray
    multipliers: np.ndarray
    spectral_radius: np.ndarray
    stable: np.ndarray
    V: np.ndarray
    X: np.ndarray
    special_points: list = field(default_factory=list)
    stop_reason: str = ""

    @classmethod
    def from_orbits(cls, vary, fixed, label, kind, orbits, special_points, stop_reason):
        arr = lambda f, dt=float: np.array([f(o) for o in orbits], dtype=dt)  # noqa: E731
        return cls(vary, dict(fixed), label, kind,
                   arr(lambda o: getattr(o.params, vary)),
                   np.array([o.z0 for o in orbits]).reshape(-1, 2),
                   arr(lambda o: o.theta_mean), arr(lambda o: o.phi_mean),
                   np.array([o.multipliers for o in orbits], dtype=complex).reshape(-1, 2),
                   arr(lambda o: o.spectral_radius), arr(lambda o: o.stable, bool),
                   arr(lambda o: o.V), arr(lambda o: o.X), list(special_points), stop_reason)

    def __len__(self):
        return len(self.values)

    def to_dict(self):
        points = []
        for i in range(len(self)):
            points.append({self.vary: float(self.values[i]), "z0": self.z0[i].tolist(),
                           "theta_mean": float(self.theta_mean[i]),
                           "phi_mean": float(self.phi_mean[i]),
                           "V": float(self.V[i]), "X": float(self.X[i]),
                           "multipliers": [[float(m.real), float(m.imag)]
                                           for m in self.multipliers[i]],
                           "spectral_radius": float(self.spectral_radius[i]),
                           "stable": bool(self.stable[i])})
        return {"vary": self.vary, "fixed": self.fixed, "label": self.label, "kind": self.kind,
                "stop_reason": self.stop_reason, "points": points,
                "special_points": [dict(sp) for sp in self.special_points]}

    def save(self, path):
        """Write the branch to ``path``: .json (the to_dict form) or .npz (arrays)."""
        path = Path(path)
        if path.suffix == ".json":
            path.write_text(json.dumps(self.to_dict(), indent=1))
        elif path.suffix == ".npz":
            np.savez(path, values=self.values, z0=self.z0, theta_mean=self.theta_mean,
                     phi_mean=self.phi_mean, multipliers=self.multipliers,
                     spectral_radius=self.spectral_radius, stable=self.stable, V=self.V,
                     X=self.X, meta=json.dumps({k: v for k, v in self.to_dict().items()
                                                if k != "points"}))
        else:
            raise ValueError(f"unknown branch file type {path.suffix!r} (use .json or .npz)")

    @classmethod
    def load(cls, path):
        """The branch saved in ``path`` (.json or .npz); a missing, truncated or corrupt
        file raises a one-line ValueError naming it."""
        import zipfile
        path = Path(path)
        if path.suffix not in (".json", ".npz"):
            raise ValueError(f"unknown branch file type {path.suffix!r} (use .json or .npz)")
        try:
            if path.suffix == ".json":
                d = json.loads(path.read_text())
                pts = d["points"]
                get = lambda k: np.array([p[k] for p in pts], dtype=float)  # noqa: E731
                mult = np.array([[complex(*m) for m in p["multipliers"]] for p in pts],
                                dtype=complex).reshape(-1, 2)
                b = cls(d["vary"], dict(d["fixed"]), d["label"], d["kind"], get(d["vary"]),
                        np.array([p["z0"] for p in pts], dtype=float).reshape(-1, 2),
                        get("theta_mean"), get("phi_mean"), mult, get("spectral_radius"),
                        np.array([p["stable"] for p in pts], dtype=bool), get("V"), get("X"),
                        list(d["special_points"]), str(d["stop_reason"]))
            else:
                with np.load(path, allow_pickle=False) as f:
                    meta = json.loads(str(f["meta"]))
                    b = cls(meta["vary"], dict(meta["fixed"]), meta["label"], meta["kind"],
                            f["values"], f["z0"].reshape(-1, 2), f["theta_mean"],
                            f["phi_mean"], f["multipliers"].reshape(-1, 2),
                            f["spectral_radius"], f["stable"], f["V"], f["X"],
                            list(meta["special_points"]), str(meta["stop_reason"]))
        except FileNotFoundError:
            raise ValueError(f"{path}: no such branch file") from None
        except (OSError, EOFError, UnicodeDecodeError, ValueError, KeyError, IndexError,
                TypeError, AttributeError, zipfile.BadZipFile) as exc:
            why = f"{type(exc).__name__}: {exc}".splitlines()[0][:120]
            raise ValueError(f"{path} is not a readable branch file ({why})") from None
        n = len(b.values)
        if b.vary not in PARAM_INDEX or any(len(a) != n for a in (
                b.z0, b.theta_mean, b.phi_mean, b.multipliers, b.spectral_radius, b.stable,
                b.V, b.X)):
            raise ValueError(f"{path} is not a readable branch file (inconsistent arrays "
                             f"or unknown varied parameter)")
        return b


def _classify(problem, result, crossing):
    """The type of a located test-function zero (None when it is no bifurcation)."""
    pts = result.points
    before, after = pts[crossing.index - 1], pts[crossing.index]
    name = crossing.name
    if name == "neimark_sacker":
        M = crossing.point.info.jacobian
        full = M @ M if problem.kind == "symmetric" else M
        return "neimark_sacker" if np.iscomplexobj(np.linalg.eigvals(full)) and \
            abs(np.linalg.eigvals(full)[0].imag) > 1e-12 else None
    turned = before.tangent[-1] * after.tangent[-1] < 0
    if name == "turning_point":
        if problem.kind == "periodic" and _is_symmetric(crossing.point.info):
            # an asymmetric branch turns where it runs into a symmetric orbit: there it
            # rejoins the symmetric branch at a pitchfork (and goes on as its mirror image)
            return "pitchfork"
        return "fold"
    if name == "fold":
        # a fold is reported once, by the turning point; a multiplier +1 without a turn
        # on a periodic branch is a branch point
        return None if turned else ("branch_point" if problem.kind == "periodic" else "fold")
    return name


def _is_symmetric(m, tol=1e-3):
    """Whether a full-period map result belongs to a symmetric orbit (theta_mean = 0 or pi)."""
    d = min(abs(math.remainder(m.mean_theta - c, 2 * math.pi)) for c in CENTERS.values())
    return d < tol and abs(m.mean_phi) < tol


def _special_points(problem, result):
    out = []
    for c in result.crossings:
        kind = _classify(problem, result, c)
        if kind is None:
            continue
        out.append({"type": kind, "value": c.point.lam, "index": c.index,
                    "z0": c.point.u.tolist(), "vary": problem.vary})
    return out


def continue_branch(params, vary, to, branch="backward", kind="symmetric", start=None,
                    step=0.02, step_min=1e-6, step_max=None, max_points=500, rtol=1e-11,
                    atol=1e-13, progress=None, label=None):
    """Continue the (symmetric, by default) orbit of ``branch`` from params in ``vary`` to ``to``.

    The branch starts from ``find_orbit`` (or from ``start`` = z0); steps are in the
    arclength of (theta0, phi0, lam) and adapt between ``step_min`` and ``step_max``.
    """
    params = validate.params(params)
    _check_vary(vary)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("kind", kind, ("symmetric", "periodic"))
    to = validate.param_value("to", vary, to)
    if to == getattr(params, vary):
        raise ValueError(f"to must differ from the start {vary} = {validate.show(to)} "
                         "(the range is empty)")
    start = None if start is None else validate.point("start", start)
    rtol, atol = validate.tolerances(rtol, atol)
    problem = ShootingProblem(params, vary, kind, branch, rtol, atol)
    lam0 = getattr(params, vary)
    if start is None:
        o = find_orbit(params, branch, method=kind, rtol=rtol, atol=atol)
        if not o.converged:
            raise RuntimeError(f"no starting orbit: {o.message}")
        start = o.z0
    span = abs(to - lam0)
    step_max = step_max if step_max is not None else max(0.05, span / 20)
    result = continuation(problem, start, lam0, to, step=step, step_min=step_min,
                          step_max=step_max, max_points=max_points, tol=1e-10,
                          progress=progress, bounds=(min(lam0, to), max(lam0, to)))
    return _make_branch(problem, result, label or branch)


def _make_branch(problem, result, label):
    orbits = [problem.orbit(p.u, p.lam, p.info) for p in result.points]
    special = _special_points(problem, result)
    for sp in special:
        if sp["type"] == "pitchfork":
            sp["stable_side"] = _stable_side(orbits[sp["index"] - 1], orbits[sp["index"]],
                                             problem.vary)
    fixed = {k: v for k, v in problem.params.as_dict().items() if k != problem.vary}
    return Branch.from_orbits(problem.vary, fixed, label, problem.kind, orbits, special,
                              result.stop_reason)


def _stable_side(a, b, vary):
    """'above' or 'below' the bifurcation (in the varied parameter): where the orbit is stable."""
    lo, hi = (a, b) if getattr(a.params, vary) < getattr(b.params, vary) else (b, a)
    if hi.stable and not lo.stable:
        return "above"
    if lo.stable and not hi.stable:
        return "below"
    return "neither"


def switch_branches(branch, special_point, to=None, eps=0.02, step=0.02, max_points=300,
                    rtol=1e-11, atol=1e-13):
    """The two asymmetric branches (theta_mean = pi +- a0) born at a pitchfork of ``branch``.

    The asymmetric orbits are fixed points of the full-period map near z* + eps v, with v
    the eigenvector of M_half for the eigenvalue +1 (antisymmetric under S); each is
    corrected on the hyperplane through z* + eps v normal to v, then continued away from
    the pitchfork to the end of the parameter range on its side (``to``: a pair (lo, hi),
    by default the branch's own range).  Returns (branch_plus, branch_minus, criticality):
    the pitchfork is subcritical when the asymmetric orbits lie on the side where the
    symmetric orbit is stable.
    """
    from .continuation import _correct
    if not isinstance(special_point, dict) or special_point.get("type") != "pitchfork":
        raise ValueError("special_point must be a pitchfork of the branch")
    eps, step = validate.positive("eps", eps), validate.positive("step", step)
    max_points = validate.max_points(max_points)
    to = None if to is None else validate.interval("to", to)
    rtol, atol = validate.tolerances(rtol, atol)
    vary = branch.vary
    lam_star = special_point["value"]
    z_star = np.array(special_point["z0"])
    params = Params(**{**branch.fixed, vary: lam_star})
    lo, hi = to if to is not None else (float(branch.values.min()), float(branch.values.max()))
    Mh = flow_map(params, z_star, params.period / 2, rtol=rtol, atol=atol).jacobian
    vals, vecs = np.linalg.eig(Mh)
    v = np.real(vecs[:, np.argmin(np.abs(vals - 1.0))])
    problem = ShootingProblem(params, vary, "periodic", branch.label, rtol, atol)
    w_star = np.append(z_star, lam_star)
    d = np.append(v / np.linalg.norm(v), 0.0)
    out = []
    for sign, label in ((1, "asymmetric+"), (-1, "asymmetric-")):
        res = _correct(problem, w_star + sign * eps * d, d, 1e-10, 12)
        if res is None:
            raise RuntimeError("branch switching failed: no asymmetric orbit near the pitchfork")
        w = res[0]
        end = hi if w[2] > lam_star else lo
        result = continuation(problem, w[:2], w[2], end, step=step, max_points=max_points,
                              tol=1e-10, seed=w - w_star, bounds=(lo, hi),
                              step_max=max(0.05, abs(hi - lo) / 20))
        out.append(_make_branch(problem, result, label))
    side = "above" if out[0].values[0] > lam_star else "below"
    stable_side = special_point.get("stable_side", "neither")
    criticality = "subcritical" if side == stable_side else (
        "supercritical" if stable_side != "neither" else "undetermined")
    special_point["criticality"] = criticality
    return out[0], out[1], criticality


def transition_numeric(params, vary, near, branch="backward", window=0.3, step=0.02,
                       rtol=1e-11, atol=1e-13):
    """The stability transition of the symmetric orbit of ``branch`` in ``vary`` nearest ``near``.

    The branch is continued over near * (1 -+ window); every change of stability on it is
    located (Brent's method on the test functions) and classified; the change closest
    to ``near`` is returned as a dict (vary, value, method, type, z0), or None.
    """
    params = validate.params(params)
    _check_vary(vary)
    near = validate.param_value("near", vary, near)
    window = validate.positive("window", window, 0.99)
    if near == 0:
        raise ValueError("near must be nonzero (the window is a fraction of it)")
    lo, hi = near * (1 - window), near * (1 + window)
    lo, hi = min(lo, hi), max(lo, hi)
    if vary == "omega":
        lo = max(lo, 1e-3)
    b = continue_branch(params.replace(**{vary: lo}), vary, hi, branch, step=step,
                        step_max=(hi - lo) / 10, rtol=rtol, atol=atol)
    found = [sp for sp in b.special_points if sp["type"] != "branch_point"]
    if not found:
        return None
    best = min(found, key=lambda sp: abs(sp["value"] - near))
    return {"vary": vary, "value": best["value"], "method": "numeric", "type": best["type"],
            "z0": best["z0"], "branch": b, "special_point": best}


def transition_curve(params, vary, over, values, near=None, branch="backward", kind="pitchfork",
                     rtol=1e-11, atol=1e-13, fd_step=1e-7, progress=None):
    """Two-parameter continuation of a stability transition of the symmetric orbit: the
    value of ``vary`` at the transition for each value of ``over`` (Fig. 3).

    Each point solves G(z, lam) = 0 together with the test function of ``kind`` (for a
    pitchfork det(M_half - I) = 0) by Newton, its derivatives by forward differences;
    the guess is extrapolated from the previous points.  Returns (values, lam, z0,
    converged) arrays.
    """
    from .harmonic import newton
    params = validate.params(params)
    _check_vary(vary)
    _check_vary(over)
    if over == vary:
        raise ValueError(f"over must differ from vary, got {over!r} twice")
    values = validate.point("values", values, np.size(values))
    if values.size < 1:
        raise ValueError("values must hold at least one value of over")
    for v in values:
        validate.param_value("values", over, v)
    near = None if near is None else validate.param_value("near", vary, near)
    fd_step = validate.positive("fd_step", fd_step, 1e-2)
    first = params.replace(**{over: values[0]})
    if near is None:
        from .harmonic import transition_asymptotic
        near, _ = transition_asymptotic(first, vary, getattr(first, vary))
    start = transition_numeric(first, vary, near, branch)
    if start is None or start["type"] != kind:
        raise RuntimeError(f"no {kind} of the {branch} orbit near {vary} = {near:g}")
    k = ShootingProblem(first, vary).test_names.index(kind)
    sols = [np.append(start["z0"], start["value"])]
    ok = [True]
    for j, val in enumerate(values[1:], start=1):
        prob = ShootingProblem(params.replace(**{over: val}), vary, "symmetric", branch,
                               rtol, atol)

        def fun(w):
            r, Ju, Jl, m = prob.residual(w[:2], w[2])
            psi = prob.test_functions(w[:2], w[2], m)[k]
            grad = np.empty(3)
            for i in range(3):
                e = np.zeros(3)
                e[i] = fd_step * max(1.0, abs(w[i]))
                _, _, _, m2 = prob.residual(w[:2] + e[:2], w[2] + e[2])
                grad[i] = (prob.test_functions(w[:2] + e[:2], w[2] + e[2], m2)[k] - psi) / e[i]
            return np.append(r, psi), np.vstack([np.hstack([Ju, Jl[:, None]]), grad])
        if len(sols) >= 2:
            x0, x1 = values[j - 2], values[j - 1]
            guess = sols[-1] + (sols[-1] - sols[-2]) * (val - x1) / (x1 - x0)
        else:
            guess = sols[-1]
        w, norm, conv = newton(fun, guess, tol=1e-10, max_iter=30)
        sols.append(w)
        ok.append(conv)
        if progress is not None:
            progress(j, val)
    sols = np.array(sols)
    return values, sols[:, 2], sols[:, :2], np.array(ok)
