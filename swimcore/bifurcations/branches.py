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

The asymmetric branches born at its pitchforks are asymmetric.py's.
"""

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..common import outputs, validate
from ..dynamics import shooting
from ..dynamics.floquet import multipliers
from ..dynamics.orbits import (
    CENTERS,
    equilibrium_distance,
    find_orbit,
    finite_or_none,
    inaccurate,
    orbit_from_shooting,
    unresolved_reason,
)
from ..model.model import model_parameter_names
from ..model.params import PARAM_INDEX, Params, as_params
from ..numerics.continuation import ContinuationResult, continuation
from .chain import (
    as_chain,
    model_info,
    model_value,
    moved,
    orbit_value,
)
from .chain import continue_branch as continue_chain
from .chain import crossing as chain_crossing
from .chain import value as parameter_value
from .crossing import CROSSING_TOLERANCE, crossing


def _check_vary(vary, model=None):
    """beta, gamma, omega or, with a ``model``, one of its own (model_parameter_names)."""
    validate.choice(
        "vary", vary, tuple(PARAM_INDEX) + (model.model_parameter_names if model else ())
    )


class ShootingProblem:
    """Periodic orbits of the swimmer as zeros of G(u, lam), lam = one of beta, gamma,
    omega, u = the states at the shooting nodes of ``mesh`` (one node: single shooting)."""

    def __init__(
        self,
        params,
        vary,
        kind="symmetric",
        branch="backward",
        rtol=1e-11,
        atol=1e-13,
        mesh=shooting.SINGLE,
    ):
        _check_vary(vary)
        self.params, self.vary, self.kind, self.branch = params, vary, kind, branch
        self.center = CENTERS[branch]
        self.integ = {"rtol": rtol, "atol": atol}
        self.mesh = mesh
        self.test_names = (
            ("fold", "pitchfork", "period_doubling", "neimark_sacker")
            if kind == "symmetric"
            else ("fold", "period_doubling", "neimark_sacker")
        )

    def at(self, lam):
        return self.params.replace(**{self.vary: float(lam)})

    def residual(self, u, lam):
        seg = shooting.evaluate(self.at(lam), u, self.kind, self.mesh, **self.integ)
        r = shooting.residual(seg, u, self.kind, self.center)
        return (
            r,
            shooting.dense_jacobian(seg, self.kind),
            seg.sensitivities[:, :, PARAM_INDEX[self.vary]].ravel(),
            seg,
        )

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
            return np.array(
                [
                    lm.scaled_det_shift(-1.0),
                    lm.scaled_det_shift(1.0),
                    full.scaled_det_shift(-1.0),
                    math.expm1(full.log_det),
                ]
            )
        return np.array(
            [lm.scaled_det_shift(1.0), lm.scaled_det_shift(-1.0), math.expm1(lm.log_det)]
        )

    def orbit(self, u, lam, seg):
        nodes = np.asarray(u, float).reshape(-1, 2)
        r = shooting.residual(seg, nodes, self.kind, self.center)
        res = shooting.ShootingResult(
            nodes,
            seg.mesh,
            seg,
            float(np.max(np.abs(r))),
            0,
            True,
            "converged",
            seg.nfev,
            self.noise_floor(nodes, seg),
            dict(self.integ),
        )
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
    log_multipliers: np.ndarray | None = None
    segments: np.ndarray | None = None
    #: "stable", "unstable" or "marginal" at each point (``stable`` is True only where
    #: stable), and the error estimates of X, V and the log multipliers (orbits.Orbit)
    stability: np.ndarray | None = None
    X_error: np.ndarray | None = None
    log_multipliers_error: np.ndarray | None = None
    #: its model of the family ({name, model_hash, n_links}: N columns; None: the paper's)
    model: dict | None = None
    #: where the path leaves the half-period symmetry and goes on shot on the full
    #: period: {from, to, at (the value), reason}; None where it keeps one formulation
    formulation_switch: dict | None = None

    def __post_init__(self):
        n = len(self.values)
        width = 2 if self.model is None else self.model["n_links"]
        if self.stability is None:
            self.stability = np.where(np.asarray(self.stable, bool), "stable", "unstable")
        self.stability = np.asarray(self.stability, dtype=str).reshape(n)
        for name in ("X_error", "log_multipliers_error"):
            v = getattr(self, name)
            setattr(
                self,
                name,
                np.full(n, np.nan) if v is None else np.asarray(v, dtype=float).reshape(n),
            )
        if self.log_multipliers is None:
            with np.errstate(divide="ignore"):
                self.log_multipliers = np.log(np.abs(np.asarray(self.multipliers)))
        self.log_multipliers = np.asarray(self.log_multipliers, dtype=float).reshape(n, width)
        # a multiplier that overflowed is inf (its log says so), e.g. after a JSON round trip
        m = np.asarray(self.multipliers, dtype=complex).reshape(n, width)
        m[np.isnan(m) & (self.log_multipliers > 709.0)] = np.inf
        self.multipliers = m
        if self.segments is None:
            self.segments = np.ones(n, dtype=int)
        self.segments = np.asarray(self.segments, dtype=int).reshape(n)

    @property
    def log_spectral_radius(self):
        return self.log_multipliers[:, 0]

    @property
    def period(self):
        """T = 2 pi / omega at each point."""
        omega = self.values if self.vary == "omega" else np.full(len(self), self.fixed["omega"])
        return 2 * math.pi / np.asarray(omega, float)

    @property
    def V_error(self):
        return self.X_error / self.period

    def params(self, i):
        """The field's parameters at point i (a branch in a model parameter: the fixed
        ones, its model there the branch's with ``vary`` at ``values[i]``)."""
        if self.vary not in PARAM_INDEX:
            return Params(**self.fixed)
        return Params(**{**self.fixed, self.vary: float(self.values[i])})

    def unresolved(self, i):
        """Why the orbit at point i is not resolved in double precision, or None: as
        Orbit.unresolved, it passes within orbits.EQUILIBRIUM_RESOLUTION of theta = +-pi/2
        (computed once per point, from its z0; the paper's model only, as ChainOrbit's)."""
        cache = self.__dict__.setdefault("_unresolved", {})
        if self.model is not None:
            return None
        if i not in cache:
            d = (
                equilibrium_distance(self.params(i), self.z0[i], self.kind)
                if np.all(np.isfinite(self.z0[i]))
                else math.nan
            )
            cache[i] = unresolved_reason(d)
        return cache[i]

    def inaccurate(self, i):
        """The values at point i whose error estimate exceeds orbits.ACCURACY of them;
        all of V, X and the multipliers where the orbit is unresolved (Orbit.inaccurate)."""
        if self.unresolved(i):
            return ["V", "X", "log_multipliers"]
        return inaccurate(
            self.X[i], self.X_error[i], self.log_multipliers[i], self.log_multipliers_error[i]
        )

    @classmethod
    def from_orbits(cls, vary, fixed, label, kind, orbits, special_points, stop_reason):
        arr = lambda f, dt=float: np.array([f(o) for o in orbits], dtype=dt)  # noqa: E731
        width = len(orbits[0].z0) if orbits else 2  # N of a model of the family
        return cls(
            vary,
            dict(fixed),
            label,
            kind,
            arr(lambda o: orbit_value(o, vary)),
            np.array([o.z0 for o in orbits]).reshape(-1, width),
            arr(lambda o: o.theta_mean),
            arr(lambda o: o.phi_mean),
            np.array([o.multipliers for o in orbits], dtype=complex).reshape(-1, width),
            arr(lambda o: o.spectral_radius),
            arr(lambda o: o.stable, bool),
            arr(lambda o: o.V),
            arr(lambda o: o.X),
            list(special_points),
            stop_reason,
            np.array([o.log_multipliers for o in orbits], dtype=float).reshape(-1, width),
            arr(lambda o: o.segments, int),
            arr(lambda o: o.stability, str),
            arr(lambda o: o.X_error),
            arr(lambda o: o.log_multipliers_error),
            model_info(getattr(orbits[0], "model", None)) if orbits else None,
        )

    def __len__(self):
        return len(self.values)

    def to_dict(self):
        points = []
        for i in range(len(self)):
            points.append(
                {
                    self.vary: float(self.values[i]),
                    "z0": self.z0[i].tolist(),
                    "theta_mean": float(self.theta_mean[i]),
                    "phi_mean": float(self.phi_mean[i]),
                    "V": float(self.V[i]),
                    "X": float(self.X[i]),
                    # each multiplier null where it over- or underflows
                    "multipliers": [
                        [float(m.real), float(m.imag)] if np.isfinite(m) else None
                        for m in self.multipliers[i]
                    ],
                    "spectral_radius": (
                        float(self.spectral_radius[i])
                        if np.isfinite(self.spectral_radius[i])
                        else None
                    ),
                    "log_spectral_radius": float(self.log_multipliers[i, 0]),
                    "log_multipliers": self.log_multipliers[i].tolist(),
                    "segments": int(self.segments[i]),
                    "stability": str(self.stability[i]),
                    "stable": (None if self.stability[i] == "marginal" else bool(self.stable[i])),
                    "V_error": finite_or_none(self.V_error[i]),
                    "X_error": finite_or_none(self.X_error[i]),
                    "log_multipliers_error": finite_or_none(self.log_multipliers_error[i]),
                    "inaccurate": self.inaccurate(i),
                }
            )
        return {
            "vary": self.vary,
            "fixed": self.fixed,
            "label": self.label,
            "kind": self.kind,
            "stop_reason": self.stop_reason,
            "points": points,
            "special_points": [dict(sp) for sp in self.special_points],
            "formulation_switch": (
                None if self.formulation_switch is None else dict(self.formulation_switch)
            ),
            **({} if self.model is None else {"model": dict(self.model)}),
        }

    def save(self, path):
        """Write the branch to ``path``: .json (the to_dict form) or .npz (arrays); the
        suffix in any case (.JSON too)."""
        path = Path(path)
        if path.suffix.lower() == ".json":
            path.write_text(outputs.dumps(self.to_dict(), indent=1))
        elif path.suffix.lower() == ".npz":
            with open(path, "wb") as f:  # a file object: numpy appends no .npz to .NPZ
                self._save_npz(f)
        else:
            raise ValueError(f"unknown branch file type {path.suffix!r} (use .json or .npz)")

    def _save_npz(self, f):
        np.savez(
            f,
            values=self.values,
            z0=self.z0,
            theta_mean=self.theta_mean,
            phi_mean=self.phi_mean,
            multipliers=self.multipliers,
            spectral_radius=self.spectral_radius,
            stable=self.stable,
            V=self.V,
            X=self.X,
            log_multipliers=self.log_multipliers,
            segments=self.segments,
            stability=self.stability,
            X_error=self.X_error,
            log_multipliers_error=self.log_multipliers_error,
            meta=outputs.dumps({k: v for k, v in self.to_dict().items() if k != "points"}),
        )

    @classmethod
    def load(cls, path):
        """The branch saved in ``path`` (.json or .npz); a missing, truncated or corrupt
        file raises a one-line ValueError naming it."""
        import zipfile

        path = Path(path)
        if path.suffix.lower() not in (".json", ".npz"):
            raise ValueError(f"unknown branch file type {path.suffix!r} (use .json or .npz)")
        try:
            if path.suffix.lower() == ".json":
                d = json.loads(path.read_text())
                pts, model = d["points"], d.get("model")
                width = (model or {}).get("n_links", 2)

                def get(k):
                    return np.array(
                        [np.nan if p[k] is None else p[k] for p in pts],
                        dtype=float,
                    )

                mult = np.array(
                    [
                        [
                            np.nan if m is None else complex(*m)
                            for m in (p["multipliers"] or [None] * width)
                        ]
                        for p in pts
                    ],
                    dtype=complex,
                ).reshape(-1, width)
                # null: overflow (inf) or, with a negative log, underflow (nan)
                rho = np.array(
                    [
                        p["spectral_radius"]
                        if p["spectral_radius"] is not None
                        else np.inf
                        if p.get("log_spectral_radius", 1.0) > 0
                        else np.nan
                        for p in pts
                    ],
                    dtype=float,
                )
                logs = (
                    np.array([p["log_multipliers"] for p in pts], dtype=float)
                    if all("log_multipliers" in p for p in pts)
                    else None
                )
                segs = (
                    np.array([p["segments"] for p in pts], dtype=int)
                    if all("segments" in p for p in pts)
                    else None
                )
                new = all("stability" in p for p in pts)  # files before these fields
                b = cls(
                    d["vary"],
                    dict(d["fixed"]),
                    d["label"],
                    d["kind"],
                    get(d["vary"]),
                    np.array([p["z0"] for p in pts], dtype=float).reshape(-1, width),
                    get("theta_mean"),
                    get("phi_mean"),
                    mult,
                    rho,
                    np.array([bool(p["stable"]) for p in pts], dtype=bool),
                    get("V"),
                    get("X"),
                    list(d["special_points"]),
                    str(d["stop_reason"]),
                    logs,
                    segs,
                    [p["stability"] for p in pts] if new else None,
                    get("X_error") if new else None,
                    get("log_multipliers_error") if new else None,
                    model,
                    d.get("formulation_switch"),
                )
            else:
                with np.load(path, allow_pickle=False) as f:
                    meta = json.loads(str(f["meta"]))
                    model = meta.get("model")
                    width = (model or {}).get("n_links", 2)
                    b = cls(
                        meta["vary"],
                        dict(meta["fixed"]),
                        meta["label"],
                        meta["kind"],
                        f["values"],
                        f["z0"].reshape(-1, width),
                        f["theta_mean"],
                        f["phi_mean"],
                        f["multipliers"].reshape(-1, width),
                        f["spectral_radius"],
                        f["stable"],
                        f["V"],
                        f["X"],
                        list(meta["special_points"]),
                        str(meta["stop_reason"]),
                        *(
                            f.get(k, None)
                            for k in (
                                "log_multipliers",
                                "segments",
                                "stability",
                                "X_error",
                                "log_multipliers_error",
                            )
                        ),
                        model,
                        meta.get("formulation_switch"),
                    )
        except FileNotFoundError:
            raise ValueError(f"{path}: no such branch file") from None
        except (
            OSError,
            EOFError,
            UnicodeDecodeError,
            ValueError,
            KeyError,
            IndexError,
            TypeError,
            AttributeError,
            zipfile.BadZipFile,
        ) as exc:
            why = f"{type(exc).__name__}: {exc}".splitlines()[0][:120]
            raise ValueError(f"{path} is not a readable branch file ({why})") from None
        n = len(b.values)
        if b.vary not in (
            *PARAM_INDEX,
            *(model_parameter_names(b.model["n_links"]) if b.model else ()),
        ) or any(
            len(a) != n
            for a in (
                b.z0,
                b.theta_mean,
                b.phi_mean,
                b.multipliers,
                b.spectral_radius,
                b.stable,
                b.V,
                b.X,
            )
        ):
            raise ValueError(
                f"{path} is not a readable branch file (inconsistent arrays "
                f"or unknown varied parameter)"
            )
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
        if problem.kind == "periodic" and _is_symmetric(
            crossing.point.info, problem.at(crossing.point.lam)
        ):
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
    # a problem of N dimensions (chain.ChainProblem) classifies its own crossings
    classify = getattr(problem, "classify", None) or (lambda *a: _classify(problem, *a))
    n = getattr(problem, "dimension", 2)
    for c in result.crossings:
        kind = classify(result, c)
        if kind is None:
            continue
        out.append(
            {
                "type": kind,
                "value": c.point.lam,
                "index": c.index,
                "z0": c.point.u[:n].tolist(),
                "vary": problem.vary,
                "nodes": c.point.u.tolist(),
                "mesh": list(c.point.info.mesh.fractions),
            }
        )
    return out


