"""The numbers that decide the claims no figure computes (claims.py), as one reproduce step.

Each function adds one entry to ``data`` and states its grid or window, with the reason,
in ``data["choices"]``.  The grids are the same in the quick and the full run (they are
small), so the verdicts cannot depend on the mode.
"""

import math

import numba
import numpy as np

from generated.small_phi import rhs_theta_equation
from generated.variational import rhs_variational

from ..approximations.harmonic import hb1_symmetric
from ..approximations.hbnum import harmonic_balance_orbit
from ..bifurcations.branches import continue_branch
from ..bifurcations.optimize import optimize
from ..bifurcations.speed import optimum
from ..dynamics.orbits import CENTERS, find_orbit
from ..dynamics.simulate import simulate
from ..model.params import Params
from .claims.rules import record_choice as _choice
from .claims.rules import threshold

#: Sec. 1's statics: gamma from near 0 to ten times the paper's largest gamma (1)
STATIC_GAMMAS = tuple(np.logspace(-3, 1, 9))
#: the (beta, gamma) grid of the speed ratio: beta doubling across the atlas window,
#: gamma from below Fig. 4(c)'s 0.06 to Fig. 2's 1; it holds Fig. 5(a) (1, 0.06) and
#: 5(b) (2, 0.3)
SPEED_BETAS = (0.5, 1.0, 2.0, 4.0)
SPEED_GAMMAS = (0.03, 0.06, 0.1, 0.3, 1.0)
#: the omega window of the speed ratio: below every speed optimum of Fig. 5 (2.4 - 3.9) to 30
SPEED_OMEGA = (30.0, 0.7)
#: gamma -> 0 (Sec. 4): from 0.005 to past Fig. 4(b)'s transition (0.074 at omega 10)
OPTIMUM_GAMMAS = (0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.15, 0.2)
#: harmonics of the Eq. 8 solution, and the larger number that shows it converged
SMALL_PHI_HARMONICS = (16, 24)
#: points per Fig. 4 window for the symmetric first-harmonic amplitude
HB_POINTS = 9
#: one step size for every continuation here (omega and beta), in both run modes
STEP = 0.25
#: X over omega (Sec. 3.1): Fig. 5(a)'s beta, gamma, omega from 30 down to 0.1, below the
#: optimum of X (omega ~ 0.3) that no Fig. 5 window holds
DISPLACEMENT_OMEGA = (30.0, 0.1)
#: Eq. 8's periodic orbits along Fig. 4(c)'s line (beta = 1, gamma = 0.06), both sides of
#: Eq. 4's transitions (omega 0.579 and 12.43)
KAPITZA_OMEGAS = (0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0)


def static_stability(data):
    """Sec. 1: at beta = 0 Eq. 4 is autonomous; the largest real part of the Jacobian's
    eigenvalues at (pi, 0) and (0, 0) over STATIC_GAMMAS."""
    out = {"gamma": list(STATIC_GAMMAS), "backward_max_real": [], "forward_max_real": []}
    for g in STATIC_GAMMAS:
        for key, theta in (("backward_max_real", math.pi), ("forward_max_real", 0.0)):
            r = rhs_variational(0.0, theta, 0.0, 0.0, g, 1.0)
            J = np.array([[r[4], r[5]], [r[6], r[7]]])
            out[key].append(float(np.linalg.eigvals(J).real.max()))
    data["static"] = out
    _choice(
        data,
        "static stability (Sec. 1)",
        "gamma = 1e-3 .. 10, 9 values (log-spaced), beta = 0",
        "from near gamma = 0 to ten times the paper's largest gamma",
    )


def symmetric_means(data):
    """Sec. 3.1: the means of the Fig. 2 orbits found without imposing the symmetry
    (F(z) = z from the symmetric orbit moved by 0.05), against (0, 0) and (pi, 0)."""
    out = {"labels": [], "theta_mean_error": [], "phi_mean": [], "converged": []}
    for tag, p in (("2(a)", Params(1.1, 1.0, 2.5)), ("2(b)", Params(10.0, 1.0, 10.0))):
        for branch in ("forward", "backward"):
            o = find_orbit(p, branch, guess=find_orbit(p, branch).z0 + 0.05, method="periodic")
            d = (o.theta_mean - CENTERS[branch] + math.pi) % (2 * math.pi) - math.pi
            out["labels"].append(f"{tag} {branch}")
            out["theta_mean_error"].append(float(abs(d)))
            out["phi_mean"].append(float(o.phi_mean))
            out["converged"].append(bool(o.converged))
    data["symmetric_means"] = out


