"""The step-out frequency of a rotating field (docs/attractors.md, 'Step-out').

A model of the family with ellipticity 1 and gamma = 0 (``swimcore.Model(ellipticity=1.0)``)
sees B(t) = beta (cos omega t, sin omega t): a field of constant size turning at omega.
Below the step-out frequency omega_s(beta) the swimmer turns with it, *synchronously*:
a stable fixed point of the stroboscopic map F on which theta advances exactly 2 pi per
period (attractors' type ``tumbling``, winding 1).  Above it the swimmer slips behind the
field: theta advances less than 2 pi per period on average, on an invariant circle of F
(``quasi-periodic``, winding < 1).

The field turns uniformly, so in the frame turning with it the flow is autonomous: the
synchronous orbit is an equilibrium there, and omega_s is where it meets its saddle
partner (a saddle-node, the multiplier of F reaching +1).  Two computations locate it:

- :func:`fold`: the synchronous orbit, continued in omega from low omega by Newton on
  F(z) = z + (2 pi, 0) (strobe.newton_periodic), then the saddle-node solved as the
  extended system F(z) - z - (2 pi, 0) = 0, det(DF(z) - I) = 0 in (theta, phi, omega);
- :func:`bisect`: bisection in omega on the attractor classification of a grid of initial
  conditions (attractors.classify on the model's map: synchronous where a tumbling
  attractor of winding 1 is found).

The rigid limit (:func:`rigid_step_out`): a rigid straight chain of total length L in
resistive force theory turns about its centre against the drag torque c_n L^3 / 12 *
thetadot (the links' own c_n l_i^3 / 12 and their arms, docs/models.md 'Drag'), driven by
the magnetic torque beta |sum_i M_i e^(i alpha_i)| sin(omega t - theta - arg): it keeps up
while the torque's maximum can balance the drag of turning at omega,

    omega_s = 12 beta |sum_i M_i e^(i alpha_i)| / (c_n L^3)   (3 beta / 4 for the paper's chain),

which a flexible chain approaches where its joint is stiff against the field (beta -> 0:
the joint's deflection phi is O(beta)).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..common import validate
from ..dynamics import nlink, shooting
from ..model import Model
from ..model.params import Params
from .attractors import classify, search_settings
from .strobe import TWO_PI, ModelMap, newton_periodic

__all__ = [
    "StepOut",
    "bisect",
    "fold",
    "rigid_step_out",
    "rotating_model",
    "step_out",
    "synchronous_orbit",
]

#: the coarse search of the bisection (k = 1 alone: the synchronous orbit has period 1)
BISECT_SEARCH = {
    "grid": (2, 2),
    "transient": 200,
    "k_max": 1,
    "record": 200,
    "lyapunov_periods": 200,
}


def rotating_model(model=None):
    """The model (default: the paper's chain in a rotating field, ellipticity 1), checked:
    two links and ellipticity 1."""
    model = Model(ellipticity=1.0) if model is None else nlink.as_model(model)
    if model.spec.ellipticity != 1.0:
        raise validate.ArgumentError(
            "model",
            f"must be in a rotating field (ellipticity 1), "
            f"{model.name!r} has ellipticity "
            f"{model.spec.ellipticity:g}",
        )
    return model


def rigid_step_out(beta, model=None):
    """omega_s of the rigid straight chain (module docstring):
    12 beta |sum M_i e^(i alpha_i)| / (c_n L^3)."""
    s = rotating_model(model).spec
    net = abs(
        sum(
            m * complex(math.cos(a), math.sin(a))
            for m, a in zip(s.magnetization, s.magnetization_angle)
        )
    )
    return 12.0 * validate.positive("beta", beta) * net / (s.drag_ratio * sum(s.lengths) ** 3)


def _params(beta, omega):
    return Params(beta, 0.0, omega)


def synchronous_orbit(beta, omega, guess, model=None, tol=1e-10):
    """The synchronous orbit at (beta, omega) by Newton on F(z) = z + (2 pi, 0) from
    ``guess``: (z, log moduli of its two multipliers) or None where Newton fails or the
    orbit found does not advance by one turn."""
    fmap = ModelMap(_params(beta, omega), rotating_model(model))
    try:
        z, J, logdet, _, _, ok = newton_periodic(fmap, [guess], tol)
    except (shooting.IntegrationError, ArithmeticError, np.linalg.LinAlgError):
        return None
    if not ok or round((fmap.linear(z[0])[0][0] - z[0, 0]) / TWO_PI) != 1:
        return None
    return z[0], nlink.log_floquet(J[0], float(logdet[0]))[1]


def _rigid_guess(beta, omega, model):
    """The rigid chain's synchronous phase: theta(0) = -asin(omega / omega_s) (the field
    along +x at t = 0, the chain lagging behind it), phi = 0."""
    lag = math.asin(min(1.0, omega / rigid_step_out(beta, model)))
    return np.array([-lag, 0.0])


def _gap(fmap, z):
    """det(DF(z) - I): zero where a multiplier of F is +1."""
    _, J, _ = fmap.linear(z)
    return float(np.linalg.det(J - np.eye(2)))


@dataclass
class StepOut:
    """omega_s at one beta by both methods, with the rigid chain's."""

    beta: float
    omega_fold: float = math.nan  # the saddle-node of the synchronous orbit
    z_fold: np.ndarray | None = None
    fold_residual: float = math.nan
    omega_bisect: float = math.nan  # the classification's bisection
    bisect_bracket: tuple = (math.nan, math.nan)
    omega_rigid: float = math.nan
    branch: list = field(default_factory=list)  # (omega, theta0, phi0, log mu1) continued

    def to_dict(self):
        return {
            "beta": self.beta,
            "omega_fold": self.omega_fold,
            "z_fold": None if self.z_fold is None else [float(v) for v in self.z_fold],
            "fold_residual": self.fold_residual,
            "omega_bisect": self.omega_bisect,
            "bisect_bracket": list(self.bisect_bracket),
            "omega_rigid": self.omega_rigid,
        }