def continue_branch(
    params,
    vary,
    to,
    branch="backward",
    kind="symmetric",
    start=None,
    step=0.02,
    step_min=1e-6,
    step_max=None,
    max_points=500,
    rtol=1e-11,
    atol=1e-13,
    progress=None,
    label=None,
    model=None,
):
    """Continue the (symmetric, by default) orbit of ``branch`` from params in ``vary`` to ``to``.

    The branch starts from ``find_orbit`` (or from ``start`` = z0); steps are in the
    arclength of (theta0, phi0, lam) and adapt between ``step_min`` and ``step_max``.
    ``model``: a Model, ModelSpec or model file (None: the paper's); another model is
    continued in N dimensions (chain.continue_branch: ``start`` of N values).  ``vary``
    may be one of the model's own parameters (Model.model_parameter_names: ``lengths[1]``,
    ``stiffness[1]``, ...; the paper's model's too), continued from the model's value,
    in N dimensions (chain.ChainProblem), the branch's ``values`` those of it.
    """
    params = as_params(params)
    chain = as_chain(model, vary)
    _check_vary(vary, chain)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("kind", kind, ("symmetric", "periodic"))
    lam0 = parameter_value(chain, params, vary)
    to = validate.range_end("to", vary, to, lam0)
    if vary not in PARAM_INDEX:
        model_value(chain, vary, to, "to")
    step, step_min, step_max = validate.step_bounds(step, step_min, step_max, abs(to - lam0), 20)
    max_points = validate.max_points(max_points)
    rtol, atol = validate.tolerances(rtol, atol)
    if chain is not None:
        return continue_chain(
            params,
            vary,
            to,
            branch,
            kind,
            start,
            step,
            step_min,
            step_max,
            max_points,
            rtol,
            atol,
            progress,
            label,
            _make_branch,
            model=chain,
        )
    start = None if start is None else validate.point("start", start)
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
    result = continuation(
        problem,
        start,
        lam0,
        to,
        step=step,
        step_min=step_min,
        step_max=step_max,
        max_points=max_points,
        tol=1e-10,
        progress=progress,
        bounds=(min(lam0, to), max(lam0, to)),
    )
    return _make_branch(problem, result, label or branch)


