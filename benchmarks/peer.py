"""Benchmark: swimcore's orbits against a hand-written peer.

    python benchmarks/peer.py [--repeats N]

In one run, on the Fig. 2 cases from guesses 0.02 away, rtol 1e-11 / atol 1e-13:

- one orbit: ``swimcore.find_orbit`` (compiled Newton on the half-period map), the same
  Newton step by step in Python with every evaluation integrating the full variational
  system (``shooting.newton_python``, the slow reference path), a numbalsoda peer (Newton
  on the half-period map with numbalsoda's DOP853 and a numba cfunc right-hand side with
  the 2 x 2 variational equations) and scipy (fsolve on solve_ivp DOP853,
  ``swimcore.dynamics.reference``);
- the compiled call alone (find_orbit without any Python around it: its floor on the
  present path of evaluations) and the right-hand sides each evaluates (each of
  swimcore's evaluations costs about 0.8 of numbalsoda's, the map timings below);
- one stroboscopic map with its monodromy at rtol 1e-10 (and the state alone): swimcore's
  compiled integrator at the MONODROMY and FULL levels (and STATE, REDUCED) against
  numbalsoda's DOP853 on the same outputs (MONODROMY and REDUCED), with their ratios.

numbalsoda is optional (it needs a Fortran compiler to build): without it its columns are
skipped with a message.  Timings are medians of many repeats; on a shared machine compare
the ratios, which come from the same run.
"""

import argparse
import math
import sys

import numpy as np
from timing import median_time, median_times

from swimcore import Params, find_orbit
from swimcore.dynamics import reference as ref
from swimcore.dynamics import shooting
from swimcore.dynamics.integrate import (
    FULL,
    MONODROMY,
    REDUCED,
    STATE,
    initial_state,
    integrate_level,
)
from swimcore.dynamics.shooting import kernel

CASES = [("Fig. 2(a)", Params(1.1, 1.0, 2.5)), ("Fig. 2(b)", Params(10.0, 1.0, 10.0))]
RTOL, ATOL = 1e-11, 1e-13

try:
    import numbalsoda
except ImportError:  # pragma: no cover - depends on the machine
    numbalsoda = None


def make_peer():
    """The numbalsoda peer: (half-period Newton, map with monodromy, map of the state)."""
    import numba
    from numbalsoda import dop853, lsoda_sig

    from generated.model import rhs
    from generated.variational import rhs_variational

    @numba.cfunc(lsoda_sig)
    def f_var(t, u, du, p):
        u_, du_, p_ = numba.carray(u, (6,)), numba.carray(du, (6,)), numba.carray(p, (3,))
        r = rhs_variational(t, u_[0], u_[1], p_[0], p_[1], p_[2])
        du_[0], du_[1] = r[0], r[1]
        for k in range(2):
            du_[2 + k] = r[4] * u_[2 + k] + r[5] * u_[4 + k]
            du_[4 + k] = r[6] * u_[2 + k] + r[7] * u_[4 + k]

    @numba.cfunc(lsoda_sig)
    def f_state(t, u, du, p):
        u_, du_, p_ = numba.carray(u, (2,)), numba.carray(du, (2,)), numba.carray(p, (3,))
        r = rhs(t, u_[0], u_[1], p_[0], p_[1], p_[2])
        du_[0], du_[1] = r[0], r[1]

    var_ptr, state_ptr = f_var.address, f_state.address

    def flow(z, t1, p, rtol, atol):
        u0 = np.array([z[0], z[1], 1.0, 0.0, 0.0, 1.0])
        u, ok = dop853(var_ptr, u0, np.array([0.0, t1]), data=p, rtol=rtol, atol=atol)
        return u[-1], ok

    def newton(params, z, center, tol=1e-10, max_iter=30):
        p = np.array(params.as_tuple())
        t1 = params.period / 2
        for _ in range(max_iter):
            u, _ok = flow(z, t1, p, RTOL, ATOL)
            r = np.array([u[0] - (2 * center - z[0]), u[1] + z[1]])
            if np.max(np.abs(r)) <= tol:
                return z, True
            J = u[2:6].reshape(2, 2) + np.eye(2)
            z = z - np.linalg.solve(J, r)
        return z, False

    def strobe(params, z, rtol, atol, state_only=False):
        p = np.array(params.as_tuple())
        if state_only:
            return dop853(
                state_ptr,
                np.asarray(z, float),
                np.array([0.0, params.period]),
                data=p,
                rtol=rtol,
                atol=atol,
            )
        return flow(z, params.period, p, rtol, atol)

    return newton, strobe