def fold(beta, model=None, start=0.5, tol=1e-10, max_iter=30):
    """omega_s(beta) as the saddle-node of the synchronous orbit (module docstring):
    continued in omega from ``start`` x the rigid omega_s (the orbit from the rigid guess),
    the step halved where Newton fails, until its leading multiplier is above 0.8 (or the
    step is below 1e-4 of omega), then Newton on the extended system (the det's gradient by
    central differences).  Returns (omega_s, z, residual, branch points); ArithmeticError
    where no fold is found."""
    model = rotating_model(model)
    rigid = rigid_step_out(beta, model)
    omega = validate.positive("start", start, 1.0) * rigid
    z = _rigid_guess(beta, omega, model)
    branch, step = [], 0.1 * rigid
    while True:
        got = synchronous_orbit(beta, omega, z, model)
        if got is None:
            if not branch:
                raise ArithmeticError(
                    f"no synchronous orbit at beta = {beta:g}, omega = "
                    f"{omega:g} from the rigid chain's phase"
                )
            omega, z = branch[-1][0], np.array(branch[-1][1:3])
            step /= 2
        else:
            z = got[0]
            branch.append((omega, float(z[0]), float(z[1]), float(got[1][0])))
            if got[1][0] > math.log(0.8):
                break
        if step < 1e-4 * omega:
            break
        omega += step
    # Newton on (F(z) - z - (2 pi, 0), det(DF - I)) in (theta, phi, omega)
    u = np.array([z[0], z[1], omega])
    res = math.inf
    for _ in range(max_iter):
        p = _params(beta, u[2])
        fz, M, sens = nlink.stroboscopic_map(p, u[:2], model=model)
        r = np.append(fz - u[:2] - np.array([TWO_PI, 0.0]), np.linalg.det(M - np.eye(2)))
        res = float(np.max(np.abs(r)))
        if res < tol:
            return float(u[2]), u[:2].copy(), res, branch
        grad = np.empty(3)
        for j in range(3):
            h = 1e-6 * max(1.0, abs(u[j]))
            e = np.zeros(3)
            e[j] = h
            grad[j] = (
                _gap(ModelMap(_params(beta, u[2] + e[2]), model), u[:2] + e[:2])
                - _gap(ModelMap(_params(beta, u[2] - e[2]), model), u[:2] - e[:2])
            ) / (2 * h)
        A = np.zeros((3, 3))
        A[:2, :2], A[:2, 2], A[2] = M - np.eye(2), sens[:, 2], grad
        u = u - np.linalg.solve(A, r)
    raise ArithmeticError(
        f"the saddle-node at beta = {beta:g} did not converge (residual {res:.1e})"
    )


def synchronous(beta, omega, model=None, **search):
    """Whether the classification of a grid of initial conditions at (beta, omega) finds a
    tumbling attractor of winding 1 (the synchronous orbit), and the classification."""
    s = search_settings(**{**BISECT_SEARCH, **search})
    r = classify(ModelMap(_params(beta, omega), rotating_model(model)), s)
    return any(a.type == "tumbling" and a.k == 1 and a.winding == 1.0 for a in r.attractors), r


