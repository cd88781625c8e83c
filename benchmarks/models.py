"""Benchmark: the model family in N dimensions (issue 19).

    python benchmarks/models.py [--links 2 3 4 6] [--repeats N]

In one run:

- for each N (equal links, the head magnetised): the cost of one stroboscopic map with its
  monodromy (the package's flow at the MONODROMY level over T, rtol 1e-11 / atol 1e-13, at
  beta 10, gamma 1, omega 10 from the straight chain at theta = pi), with the closed form
  (N <= family.CLOSED_FORM_MAX_LINKS: beyond, its symbolic solve takes minutes) and with
  the kernel solve, each package derived and compiled cold into a fresh folder (its time
  reported too);
- a new three-link model derived and compiled cold through swimcore.Model into a fresh
  per-user cache (goal: under 60 s), then loaded warm by a second process;
- one orbit of the three-link model (the backward orbit at beta 10, gamma 1, omega 10 from
  a guess 0.02 away, its multipliers and V) by swimcore against the independent scipy
  formulation of tests/test_chain.py (reference_rhs: the resistance matrix assembled with
  numpy at each step, solve_ivp DOP853, Newton with a central-difference monodromy), with
  their ratio (goal: at least 300).

Timings are medians; on a shared machine compare the ratios, which come from the same run.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derive.core import family  # noqa: E402
from swimcore.dynamics import nlink  # noqa: E402
from swimcore.model import Model, cache  # noqa: E402
from swimcore.model.params import Params  # noqa: E402
from swimcore.model.spec import ModelSpec  # noqa: E402
from tests.test_chain import reference_rhs  # noqa: E402
from timing import median_time, median_times  # noqa: E402

P = Params(10.0, 1.0, 10.0)
RTOL, ATOL = 1e-11, 1e-13


def build(spec, solve, folder):
    """A package of ``spec`` with ``solve``, derived and compiled cold: (package, s)."""
    t0 = time.perf_counter()
    cache.write_package(family.package(spec, solve), folder)
    package = cache.import_package(folder, f"bench_{folder.name}")
    cache.compile_package(package)
    return package, time.perf_counter() - t0


def map_cost(package, repeats):
    flow = package.flow
    y0 = np.zeros(flow.N_LEVEL[flow.MONODROMY])
    y0[0] = np.pi
    y0[flow.I_PHI:flow.I_LOGDET:flow.N + 1] = 1.0
    args = (y0, 0.0, P.period, *P.as_tuple(), flow.MONODROMY, flow.N_ERR_MONODROMY, RTOL,
            ATOL, 200_000, np.ones(flow.P))     # q: a model's own package does not read it
    return median_time(lambda: flow.integrate_level(*args), repeats)[0]


def reference_orbit(spec, params, z, h=1e-6):
    """Newton on F(z) = z by scipy on reference_rhs (central differences for dF/dz):
    z0, |multipliers|, V."""
    from scipy.integrate import solve_ivp
    n = spec.n_links

    def flow(z0):
        sol = solve_ivp(lambda t, y: reference_rhs(spec, t, y[:n], *params.as_tuple())[:n + 1],
                        (0.0, params.period), np.r_[z0, 0.0], method="DOP853", rtol=RTOL,
                        atol=ATOL)
        return sol.y[:n, -1], sol.y[n, -1]
    for _ in range(20):
        F, X = flow(z)
        M = np.empty((n, n))
        for k in range(n):
            e = np.eye(n)[k] * h
            M[:, k] = (flow(z + e)[0] - flow(z - e)[0]) / (2 * h)
        r = F - z
        if np.max(np.abs(r)) < 1e-10:
            break
        z = z - np.linalg.solve(M - np.eye(n), r)
    return z, np.sort(np.abs(np.linalg.eigvals(M)))[::-1], X / params.period


def cold_model(tmp):
    """A new three-link model through swimcore.Model into a fresh cache, cold then warm
    (each in its own process): (cold s, warm s)."""
    env = {**os.environ, cache.ENV: str(Path(tmp) / "cache")}
    code = ("import time; t0 = time.perf_counter(); from swimcore.model import Model; "
            "Model(lengths=[1, 1.2, 0.9], stiffness=[1, 1.3]).package; "
            "print(time.perf_counter() - t0)")
    times = []
    for _ in range(2):
        r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True)
        times.append(float(r.stdout.split()[-1]))
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--links", type=int, nargs="+", default=[2, 3, 4, 6])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print("one stroboscopic map with its monodromy (median), cold derive + compile:")
        for n in args.links:
            spec = ModelSpec(lengths=[1.0] * n)
            solves = [s for s in family.SOLVES
                      if s == "kernel" or n <= family.CLOSED_FORM_MAX_LINKS]
            costs = {}
            for solve in solves:
                package, cold = build(spec, solve, Path(tmp) / f"n{n}_{solve.replace(' ', '_')}")
                costs[solve] = map_cost(package, args.repeats)
                print(f"  N = {n}, {solve:11s}: {costs[solve] * 1e6:9.1f} us per map "
                      f"(derived and compiled cold in {cold:.1f} s)")
            if len(costs) == 2:
                print(f"  N = {n}: kernel / closed form = "
                      f"{costs['kernel'] / costs['closed form']:.2f}")
        cold, warm = cold_model(tmp)
        print(f"new three-link model through swimcore.Model: cold (derive + compile) "
              f"{cold:.1f} s (goal < 60 s), warm (a second process) {warm:.2f} s")
    model = Model(lengths=[1, 1, 1])
    orbit = nlink.find_orbit(P, "backward", model=model)
    guess = orbit.z0 + 0.02
    (t_ours, t_ref), (ours, ref) = median_times(
        [lambda: nlink.find_orbit(P, "backward", guess=guess, model=model),
         lambda: reference_orbit(model.spec, P, guess.copy())], max(3, args.repeats // 5))
    z_ref, moduli, V_ref = ref
    print(f"one orbit of the three-link model (backward, {P}, from 0.02 away): swimcore "
          f"{t_ours * 1e3:.2f} ms, scipy {t_ref * 1e3:.0f} ms, ratio {t_ref / t_ours:.0f} "
          f"(goal >= 300); |dz0| {np.max(np.abs(ours.z0 - z_ref)):.1e}, |dV| "
          f"{abs(ours.V - V_ref):.1e}, |d|mu|| "
          f"{np.max(np.abs(np.exp(ours.log_multipliers) - moduli)):.1e}")


if __name__ == "__main__":
    main()