def _lower_boundary(data, tag):
    """(omega, value) of Fig. 3(tag)'s lower boundary (below the nose), sorted in omega."""
    b = data["fig3"][tag]["boundary"]
    pts = sorted((w, v) for w, v, s in zip(b["omega"], b["value"], b["part"]) if s == "lower")
    return np.array(pts, float).reshape(-1, 2).T


def _branch(params, vary, to, branch):
    return continue_branch(params, vary, to, branch, step_max=STEP, max_points=2000)


def _fastest_stable(br, bounds):
    """|V| at the fastest stable orbit of a branch over ``bounds`` of its varied parameter:
    the refined optimum where it is stable, else the constrained optimum
    (swimcore.optimize, log rho <= -stability_margin) started from the best stable branch
    point, which locates it exactly on the stability boundary where that binds; 0 where no
    orbit of the branch is stable (no stable motion)."""
    o = optimum(br, "V")
    if o["interior"] and o["converged"] and o["stable"]:
        return abs(o["V"])
    q = np.abs(br.V)
    st = np.asarray(br.stable, bool)
    if not st.any():
        return 0.0
    k = int(np.flatnonzero(st)[np.argmax(q[st])])
    r = optimize(
        "speed",
        over=[br.vary],
        bounds=[bounds],
        fixed=dict(br.fixed),
        branch=br.label,
        stable=True,
        margin=threshold("stability_margin"),
        start={br.vary: float(br.values[k])},
        check_boundary=False,
    )
    return max(float(r.value), float(q[k])) if r.feasible and r.converged else float(q[k])


def speed_grid(data):
    """Sec. 3.1 / Fig. 5(b): |V| of the fastest stable backward orbit over that of the
    fastest forward one ("ratio_stable"), and of the fastest backward orbit, stable or not
    (the orbits Fig. 5 draws, its dotted ones included: "ratio_any"), over SPEED_BETAS x
    SPEED_GAMMAS."""
    out = {"beta": [], "gamma": [], "ratio_stable": [], "ratio_any": []}
    w0, w1 = SPEED_OMEGA
    for b in SPEED_BETAS:
        for g in SPEED_GAMMAS:
            p = Params(b, g, w0)
            fwd, bwd = (_branch(p, "omega", w1, br) for br in ("forward", "backward"))
            fastest = _fastest_stable(fwd, (w1, w0))
            out["beta"].append(b)
            out["gamma"].append(g)
            out["ratio_stable"].append(_fastest_stable(bwd, (w1, w0)) / fastest)
            out["ratio_any"].append(float(np.nanmax(np.abs(bwd.V))) / fastest)
    data["speed_grid"] = out
    _choice(
        data,
        "speed ratio grid (backward faster, amplified)",
        f"beta in {SPEED_BETAS} x gamma in {SPEED_GAMMAS}, omega from {w0:g} down to {w1:g}",
        "beta doubling across the atlas window, gamma from below Fig. 4(c)'s to Fig. 2's; "
        "holds Fig. 5(a) and 5(b)'s settings; omega from 0.7, below every speed optimum "
        "(2.4 - 3.9 in Fig. 5), to Fig. 5's 30; where no "
        "backward orbit in the window is stable its stable speed counts as 0 (vacuous); "
        "where the optimum is unstable, the fastest stable orbit is located by "
        "swimcore.optimize over omega (log rho <= -1e-6), on the stability boundary "
        "where that binds",
    )


