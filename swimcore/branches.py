"""Continuation of periodic orbits in one parameter, their stability along the branch,
detection and location of bifurcations, and branch switching at pitchforks.

Problems for the driver in continuation.py:
- ``ShootingProblem(kind="symmetric")``: G(z, lam) = F_half(z) - S z (docs/design.md),
  by single or multiple shooting (shooting.py: u holds the states at the K nodes, and
  the nodes are re-placed as the orbit's growth changes along the branch).  With
  M_h = dF_half/dz the monodromy is M = M_h^2 (orbits.orbit_from_shooting), so a multiplier of
  M through +1 is either M_h -> -1 (G_z = M_h + I singular: a fold of the symmetric
  branch) or M_h -> +1 (G_z regular: a symmetry-breaking pitchfork, where a pair of
  asymmetric orbits branches off); M through -1 is M_h -> +-i (period doubling).
- ``ShootingProblem(kind="periodic")``: G(z, lam) = F(z) - z for any orbit; a multiplier
  +1 is a fold where the branch turns in lam, otherwise a branch point.
A complex pair through the unit circle (Neimark-Sacker) is watched by det M - 1.  The
test functions are det(M - sigma I) / (1 + ||M||) from the log form of M (floquet.py),
finite however unstable the orbit.
"""
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import validate
from .continuation import ContinuationResult, continuation, test_names
from .floquet import multipliers
from . import shooting
from .orbits import CENTERS, find_orbit, orbit_from_shooting
from .params import PARAM_INDEX, Params


def _check_vary(vary):
    validate.choice("vary", vary, tuple(PARAM_INDEX))