def _make_branch(problem, result, label):
    """The Branch of a continuation result.  It ends before the first point that is not a
    converged orbit (e.g. multipliers not representable), with that as its stop reason:
    nothing of a non-orbit is reported, or counted, as a point of the branch."""
    orbits = []
    for p in result.points:
        o = problem.orbit(p.u, p.lam, p.info)
        if not o.converged:
            if not orbits:
                raise RuntimeError(f"no starting orbit: {o.message}")
            result = ContinuationResult(
                result.points[: len(orbits)],
                [c for c in result.crossings if c.index < len(orbits)],
                f"ended at {problem.vary} = {p.lam:.10g}, where the "
                f"continued point is not a converged orbit "
                f"({o.message})",
                result.steps_rejected,
            )
            break
        orbits.append(o)
    special = _special_points(problem, result)
    for sp in special:
        if sp["type"] == "pitchfork":
            sp["stable_side"] = _stable_side(
                orbits[sp["index"] - 1], orbits[sp["index"]], problem.vary
            )
    fixed = {k: v for k, v in problem.params.as_dict().items() if k != problem.vary}
    return Branch.from_orbits(
        problem.vary, fixed, label, problem.kind, orbits, special, result.stop_reason
    )


def _stable_side(a, b, vary):
    """'above' or 'below' the bifurcation (in the varied parameter): where the orbit is stable."""
    lo, hi = (a, b) if orbit_value(a, vary) < orbit_value(b, vary) else (b, a)
    if hi.stable and not lo.stable:
        return "above"
    if lo.stable and not hi.stable:
        return "below"
    return "neither"