def gamma_optimum(data):
    """Sec. 4: the backward optimum of V over omega (beta = 1, Fig. 3(b)'s setting) and of
    X over beta (omega = 2, Fig. 5(c)'s), and whether it is stable, for OPTIMUM_GAMMAS."""
    out = {}
    for key, start, vary, to in (
        ("V", lambda g: Params(1.0, g, SPEED_OMEGA[0]), "omega", SPEED_OMEGA[1]),
        ("X", lambda g: Params(0.05, g, 2.0), "beta", 6.0),
    ):
        at, stable = [], []
        for g in OPTIMUM_GAMMAS:
            o = optimum(_branch(start(g), vary, to, "backward"), key)
            at.append(o["value"])
            stable.append(bool(o["stable"] and o["interior"] and o["converged"]))
        out[key] = {"gamma": list(OPTIMUM_GAMMAS), "at": at, "stable": stable}
    w, v = _lower_boundary(data, "b")
    # the stable region of Fig. 3(b) lies below its lower boundary gamma_c(omega)
    out["V"]["fig3b_gamma_c"] = (
        np.interp(out["V"]["at"], w, v, left=np.nan, right=np.nan)
        if w.size
        else np.full(len(OPTIMUM_GAMMAS), np.nan)
    ).tolist()
    data["gamma_optimum"] = out
    _choice(
        data,
        "gamma -> 0 (optimum into the stable region)",
        f"gamma in {OPTIMUM_GAMMAS}; V over omega in [{SPEED_OMEGA[1]:g}, "
        f"{SPEED_OMEGA[0]:g}] at beta = 1; X over beta in [0.05, 6] at omega = 2",
        "from near 0 to past Fig. 4(b)'s transition gamma = 0.074; beta = 1 is Fig. 3(b)'s, "
        "omega = 2 Fig. 5(c)'s",
    )


def _theta_samples(params, z0, m, angle="theta"):
    tr = simulate(params, z0, 1, samples_per_period=m)
    return getattr(tr, angle)[:-1] if tr.success else np.full(m, np.nan)