def peer_evaluations(params, z, center, tol=1e-10, max_iter=30):
    """(evaluations, right-hand sides) of the peer's Newton from z: its iterates, each
    integrated by swimcore's DOP853 at the peer's tolerances (numbalsoda does not count its
    right-hand sides; the two DOP853s take about the same steps)."""
    t1, p = params.period / 2, params.as_tuple()
    nfev = 0
    for k in range(1, max_iter + 1):  # noqa: B007 (k, the count, is returned)
        y, _, _, _, nf = integrate_level(
            initial_state(z, MONODROMY),
            0.0,
            t1,
            *p,
            MONODROMY,
            6,
            RTOL,
            ATOL,
            10**6,
            np.empty(0),
            np.empty((0, 22)),
        )
        nfev += nf
        r = np.array([y[0] - (2 * center - z[0]), y[1] + z[1]])
        if np.max(np.abs(r)) <= tol:
            break
        z = z - np.linalg.solve(y[2:6].reshape(2, 2) + np.eye(2), r)
    return k, nfev


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=200, help="repeats of each timing")
    args = ap.parse_args(argv)
    peer = None
    if numbalsoda is None:
        print(
            "numbalsoda is not installed (it needs a Fortran compiler to build): its "
            "columns are skipped",
            file=sys.stderr,
        )
    else:
        peer = make_peer()
    n = args.repeats
    print(
        f"one orbit from a guess 0.02 away (rtol {RTOL:g}), medians of {n} rounds (each "
        "calling every method once in turn):"
    )
    print(
        f"  {'case':10} {'branch':9} {'find_orbit':>11} {'newton':>9} {'Python newton':>14} "
        f"{'numbalsoda':>11} {'scipy':>9}  ratios: Python/compiled newton, "
        "find_orbit/numbalsoda, newton/numbalsoda, scipy/find_orbit"
    )
    goals = []
    for label, p in CASES:
        for branch in ("forward", "backward"):
            c = 0.0 if branch == "forward" else math.pi
            o = find_orbit(p, branch)
            g = o.z0 + 0.02
            a = (g, p.period / 2, True, c, *p.as_tuple(), math.nan, 30, RTOL, ATOL, 200_000)
            fns = [
                lambda: find_orbit(p, branch, guess=g),
                lambda: shooting.newton(p, g, "symmetric", c, shooting.SINGLE),
                lambda: shooting.newton_python(p, g, "symmetric", c, shooting.SINGLE),
                lambda: kernel._single_orbit(*a),
            ]
            if peer is not None:
                fns.append(lambda: peer[0](p, g.copy(), c))
            for fn in fns:
                fn()
            times, (oc, _, rp, *_) = median_times(fns, n)
            t_c, t_n, t_py, t_k = times[:4]
            t_peer = times[4] if peer is not None else math.nan
            t_sp, _ = median_time(
                lambda: ref.find_orbit(g, *p.as_tuple(), xtol=1e-13), max(2, n // 50)
            )
            assert oc.converged and rp.converged
            assert np.abs(rp.nodes[0] - oc.shooting.nodes[0]).max() <= 1e-10
            print(
                f"  {label:10} {branch:9} {t_c * 1e3:8.3f} ms {t_n * 1e3:6.3f} ms "
                f"{t_py * 1e3:11.3f} ms {t_peer * 1e3:8.3f} ms {t_sp:7.3f} s   "
                f"{t_py / t_n:5.2f}, {t_c / t_peer:5.2f}, {t_n / t_peer:5.2f}, "
                f"{t_sp / t_c:6.0f}"
            )
            goals.append((t_c / t_peer, t_sp / t_c))
            k, nf = peer_evaluations(p, g.copy(), c)
            print(
                f"  {'':20} the compiled call alone (shooting.kernel._single_orbit: "
                f"find_orbit without its Python) {t_k * 1e3:.3f} ms, /numbalsoda "
                f"{t_k / t_peer:.2f}: find_orbit's floor on this path"
            )
            print(
                f"  {'':20} right-hand sides: find_orbit {oc.shooting.nfev} "
                f"({oc.iterations} Newton steps), the peer's Newton {nf} ({k} "
                f"evaluations at rtol {RTOL:g}; ratio {oc.shooting.nfev / nf:.2f})"
            )
    if peer is not None:
        worst = max(g[0] for g in goals)
        print(
            f"  goal find_orbit/numbalsoda <= 0.6: largest {worst:.2f} "
            f"({'met' if worst <= 0.6 else 'not met'})"
        )
    least = min(g[1] for g in goals)
    print(
        f"  goal scipy/find_orbit >= 1000: smallest {least:.0f} "
        f"({'met' if least >= 1000 else 'not met'})"
    )
    print(f"\none stroboscopic map (rtol 1e-10), medians of {n} rounds")
    none_t, none_rows = np.empty(0), np.empty((0, 22))
    z0 = np.array([0.3, 0.1])
    levels = (
        (MONODROMY, 6, "state + monodromy"),
        (FULL, 6, "full (22 components)"),
        (STATE, 6, "state with x, y, means"),
        (REDUCED, 2, "state (theta, phi)"),
    )
    for label, p in CASES:
        fns = []
        for level, n_err, _ in levels:
            a = (
                initial_state(z0, level),
                0.0,
                p.period,
                *p.as_tuple(),
                level,
                n_err,
                1e-10,
                1e-12,
                10**6,
                none_t,
                none_rows,
            )
            fns.append(lambda a=a: integrate_level(*a))
        if peer is not None:
            for state_only in (False, True):
                fns.append(lambda s=state_only: peer[1](p, z0, 1e-10, 1e-12, s))
        for fn in fns:
            fn()
        times, res = median_times(fns, n)
        row = [
            f"{name} {t * 1e6:.0f} us ({r[4]} evaluations)"
            for (_, _, name), t, r in zip(levels, times, res)
        ]
        if peer is not None:
            for name, t_sw, t in (
                ("numbalsoda with monodromy", times[0], times[4]),
                ("numbalsoda state", times[3], times[5]),
            ):
                row.append(f"{name} {t * 1e6:.0f} us (swimcore/numbalsoda {t_sw / t:.2f})")
        else:
            row.append("numbalsoda skipped")
        print(f"  {label}: " + "; ".join(row))


if __name__ == "__main__":
    main()
