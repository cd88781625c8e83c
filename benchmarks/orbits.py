"""Benchmark: periodic orbits with swimcore against a plain scipy reference.

    python benchmarks/orbits.py [--repeats N]

Prints, for the paper's Fig. 2 cases: the median time to find each orbit from the same
initial guess to the residual |F(z) - z| < 1e-10 with swimcore (Newton on F(z) - z with
the variational monodromy; also the half-period symmetric shooting) and with
swimcore.dynamics.reference (solve_ivp DOP853 + fsolve, Python right-hand side), and their ratio;
the integrator overhead of one stroboscopic map with monodromy against the bare cost of
the right-hand-side evaluations it performs; and cold (empty numba cache) and warm
start-up times of a one-orbit script.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numba
import numpy as np
from timing import median_time

from swimcore import Params, find_orbit
from swimcore.dynamics import reference as ref
from swimcore.dynamics.integrate import N_VAR, derivative, initial_state, integrate, run

CASES = [("Fig. 2(a)", Params(1.1, 1.0, 2.5)), ("Fig. 2(b)", Params(10.0, 1.0, 10.0))]
RESIDUAL = 1e-10


def residual(p, z):
    return float(np.linalg.norm(ref.stroboscopic_map(z, *p.as_tuple()) - z))


@numba.njit(cache=False)
def _bare_rhs_loop(n, y, beta, gamma, omega, out):
    """n evaluations of the augmented right-hand side at n different states and times
    (varied, so that the compiler cannot hoist the trigonometric functions out of the loop)."""
    s = 0.0
    for i in range(n):
        y[0] += 1e-7
        y[1] -= 1e-7
        derivative(1e-4 * i, y, beta, gamma, omega, out, 0, 3)
        s += out[0, 0]
    return s


def overhead(p, rtol=1e-10, atol=1e-12):
    """(compiled map, map through the Python wrapper, bare evaluations, evaluations)."""
    z0 = np.array([0.3, 0.1])
    y0, none, rows = initial_state(z0, True), np.empty(0), np.empty((0, N_VAR))
    args = (y0, 0.0, p.period, *p.as_tuple(), True, rtol, atol, 10**6, none, rows)
    nfev = integrate(*args)[4]
    t_kernel, _ = median_time(lambda: integrate(*args), 300)
    t_map, _ = median_time(
        lambda: run(p, z0, p.period, variational=True, rtol=rtol, atol=atol), 300
    )
    out, y = np.empty((1, N_VAR)), y0.copy()
    _bare_rhs_loop(10, y, *p.as_tuple(), out)
    t_rhs, _ = median_time(lambda: _bare_rhs_loop(nfev, y, *p.as_tuple(), out), 300)
    return t_kernel, t_map, t_rhs, nfev


def startup():
    code = (
        "import swimcore; o = swimcore.find_orbit(swimcore.Params(10, 1, 10), "
        "branch='backward'); assert o.converged"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        out = []
        for _ in range(3):  # cold, then warm twice
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-c", code], env=env, check=True)
            out.append(time.perf_counter() - t0)
    return out[0], min(out[1:])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="scipy repeats (swimcore: 10x)")
    args = ap.parse_args(argv)
    find_orbit(CASES[0][1], "forward")  # compile / load cache
    print(
        f"{'case':10} {'branch':9} {'swimcore F(z)=z':>16} {'symmetric':>10} "
        f"{'scipy':>9} {'ratio':>7} {'|dz0|':>8}  residuals (swimcore, scipy)"
    )
    for label, p in CASES:
        for branch in ("forward", "backward"):
            sym = find_orbit(p, branch)
            guess = sym.z0 + np.array([0.05, 0.05])
            t_sw, o = median_time(
                lambda: find_orbit(p, branch, guess=guess, method="periodic"), 10 * args.repeats
            )
            t_sym, _ = median_time(lambda: find_orbit(p, branch), 10 * args.repeats)
            t_sp, (z, *_rest) = median_time(
                lambda: ref.find_orbit(guess, *p.as_tuple(), xtol=1e-13), args.repeats
            )
            r_sw, r_sp = residual(p, o.z0), residual(p, z)
            ok = "" if (o.converged and r_sw < RESIDUAL and r_sp < RESIDUAL) else "  (!)"
            print(
                f"{label:10} {branch:9} {t_sw * 1e3:13.2f} ms {t_sym * 1e3:7.2f} ms "
                f"{t_sp:7.3f} s {t_sp / t_sw:7.0f} {np.abs(o.z0 - z).max():8.1e}  "
                f"{r_sw:.1e}, {r_sp:.1e}{ok}"
            )
    print(
        "\none stroboscopic map with monodromy (rtol 1e-10), against the bare cost of the "
        "right-hand-side evaluations it performs:"
    )
    for label, p in CASES:
        t_kernel, t_map, t_rhs, nfev = overhead(p)
        print(
            f"  {label}: {nfev} evaluations, bare {t_rhs * 1e6:.0f} us; compiled map "
            f"{t_kernel * 1e6:.0f} us (ratio {t_kernel / t_rhs:.2f}); through swimcore's "
            f"Python wrapper {t_map * 1e6:.0f} us (ratio {t_map / t_rhs:.2f})"
        )
    cold, warm = startup()
    print(
        f"start-up of a one-orbit script: cold (empty numba cache) {cold:.2f} s, warm {warm:.2f} s"
    )


if __name__ == "__main__":
    main()