def _eq8_theta(sol, m):
    """theta(t) of an N-harmonic solution at m equally spaced times over one period."""
    c = sol.coefficients[0]
    wt = 2 * math.pi * np.arange(m) / m
    th = np.full(m, c[0])
    for k in range(1, (len(c) - 1) // 2 + 1):
        th += c[2 * k - 1] * np.cos(k * wt) + c[2 * k] * np.sin(k * wt)
    return th


def small_phi(data):
    """Sec. 3.2: theta(t) of Eq. 8 (the small-phi reduction, N-harmonic balance) against
    theta(t) of the full Eq. 4 orbit, at the paper's parameter points."""
    points = [("2(a)", Params(1.1, 1.0, 2.5)), ("2(b)", Params(10.0, 1.0, 10.0))]
    for tag, f in data["fig4"].items():
        fixed = Params(**{**f["fixed"], f["vary"]: f["window"][0]})
        points.append((f"4({tag}) start", fixed))
        points.append(
            (f"4({tag}) transition", fixed.replace(**{f["vary"]: f["pitchfork_list"][-1]["value"]}))
        )
    out = {"labels": [], "error": [], "converged": [], "phi_max": []}
    m = 256
    for label, p in points:
        for branch in ("forward", "backward"):
            o = find_orbit(p, branch)
            sols = [harmonic_balance_orbit(p, n, branch, model="eq8") for n in SMALL_PHI_HARMONICS]
            th4 = _theta_samples(p, o.z0, m) if o.converged else np.full(m, np.nan)
            th8, th8_fine = (_eq8_theta(s, m) for s in sols)
            amp = 0.5 * (th4.max() - th4.min())
            ok = (
                o.converged
                and all(s.converged for s in sols)
                and np.max(np.abs(th8 - th8_fine)) < 1e-3 * amp
            )
            err = float(np.max(np.abs(th8_fine - th4)) / amp) if ok else None
            out["labels"].append(f"{label} {branch}")
            out["phi_max"].append(
                float(np.max(np.abs(_theta_samples(p, o.z0, m, "phi"))))
                if o.converged
                else math.nan
            )
            out["error"].append(err)
            out["converged"].append(bool(ok))
    data["small_phi"] = out
    _choice(
        data,
        "small-phi reduction (Eq. 8 vs Eq. 4)",
        f"Fig. 2(a), 2(b), the Fig. 4 starting points and transitions; N = "
        f"{SMALL_PHI_HARMONICS[1]} harmonics (converged: N = {SMALL_PHI_HARMONICS[0]} "
        "within 1e-3 of the amplitude), 256 samples",
        "the parameter points the paper computes on; the Eq. 8 solution's own error is "
        "far below the 5 % threshold",
    )


def hb_symmetric(data):
    """Sec. 3.2: the first-harmonic amplitude of theta on the symmetric backward orbit,
    Eq. 12 (a0 = 0) against the numerical orbit's first Fourier coefficient."""
    out = {}
    m = 256
    wt = 2 * math.pi * np.arange(m) / m
    for tag, f in data["fig4"].items():
        xs = np.linspace(*f["window"], HB_POINTS)
        num, hb, mean = [], [], []
        for x in xs:
            p = Params(**{**f["fixed"], f["vary"]: float(x)})
            o = find_orbit(p, "backward")
            mean.append(float(o.theta_mean) if o.converged else math.nan)
            th = _theta_samples(p, o.z0, m) - math.pi if o.converged else np.full(m, np.nan)
            num.append(float(2 * abs(np.mean(th * np.exp(-1j * wt)))))
            (a1, b1), ok = hb1_symmetric(p)
            hb.append(float(math.hypot(a1, b1)) if ok else math.nan)
        out[tag] = {
            "vary": f["vary"],
            "values": xs.tolist(),
            "numeric_amplitude": num,
            "hb_amplitude": hb,
            "numeric_theta_mean": mean,
        }
    data["hb_symmetric"] = out
    _choice(
        data,
        "symmetric first harmonic (Eq. 12, a0 = 0)",
        f"{HB_POINTS} equally spaced points across each Fig. 4 window",
        "both sides of each transition",
    )


def displacement_omega(data):
    """Sec. 3.1: the optimum of |X| over omega on the forward and backward branches at Fig.
    5(a)'s beta = 1, gamma = 0.06, omega over DISPLACEMENT_OMEGA."""
    w0, w1 = DISPLACEMENT_OMEGA
    out = {}
    for branch in ("forward", "backward"):
        o = optimum(_branch(Params(1.0, 0.06, w0), "omega", w1, branch), "X")
        out[branch] = {k: o[k] for k in ("value", "X", "interior", "converged", "stable")}
    data["displacement_omega"] = out
    _choice(
        data,
        "X over omega (Sec. 3.1)",
        f"beta = 1, gamma = 0.06 (Fig. 5(a)'s), omega from {w0:g} down to {w1:g}",
        "the optimum of X lies near omega ~ 0.3, below "
        "every Fig. 5 window; the window reaches a factor 3 below it",
    )


def pitchfork_multipliers(data):
    """Fig. 4(d-f): the leading Floquet multiplier (largest modulus) of the backward orbit on
    both sides of each Fig. 4 pitchfork (the varied parameter times 1 -+ 1e-3)."""
    rows = []
    for tag, f in data["fig4"].items():
        for pf in f["pitchfork_list"]:
            lead = []
            for s in (1 - 1e-3, 1 + 1e-3):
                p = Params(**{**f["fixed"], f["vary"]: pf["value"] * s})
                m = np.asarray(find_orbit(p, "backward").multipliers, complex)
                k = int(np.argmax(np.abs(m)))
                lead.append([float(m[k].real), float(m[k].imag)])
            rows.append({"figure": f"4({tag})", "value": pf["value"], "leading": lead})
    data["pitchfork_multipliers"] = rows


@numba.njit(cache=True)
def _eq8_step(t, y, beta, gamma, omega):
    """Eq. 8 as a first-order system in (theta, thetadot) with its variational equations
    (Jacobian by central differences of step 1e-7): y = (theta, thetadot, Phi row-major)."""
    h = 1e-7
    th, thd = y[0], y[1]
    f = rhs_theta_equation(t, th, thd, beta, gamma, omega)
    a = rhs_theta_equation(t, th + h, thd, beta, gamma, omega)
    b = rhs_theta_equation(t, th - h, thd, beta, gamma, omega)
    c = rhs_theta_equation(t, th, thd + h, beta, gamma, omega)
    d = rhs_theta_equation(t, th, thd - h, beta, gamma, omega)
    j10, j11 = (a[1] - b[1]) / (2 * h), (c[1] - d[1]) / (2 * h)
    out = np.empty(6)
    out[0], out[1] = f[0], f[1]
    for k in range(2):  # d Phi / dt = J Phi, J = [[0, 1], [j10, j11]]
        out[2 + k] = y[4 + k]
        out[4 + k] = j10 * y[2 + k] + j11 * y[4 + k]
    return out


@numba.njit(cache=True)
def eq8_monodromy(theta0, thetadot0, beta, gamma, omega, n):
    """The monodromy matrix of Eq. 8 over one period from (theta0, thetadot0): classical
    Runge-Kutta with ``n`` equal steps."""
    T = 2 * math.pi / omega
    h = T / n
    y = np.array([theta0, thetadot0, 1.0, 0.0, 0.0, 1.0])
    for i in range(n):
        t = i * h
        k1 = _eq8_step(t, y, beta, gamma, omega)
        k2 = _eq8_step(t + h / 2, y + h / 2 * k1, beta, gamma, omega)
        k3 = _eq8_step(t + h / 2, y + h / 2 * k2, beta, gamma, omega)
        k4 = _eq8_step(t + h, y + h * k3, beta, gamma, omega)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y[2:].reshape(2, 2)


#: Runge-Kutta steps per period for Eq. 8's monodromy, and per unit time at least (the
#: damping 12 of Eq. 8 sets the scale: 12 h <= 0.01)
EQ8_STEPS, EQ8_STEPS_PER_TIME = 4000, 1200


def eq8_orbit_start(params, branch):
    """(theta, thetadot) at t = 0 of Eq. 8's periodic orbit of ``branch`` from its
    N-harmonic solution (SMALL_PHI_HARMONICS[1]), None where it does not converge."""
    sol = harmonic_balance_orbit(params, SMALL_PHI_HARMONICS[1], branch, model="eq8")
    if not sol.converged:
        return None
    c = sol.coefficients[0]
    n = (len(c) - 1) // 2
    return (
        c[0] + sum(c[2 * k - 1] for k in range(1, n + 1)),
        sum(k * params.omega * c[2 * k] for k in range(1, n + 1)),
    )


def eq8_radius(params, branch):
    """The spectral radius of Eq. 8's periodic orbit of ``branch``; NaN where its harmonic
    balance does not converge."""
    z = eq8_orbit_start(params, branch)
    if z is None:
        return math.nan
    n = max(EQ8_STEPS, int(EQ8_STEPS_PER_TIME * 2 * math.pi / params.omega))
    M = eq8_monodromy(z[0], z[1], *params.as_tuple(), n)
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def _eq8_jacobian(theta, params):
    """The Jacobian of Eq. 8 (first-order form) at the equilibrium (theta, 0)."""
    y = np.array([theta, 0.0, 1.0, 0.0, 0.0, 1.0])
    return _eq8_step(0.0, y, *params.as_tuple())[2:].reshape(2, 2)


def kapitza(data):
    """Sec. 3.2 after Eq. 8 (the Kapitza analogy, for Eq. 8 itself): at beta = 0 the largest
    real part of the eigenvalues of Eq. 8 linearised at theta = 0 and pi (STATIC_GAMMAS);
    for beta > 0 the spectral radius of Eq. 8's forward and backward orbits along Fig. 4(c)'s
    line at KAPITZA_OMEGAS."""
    out = {"gamma": list(STATIC_GAMMAS), "forward_max_real": [], "backward_max_real": []}
    for g in STATIC_GAMMAS:
        p = Params(0.0, g, 1.0)
        for key, theta in (("forward_max_real", 0.0), ("backward_max_real", math.pi)):
            out[key].append(float(np.linalg.eigvals(_eq8_jacobian(theta, p)).real.max()))
    out["omega"] = list(KAPITZA_OMEGAS)
    for branch in ("forward", "backward"):
        out[f"{branch}_rho"] = [eq8_radius(Params(1.0, 0.06, w), branch) for w in KAPITZA_OMEGAS]
    data["kapitza"] = out
    _choice(
        data,
        "Kapitza statements for Eq. 8",
        f"beta = 0: gamma as static stability; "
        f"beta = 1, gamma = 0.06 (Fig. 4(c)'s line), omega in {KAPITZA_OMEGAS}; Eq. 8's "
        f"orbits from {SMALL_PHI_HARMONICS[1]}-harmonic balance, multipliers from the "
        "variational equations (classical Runge-Kutta, at least 4000 steps a period and 1200 "
        "per unit time)",
        "Fig. 4(c)'s line holds both of Eq. 4's backward transitions (omega 0.579, 12.43)",
    )


def _forward_radius(ds):
    """The forward spectral radius over the atlas, counted at the claims' stability margin."""
    margin = threshold("stability_margin")
    rho = np.exp(ds["forward_log_spectral_radius"].where(ds["forward_converged"]))
    k = np.unravel_index(int(np.nanargmax(rho.values)), rho.shape)
    r = rho.values
    return {
        "n": int(r.size),
        "stable": int((r < 1 - margin).sum()),
        "unstable": int((r > 1 + margin).sum()),
        "undecided": int((~(np.abs(r - 1) > margin)).sum()),
        "unconverged": int(np.isnan(r).sum()),
        "max": float(np.nanmax(r)),
        "worst": ", ".join(f"{d} = {float(ds[d][i]):.4g}" for d, i in zip(rho.dims, k)),
    }


def _speed_elasticity(ds):
    """|d ln |V| / d ln gamma| of both orbits between the atlas's gamma = 0.06 and 0.1,
    counted at the claims' 'sensitive' threshold."""
    el = []
    for b in ("forward", "backward"):
        v = np.abs(ds[f"{b}_V"].where(ds[f"{b}_converged"]))
        lo, hi = v.sel(gamma=0.06), v.sel(gamma=0.1)
        el.append((np.log(hi / lo) / math.log(0.1 / 0.06)).values.ravel())
    e = np.abs(np.concatenate(el))
    f = e[np.isfinite(e)]
    stats = (float(f.min()), float(f.max()), float(np.median(f))) if f.size else (math.nan,) * 3
    return {
        "n": int(f.size),
        "elastic": int((f > threshold("sensitive")).sum()),
        "undecided": int(e.size - f.size),
        **dict(zip(("min", "max", "median"), stats)),
    }


def sensitivity(out, data):
    """Sec. 4: elasticities in gamma of the transition frequency (Fig. 3(b)'s lower
    boundary, central differences along the curve) and of |V| (the atlas); and the
    forward radius over the atlas (atlas.nc, read back with xarray, opened once)."""
    import xarray as xr

    w, g = np.log(_lower_boundary(data, "b"))
    e = (w[2:] - w[:-2]) / (g[2:] - g[:-2]) if len(w) > 2 else np.array([])
    with xr.open_dataset(out / "atlas.nc") as ds:
        data["atlas"]["forward_radius"] = _forward_radius(ds)
        speed = _speed_elasticity(ds)
    data["sensitivity"] = {
        "transition_omega": np.exp(w[1:-1]).tolist(),
        "transition_elasticity": e.tolist(),
        "speed": speed,
    }
    _choice(
        data,
        "gamma sensitivity",
        "d ln omega_c / d ln gamma along Fig. 3(b)'s lower "
        "boundary; d ln |V| / d ln gamma between the atlas's gamma = 0.06 and 0.1 at every "
        "(beta, omega)",
        "the transition and the speed are what the paper computes",
    )


def evidence(out, cfg, data):
    """The reproduce step: every entry above (after the figures and the atlas)."""
    static_stability(data)
    symmetric_means(data)
    data["forward_branch_radii"] = [f["forward_max_radius"] for f in data["fig4"].values()] + [
        data["fig5"][t]["forward_max_radius"] for t in "abc"
    ]
    sensitivity(out, data)
    hb_symmetric(data)
    small_phi(data)
    gamma_optimum(data)
    speed_grid(data)
    displacement_omega(data)
    pitchfork_multipliers(data)
    kapitza(data)