def bisect(beta, lo, hi, model=None, rtol=1e-3, **search):
    """omega_s(beta) by bisection on :func:`synchronous` between lo (synchronous) and hi
    (not), to a bracket of relative width ``rtol``: (midpoint, (lo, hi))."""
    model = rotating_model(model)
    if not synchronous(beta, lo, model, **search)[0]:
        raise ArithmeticError(f"omega = {lo:g} is not synchronous at beta = {beta:g}")
    if synchronous(beta, hi, model, **search)[0]:
        raise ArithmeticError(f"omega = {hi:g} is synchronous at beta = {beta:g}")
    while hi - lo > rtol * lo:
        mid = 0.5 * (lo + hi)
        if synchronous(beta, mid, model, **search)[0]:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi), (lo, hi)


def step_out(beta, model=None, bisection=True, rtol=1e-3, **search):
    """omega_s at ``beta`` by the saddle-node (:func:`fold`) and, with ``bisection``, by
    bisecting the classification within 5 % of it (:func:`bisect`): a :class:`StepOut`."""
    model = rotating_model(model)
    beta = validate.positive("beta", beta)
    out = StepOut(beta, omega_rigid=rigid_step_out(beta, model))
    out.omega_fold, out.z_fold, out.fold_residual, out.branch = fold(beta, model)
    if bisection:
        out.omega_bisect, out.bisect_bracket = bisect(
            beta, 0.95 * out.omega_fold, 1.05 * out.omega_fold, model, rtol, **search
        )
    return out


def winding(beta, omega, model=None, **search):
    """The mean turns of theta per period of the attractors at (beta, omega) (the
    classification's winding: 1 on the synchronous orbit), [(type, winding, share)]."""
    _, r = synchronous(beta, omega, model, **search)
    n = r.coverage["initial_conditions"]
    return [(a.type, a.winding, a.count / n) for a in r.attractors]


#: the figure's field strengths (log-spaced over the step-out's range) and speed ratios
FIGURE_BETAS = tuple(float(b) for b in np.geomspace(0.01, 3.0, 12))
FIGURE_RATIOS = tuple(float(r) for r in np.linspace(0.6, 2.0, 12))


def figure(
    path,
    betas=FIGURE_BETAS,
    bisected=(0.1, 1.0, 3.0),
    windings=(0.4, 4.0),
    ratios=FIGURE_RATIOS,
    model=None,
):
    """docs/attractors.md's step-out figure: (a) omega_s(beta) / beta by the saddle-node
    at ``betas``, by bisection at ``bisected``, and the rigid chain's 3/4; (b) the winding
    number against omega / omega_s at ``windings`` (beta), the classification's, with the
    rigid chain's Adler law 1 - sqrt(1 - (omega_s / omega)^2) above the step-out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    model = rotating_model(model)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    folds = [fold(b, model)[0] for b in betas]
    ax.semilogx(
        betas, np.array(folds) / np.array(betas), "o-", label="saddle-node of the synchronous orbit"
    )
    for b in bisected:
        w = fold(b, model)[0]
        mid, (lo, hi) = bisect(b, 0.93 * w, 1.05 * w, model)
        ax.errorbar(
            [b],
            [mid / b],
            yerr=[[(mid - lo) / b], [(hi - mid) / b]],
            fmt="s",
            color="C3",
            ms=7,
            mfc="none",
            label="bisection of the classification" if b == bisected[0] else None,
        )
    ax.axhline(
        rigid_step_out(1.0, model), color="k", ls="--", label="rigid chain 12 |M| / (c_n L^3) = 3/4"
    )
    ax.set_xlabel("beta")
    ax.set_ylabel("omega_s / beta")
    ax.set_title("(a) step-out of the rotating field (gamma = 0)")
    ax.legend(fontsize=8)
    for j, b in enumerate(windings):
        w = fold(b, model)[0]
        got = [(x, winding(b, x * w, model)) for x in ratios]
        pts = [(x, wi, t) for x, atts in got for t, wi, _ in atts]
        for t, mk in (("tumbling", "o"), ("quasi-periodic", "^")):
            sel = [(x, wi) for x, wi, tt in pts if tt == t]
            if sel:
                bx.plot(
                    *zip(*sel),
                    mk,
                    color=f"C{j}",
                    mfc="none" if t == "tumbling" else None,
                    label=f"beta = {b:g}: {t}",
                )
    x = np.linspace(1.0, max(ratios), 200)
    bx.plot(x, 1 - np.sqrt(1 - 1 / x**2), "k--", lw=1, label="rigid chain (Adler)")
    bx.axvline(1.0, color="0.6", lw=0.8)
    bx.set_xlabel("omega / omega_s(beta)")
    bx.set_ylabel("winding (turns of theta per period)")
    bx.set_title("(b) synchronous below, quasi-periodic above")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return dict(zip((float(b) for b in betas), folds))