class ShootingProblem:
    """Periodic orbits of the swimmer as zeros of G(u, lam), lam = one of beta, gamma,
    omega, u = the states at the shooting nodes of ``mesh`` (one node: single shooting)."""

    def __init__(self, params, vary, kind="symmetric", branch="backward", rtol=1e-11,
                 atol=1e-13, mesh=shooting.SINGLE):
        _check_vary(vary)
        self.params, self.vary, self.kind, self.branch = params, vary, kind, branch
        self.center = CENTERS[branch]
        self.integ = {"rtol": rtol, "atol": atol}
        self.mesh = mesh
        self.test_names = (("fold", "pitchfork", "period_doubling", "neimark_sacker")
                           if kind == "symmetric" else
                           ("fold", "period_doubling", "neimark_sacker"))

    def at(self, lam):
        return self.params.replace(**{self.vary: float(lam)})

    def residual(self, u, lam):
        seg = shooting.evaluate(self.at(lam), u, self.kind, self.mesh, **self.integ)
        r = shooting.residual(seg, u, self.kind, self.center)
        return (r, shooting.dense_jacobian(seg, self.kind),
                seg.sensitivities[:, :, PARAM_INDEX[self.vary]].ravel(), seg)

    def noise_floor(self, u, seg):
        return shooting.noise_floor(seg, u, **self.integ)

    def remesh(self, u, lam, seg):
        """New nodes as the orbit's growth changes (shooting.remesh)."""
        new = shooting.remesh(self.at(lam), u, self.kind, seg, **self.integ)
        if new is None:
            return None
        self.mesh = new[0]
        return new[1].ravel()

    def test_functions(self, u, lam, seg):
        lm = seg.log_monodromy()
        if self.kind == "symmetric":
            full = lm.squared()
            return np.array([lm.scaled_det_shift(-1.0), lm.scaled_det_shift(1.0),
                             full.scaled_det_shift(-1.0), math.expm1(full.log_det)])
        return np.array([lm.scaled_det_shift(1.0), lm.scaled_det_shift(-1.0),
                         math.expm1(lm.log_det)])

    def orbit(self, u, lam, seg, residual=0.0):
        res = shooting.ShootingResult(np.asarray(u, float).reshape(-1, 2), seg.mesh, seg,
                                      residual, 0, True, "converged", seg.nfev)
        return orbit_from_shooting(self.at(lam), self.branch, self.kind, res)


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
    #: natural logs of the multipliers' moduli (largest first), finite where the
    #: multipliers overflow; and the number of shooting segments at each point
    log_multipliers: np.ndarray = None
    segments: np.ndarray = None

    def __post_init__(self):
        n = len(self.values)
        if self.log_multipliers is None:
            with np.errstate(divide="ignore"):
                self.log_multipliers = np.log(np.abs(np.asarray(self.multipliers)))
        self.log_multipliers = np.asarray(self.log_multipliers, dtype=float).reshape(n, 2)
        # a multiplier that overflowed is inf (its log says so), e.g. after a JSON round trip
        m = np.asarray(self.multipliers, dtype=complex).reshape(n, 2)
        m[np.isnan(m) & (self.log_multipliers > 709.0)] = np.inf
        self.multipliers = m
        if self.segments is None:
            self.segments = np.ones(n, dtype=int)
        self.segments = np.asarray(self.segments, dtype=int).reshape(n)

    @property
    def log_spectral_radius(self):
        return self.log_multipliers[:, 0]

    @classmethod
    def from_orbits(cls, vary, fixed, label, kind, orbits, special_points, stop_reason):
        arr = lambda f, dt=float: np.array([f(o) for o in orbits], dtype=dt)  # noqa: E731
        return cls(vary, dict(fixed), label, kind,
                   arr(lambda o: getattr(o.params, vary)),
                   np.array([o.z0 for o in orbits]).reshape(-1, 2),
                   arr(lambda o: o.theta_mean), arr(lambda o: o.phi_mean),
                   np.array([o.multipliers for o in orbits], dtype=complex).reshape(-1, 2),
                   arr(lambda o: o.spectral_radius), arr(lambda o: o.stable, bool),
                   arr(lambda o: o.V), arr(lambda o: o.X), list(special_points), stop_reason,
                   np.array([o.log_multipliers for o in orbits], dtype=float).reshape(-1, 2),
                   arr(lambda o: o.segments, int))

    def __len__(self):
        return len(self.values)

    def to_dict(self):
        points = []
        for i in range(len(self)):
            points.append({self.vary: float(self.values[i]), "z0": self.z0[i].tolist(),
                           "theta_mean": float(self.theta_mean[i]),
                           "phi_mean": float(self.phi_mean[i]),
                           "V": float(self.V[i]), "X": float(self.X[i]),
                           # each multiplier null where it over- or underflows
                           "multipliers": [[float(m.real), float(m.imag)]
                                           if np.isfinite(m) else None
                                           for m in self.multipliers[i]],
                           "spectral_radius": (float(self.spectral_radius[i])
                                               if np.isfinite(self.spectral_radius[i])
                                               else None),
                           "log_spectral_radius": float(self.log_multipliers[i, 0]),
                           "log_multipliers": self.log_multipliers[i].tolist(),
                           "segments": int(self.segments[i]),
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
                     X=self.X, log_multipliers=self.log_multipliers, segments=self.segments,
                     meta=json.dumps({k: v for k, v in self.to_dict().items()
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
                get = lambda k: np.array([np.nan if p[k] is None else p[k]  # noqa: E731
                                          for p in pts], dtype=float)
                mult = np.array([[np.nan if m is None else complex(*m) for m in
                                  (p["multipliers"] or [None, None])]
                                 for p in pts], dtype=complex).reshape(-1, 2)
                rho = np.array([np.inf if p["spectral_radius"] is None else p["spectral_radius"]
                                for p in pts], dtype=float)
                logs = (np.array([p["log_multipliers"] for p in pts], dtype=float)
                        if all("log_multipliers" in p for p in pts) else None)
                segs = (np.array([p["segments"] for p in pts], dtype=int)
                        if all("segments" in p for p in pts) else None)
                b = cls(d["vary"], dict(d["fixed"]), d["label"], d["kind"], get(d["vary"]),
                        np.array([p["z0"] for p in pts], dtype=float).reshape(-1, 2),
                        get("theta_mean"), get("phi_mean"), mult, rho,
                        np.array([p["stable"] for p in pts], dtype=bool), get("V"), get("X"),
                        list(d["special_points"]), str(d["stop_reason"]), logs, segs)
            else:
                with np.load(path, allow_pickle=False) as f:
                    meta = json.loads(str(f["meta"]))
                    b = cls(meta["vary"], dict(meta["fixed"]), meta["label"], meta["kind"],
                            f["values"], f["z0"].reshape(-1, 2), f["theta_mean"],
                            f["phi_mean"], f["multipliers"].reshape(-1, 2),
                            f["spectral_radius"], f["stable"], f["V"], f["X"],
                            list(meta["special_points"]), str(meta["stop_reason"]),
                            f["log_multipliers"] if "log_multipliers" in f else None,
                            f["segments"] if "segments" in f else None)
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
        lm = crossing.point.info.log_monodromy()
        mult = multipliers(lm.squared() if problem.kind == "symmetric" else lm)
        return "neimark_sacker" if abs(mult.values[0].imag) > 1e-12 else None
    turned = before.tangent[-1] * after.tangent[-1] < 0
    if name == "turning_point":
        if problem.kind == "periodic" and _is_symmetric(crossing.point.info,
                                                        problem.at(crossing.point.lam)):
            # an asymmetric branch turns where it runs into a symmetric orbit: there it
            # rejoins the symmetric branch at a pitchfork, reported as the branch's end
            return None
        return "fold"
    if name == "fold":
        # a fold is reported once, by the turning point; a multiplier +1 without a turn
        # on a periodic branch is a branch point
        return None if turned else ("branch_point" if problem.kind == "periodic" else "fold")
    return name


def _means(seg, params):
    """(theta_mean, phi_mean) of a full-period shooting evaluation."""
    return seg.int_theta / params.period, seg.int_phi / params.period


def _is_symmetric(seg, params, tol=1e-3):
    """Whether a full-period evaluation belongs to a symmetric orbit (theta_mean = 0 or pi)."""
    th, ph = _means(seg, params)
    d = min(abs(math.remainder(th - c, 2 * math.pi)) for c in CENTERS.values())
    return d < tol and abs(ph) < tol


def _special_points(problem, result):
    out = []
    for c in result.crossings:
        kind = _classify(problem, result, c)
        if kind is None:
            continue
        out.append({"type": kind, "value": c.point.lam, "index": c.index,
                    "z0": c.point.u[:2].tolist(), "vary": problem.vary,
                    "nodes": c.point.u.tolist(),
                    "mesh": list(c.point.info.mesh.fractions)})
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
    to = validate.range_end("to", vary, to, getattr(params, vary))
    step, step_min, step_max = validate.step_bounds(step, step_min, step_max,
                                                    abs(to - getattr(params, vary)), 20)
    max_points = validate.max_points(max_points)
    start = None if start is None else validate.point("start", start)
    rtol, atol = validate.tolerances(rtol, atol)
    lam0 = getattr(params, vary)
    if start is None:
        o = find_orbit(params, branch, method=kind, rtol=rtol, atol=atol)
        if not o.converged:
            raise RuntimeError(f"no starting orbit: {o.message}")
        sol = o.shooting
    else:
        sol = shooting.solve(params, start, kind, CENTERS[branch], rtol=rtol, atol=atol)
        if not sol.converged:
            raise RuntimeError(f"no orbit from the given start: {sol.message}")
    problem = ShootingProblem(params, vary, kind, branch, rtol, atol, sol.mesh)
    start = sol.nodes.ravel()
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


class AsymmetricProblem(ShootingProblem):
    """Full-period shooting for an asymmetric orbit (theta_mean = c +- a0) that watches
    its asymmetry a0 = theta_mean - c: the branch ends where a0 reaches zero, at the
    pitchfork where it rejoins the symmetric orbit (and not on that orbit, or on its own
    mirror image beyond)."""

    def __init__(self, params, vary, branch, side, rtol, atol, mesh):
        super().__init__(params, vary, "periodic", branch, rtol, atol, mesh)
        self.side = side
        self.test_names = self.test_names + ("asymmetry",)

    def asymmetry(self, lam, seg):
        th, _ = _means(seg, self.at(lam))
        return self.side * math.remainder(th - self.center, 2 * math.pi)

    def test_functions(self, u, lam, seg):
        return np.append(super().test_functions(u, lam, seg), self.asymmetry(lam, seg))

    def stop(self, u, lam, seg):
        a = self.asymmetry(lam, seg)
        if a <= ASYMMETRY_FLOOR:
            return f"rejoined the symmetric orbit (asymmetry {a:.1e})"
        return None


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
        raise ValueError("special_point is not a pitchfork of this branch (no symmetric orbit "
                         "with a half-period multiplier +1 there)")


def _full_period_nodes(params, sp, branch, rtol, atol):
    """The symmetric orbit at a pitchfork on a full-period mesh (its half-period nodes z_k
    and S z_k half a period later), with the direction in which the asymmetric orbits
    branch off: the Floquet vector of M_half for +1 carried to every node."""
    center = CENTERS[branch]
    nodes = np.asarray(sp["nodes"], float).reshape(-1, 2)
    half = shooting.Mesh(tuple(sp["mesh"]))
    seg = shooting.evaluate(params, nodes, "symmetric", half, rtol, atol)
    vals, vecs = np.linalg.eig(seg.log_monodromy().P)
    v = np.real(vecs[:, np.argmax(np.real(vals))])
    dirs = [v]
    for M in seg.jacobians[:-1]:
        dirs.append(M @ dirs[-1])
    dirs = np.array(dirs) / np.linalg.norm(v)
    full = shooting.Mesh(tuple(0.5 * f for f in half.fractions[:-1])
                         + tuple(0.5 + 0.5 * f for f in half.fractions))
    sym = np.array([shooting.symmetry(z, center) for z in nodes])
    return full, np.vstack([nodes, sym]), np.vstack([dirs, dirs])


def switch_branches(branch, special_point, to=None, eps=0.02, step=0.02, max_points=300,
                    rtol=1e-11, atol=1e-13):
    """The two asymmetric branches (theta_mean = c +- a0) born at a pitchfork of ``branch``.

    The asymmetric orbits are fixed points of the full-period map near z* + eps v, with v
    the eigenvector of M_half for the eigenvalue +1 (antisymmetric under S); each is
    corrected on the hyperplane through z* + eps v normal to v, then continued away from
    the pitchfork to the end of the parameter range on its side (``to``: a pair (lo, hi),
    by default the branch's own range), or to the pitchfork where it rejoins the symmetric
    orbit, whichever comes first (``stop_reason`` says which, and the rejoining
    pitchfork is the branch's last special point).  Returns (branch_plus, branch_minus,
    criticality): the pitchfork is subcritical when the asymmetric orbits lie on the side
    where the symmetric orbit is stable; the cubic normal-form coefficient of the
    pitchfork (normal_form.py) is added to ``special_point``.
    """
    from .continuation import _correct
    from .normal_form import pitchfork_coefficient
    validate.special_point("special_point", special_point, "pitchfork")
    eps, step = validate.positive("eps", eps), validate.positive("step", step)
    max_points = validate.max_points(max_points)
    to = None if to is None else validate.interval("to", to)
    rtol, atol = validate.tolerances(rtol, atol)
    if not isinstance(branch, Branch) or branch.kind != "symmetric":
        raise ValueError("branch must be a symmetric Branch from continue_branch")
    vary = branch.vary
    lam_star = special_point["value"]
    params = Params(**{**branch.fixed, vary: lam_star})
    lo, hi = to if to is not None else (float(branch.values.min()), float(branch.values.max()))
    if not lo < lam_star < hi:
        raise ValueError(f"to = ({validate.show(lo)}, {validate.show(hi)}) must contain the "
                         f"pitchfork at {vary} = {validate.show(lam_star)}")
    _check_pitchfork(params, special_point, branch.label, rtol, atol)
    mesh, nodes, dirs = _full_period_nodes(params, special_point, branch.label, rtol, atol)
    w_star = np.append(nodes.ravel(), lam_star)
    d = np.append(dirs.ravel(), 0.0)
    out = []
    for sign, label in ((1, "asymmetric+"), (-1, "asymmetric-")):
        problem = AsymmetricProblem(params, vary, branch.label, 1.0, rtol, atol, mesh)
        res = _correct(problem, w_star + sign * eps * d, d, 1e-10, 12)
        if res is None:
            raise RuntimeError("branch switching failed: no asymmetric orbit near the pitchfork")
        w, (_, _, _, seg), _ = res
        problem.side = math.copysign(1.0, problem.asymmetry(w[-1], seg))
        end = hi if w[-1] > lam_star else lo
        # steps of at most 0.5: an asymmetric branch bends sharply where it rejoins, and
        # a longer step could land on the symmetric orbit or on the mirror branch
        result = continuation(problem, w[:-1], w[-1], end, step=step, max_points=max_points,
                              tol=1e-10, seed=w - w_star, bounds=(lo, hi),
                              step_max=min(0.5, max(0.05, abs(hi - lo) / 20)))
        out.append(_asymmetric_branch(problem, result, label, w_star))
    side = "above" if out[0].values[1] > lam_star else "below"     # [0] is the pitchfork
    stable_side = special_point.get("stable_side", "neither")
    criticality = "subcritical" if side == stable_side else (
        "supercritical" if stable_side != "neither" else "undetermined")
    special_point["criticality"] = criticality
    special_point.update(pitchfork_coefficient(params, special_point, branch.label))
    return out[0], out[1], criticality


def _asymmetric_branch(problem, result, label, w_star):
    """The branch from the pitchfork it is born at (``w_star``, on the full-period mesh)
    to where its asymmetry vanishes.  Points at or past that (on the symmetric orbit, or
    on the mirror branch beyond) are dropped, and the pitchfork of the symmetric orbit
    where the branch rejoins it, solved on the extended system (orbit +
    det(M_half - I) = 0), ends the branch."""
    from .continuation import RawPoint
    k = test_names(problem).index("asymmetry")
    mesh, problem.mesh = problem.mesh, result.points[0].info.mesh
    _, _, _, seg = problem.residual(w_star[:-1], w_star[-1])
    problem.mesh = mesh
    born = RawPoint(w_star[:-1], float(w_star[-1]), seg,
                    problem.test_functions(w_star[:-1], w_star[-1], seg), np.zeros(w_star.size))
    result.points = [born] + result.points
    result.crossings = [c.__class__(c.name, c.index + 1, c.point) for c in result.crossings]
    pts = result.points
    cut = next((i for i, p in enumerate(pts[1:], 1) if p.tests[k] <= ASYMMETRY_FLOOR), None)
    if cut is None:
        b = _make_branch(problem, result, label)
        b.stable[0] = False          # the pitchfork it is born at: a multiplier 1
        return b
    pts = pts[:cut]
    crossings = [c for c in result.crossings if c.name != "asymmetry" and c.index < cut]
    end = _rejoining_pitchfork(problem, pts[-1].lam, result.points[cut].lam)
    if end is None:
        reason = (f"reached the symmetric orbit between {problem.vary} = {pts[-1].lam:.10g} "
                  f"and {result.points[cut].lam:.10g} (the pitchfork there was not solved)")
    else:
        pts = pts + [end]
        reason = f"rejoined the symmetric orbit at the pitchfork {problem.vary} = {end.lam:.10g}"
    b = _make_branch(problem, ContinuationResult(pts, crossings, reason,
                                                 result.steps_rejected), label)
    # the end points are pitchforks: a multiplier is 1 there (neutral, not stable)
    b.stable[0] = False
    if end is not None:
        b.stable[-1] = False
        b.special_points.append({"type": "pitchfork", "value": end.lam, "index": len(pts) - 1,
                                 "z0": end.u[:2].tolist(), "vary": problem.vary,
                                 "rejoins": True})
    return b


def _rejoining_pitchfork(problem, lam_asym, lam_sym):
    """The pitchfork of the symmetric orbit between the last asymmetric point (at
    lam_asym) and the first one on the symmetric orbit, as a point of the full-period
    problem (u on its mesh), or None."""
    from .continuation import RawPoint
    from .curves import CurveProblem
    over = next(n for n in PARAM_INDEX if n != problem.vary)
    for guess in (lam_asym, 0.5 * (lam_asym + lam_sym), lam_sym):
        p = problem.at(guess)
        o = find_orbit(p, problem.branch, **problem.integ)
        if not o.converged:
            continue
        sol = o.shooting
        cp = CurveProblem(p, problem.vary, over, problem.branch, "pitchfork",
                          mesh=sol.mesh, criticality=False, **problem.integ)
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
        mesh, nodes, _ = _full_period_nodes(problem.at(lam), sp, problem.branch,
                                            **problem.integ)
        problem.mesh = mesh
        try:
            r, Ju, Jl, seg = problem.residual(nodes.ravel(), lam)
        except shooting.IntegrationError:
            return None
        return RawPoint(nodes.ravel(), lam, seg, problem.test_functions(nodes.ravel(), lam, seg),
                        np.zeros(nodes.size + 1))
    return None


def transition_numeric(params, vary, near, branch="backward", window=0.3, step=0.02,
                       rtol=1e-11, atol=1e-13):
    """The stability transition of the symmetric orbit of ``branch`` in ``vary`` nearest ``near``.

    The branch is continued over near * (1 -+ window); every change of stability on it is
    located (Brent's method on the test functions) and classified; the change closest
    to ``near`` is returned as a dict (vary, value, method, type, z0), or None.
    """
    params = validate.params(params)
    _check_vary(vary)
    near, lo, hi = validate.transition_window("near", vary, near, window)
    b = continue_branch(params.replace(**{vary: lo}), vary, hi, branch, step=step,
                        step_max=(hi - lo) / 10, rtol=rtol, atol=atol)
    found = [sp for sp in b.special_points if sp["type"] != "branch_point"]
    if not found:
        return None
    best = min(found, key=lambda sp: abs(sp["value"] - near))
    return {"vary": vary, "value": best["value"], "method": "numeric", "type": best["type"],
            "z0": best["z0"], "branch": b, "special_point": best}