#: the continuation's step floor in transition_numeric: 1e-6 (continue_branch's), or
#: STEP_FLOOR_FRACTION of the search range where that is narrower than 0.1 (a transition at
#: a tiny gamma, e.g. gamma_c ~ 1e-5 near gamma -> 0, has a range far below 1e-5 wide)
STEP_FLOOR_FRACTION = 1e-5


def transition_numeric(
    params, vary, near, branch="backward", window=0.3, step=0.02, rtol=1e-11, atol=1e-13, model=None
):
    """The stability transition of the symmetric orbit of ``branch`` in ``vary`` nearest ``near``.

    The branch is continued over near * (1 -+ window); every change of stability on it is
    located (Brent's method on the test functions) and classified; the change closest
    to ``near`` is returned as a dict (vary, value, method, type, z0, and the multipliers
    at the crossing with its criticality: ``crossing``), or None.  ``model`` and ``vary``
    (a model parameter too): continue_branch's.
    """
    chain = as_chain(model, vary)
    params = as_params(params)
    _check_vary(vary, chain)
    near, lo, hi, step_min = validate.transition_window(
        "near", vary, near, window, STEP_FLOOR_FRACTION
    )
    if vary not in PARAM_INDEX:
        for end in (lo, hi):
            model_value(chain, vary, end, "near")
    step_max = (hi - lo) / 10
    start_model, start = (
        (None, params.replace(**{vary: lo})) if chain is None else moved(chain, params, vary, lo)
    )
    b = continue_branch(
        start,
        vary,
        hi,
        branch,
        step=min(validate.positive("step", step), step_max),
        step_min=step_min,
        step_max=step_max,
        rtol=rtol,
        atol=atol,
        model=start_model,
    )
    found = [sp for sp in b.special_points if sp["type"] != "branch_point"]
    if not found:
        return None
    best = min(found, key=lambda sp: abs(sp["value"] - near))
    if chain is None:
        cross = crossing(params.replace(**{vary: best["value"]}), best, branch, rtol, atol)
    else:
        cross = chain_crossing(
            *moved(chain, params, vary, best["value"]), best, b.kind, CROSSING_TOLERANCE, branch
        )
    return {
        "vary": vary,
        "value": best["value"],
        "method": "numeric",
        "type": best["type"],
        "z0": best["z0"],
        "branch": b,
        "special_point": best,
        "crossing": cross,
    }
