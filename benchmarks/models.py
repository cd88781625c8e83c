"""Benchmark: the model family in N dimensions.

    python benchmarks/models.py [--links 2 3 4 6] [--repeats N] [--no-parametric]
                                [--closed-form-timeout S] [--largest N ...]
                                [--skip model orbit] [--quick]

In one run:

- for each N (equal links, the head magnetised): the cost of one stroboscopic map with its
  monodromy (the package's flow at the MONODROMY level over T, rtol 1e-11 / atol 1e-13, at
  beta 10, gamma 1, omega 10 from the straight chain at theta = pi) with the closed form,
  with the kernel solve and with the parametric package of N links (the kernel solve, the
  model parameters q at run time: what a continuation in a model parameter uses), each
  package derived and compiled cold into a fresh folder (its time reported too).  Beyond
  family.CLOSED_FORM_MAX_LINKS the closed form is derived only with
  ``--closed-form-timeout S``, in a process of its own stopped after S seconds;
- a new three-link model derived and compiled cold through swimcore.Model into a fresh
  per-user cache (goal: under 60 s), then loaded warm by a second process;
- one orbit of the three-link model (the backward orbit at beta 10, gamma 1, omega 10 from
  a guess 0.02 away, its multipliers and V) by swimcore against the independent scipy
  formulation of tests/test_chain.py (reference_rhs: the resistance matrix assembled with
  numpy at each step, solve_ivp DOP853, Newton with a central-difference monodromy), with
  their ratio (goal: at least 300);
- with ``--largest N ...``: the time to derive and to compile a model's own package of N
  links cold (the kernel solve), the limit of swimcore.model.spec.MAX_LINKS lifted for the
  measurement: the measurement behind that limit.

``--links`` with no N leaves out the maps.  ``--quick``: N = 2 and 3, 5 repeats, no
parametric packages.  Timings are medians; on a
shared machine compare the ratios, which come from the same run.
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

from timing import median_time, median_times  # noqa: E402

from derive.core import family  # noqa: E402
from swimcore.dynamics import nlink  # noqa: E402
from swimcore.model import Model, cache  # noqa: E402
from swimcore.model import spec as spec_module  # noqa: E402
from swimcore.model.params import Params  # noqa: E402
from swimcore.model.spec import ModelSpec  # noqa: E402
from tests.test_chain import reference_rhs  # noqa: E402

P = Params(10.0, 1.0, 10.0)
RTOL, ATOL = 1e-11, 1e-13


def build(spec, solve, folder, parametric=False):
    """A package of ``spec`` with ``solve`` (``parametric``: the parametric package of its
    number of links), derived and compiled cold: (package, (derive s, compile s), (their
    CPU s): the CPU time is what a loaded machine does not inflate)."""
    t0, c0 = time.perf_counter(), time.process_time()
    files = family.parametric_package(spec.n_links) if parametric else family.package(spec, solve)
    cache.write_package(files, folder)
    t1, c1 = time.perf_counter(), time.process_time()
    package = cache.import_package(folder, f"bench_{folder.name}")
    cache.compile_package(package)
    return (package, (t1 - t0, time.perf_counter() - t1), (c1 - c0, time.process_time() - c1))


def took(wall, cpu):
    """'derived in .. s, compiled in .. s (CPU .. s, .. s)'."""
    return (
        f"derived cold in {wall[0]:.1f} s, compiled in {wall[1]:.1f} s (CPU "
        f"{cpu[0]:.1f} s, {cpu[1]:.1f} s)"
    )


def map_cost(package, repeats, q):
    """Median time of one stroboscopic map with its monodromy (``q``: the model
    parameters, which only a parametric package reads)."""
    flow = package.flow
    y0 = np.zeros(flow.N_LEVEL[flow.MONODROMY])
    y0[0] = np.pi
    y0[flow.I_PHI : flow.I_LOGDET : flow.N + 1] = 1.0
    args = (
        y0,
        0.0,
        P.period,
        *P.as_tuple(),
        flow.MONODROMY,
        flow.N_ERR_MONODROMY,
        RTOL,
        ATOL,
        200_000,
        np.asarray(q, dtype=float),
    )
    return median_time(lambda: flow.integrate_level(*args), repeats)[0]


def closed_form_within(n, seconds):
    """Whether the closed form of N equal links derives within ``seconds`` (in a process
    of its own, stopped then): (derived, s)."""
    code = (
        "from derive.core import family; from swimcore.model.spec import ModelSpec; "
        f"family.package(ModelSpec(lengths=[1.0] * {n}), 'closed form')"
    )
    t0 = time.perf_counter()
    try:
        subprocess.run(
            [sys.executable, "-c", code],
            cwd=ROOT,
            check=True,
            timeout=seconds,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
            capture_output=True,
        )
    except subprocess.TimeoutExpired:
        return False, time.perf_counter() - t0
    return True, time.perf_counter() - t0


def reference_orbit(spec, params, z, h=1e-6):
    """Newton on F(z) = z by scipy on reference_rhs (central differences for dF/dz):
    z0, |multipliers|, V."""
    from scipy.integrate import solve_ivp

    n = spec.n_links

    def flow(z0):
        sol = solve_ivp(
            lambda t, y: reference_rhs(spec, t, y[:n], *params.as_tuple())[: n + 1],
            (0.0, params.period),
            np.r_[z0, 0.0],
            method="DOP853",
            rtol=RTOL,
            atol=ATOL,
        )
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
    (each in its own process): ((cold s, its CPU s), (warm s, its CPU s)); the CPU time
    is what a loaded machine does not inflate."""
    env = {**os.environ, cache.ENV: str(Path(tmp) / "cache")}
    code = (
        "import time; t0, c0 = time.perf_counter(), time.process_time(); "
        "from swimcore.model import Model; "
        "Model(lengths=[1, 1.2, 0.9], stiffness=[1, 1.3]).package; "
        "print(time.perf_counter() - t0, time.process_time() - c0)"
    )
    times = []
    for _ in range(2):
        r = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
        times.append(tuple(float(v) for v in r.stdout.split()[-2:]))
    return times


def maps(links, repeats, parametric, closed_form_timeout, tmp):
    if links:
        print("one stroboscopic map with its monodromy (median), cold derive + compile:")
    for n in links:
        spec = ModelSpec(lengths=[1.0] * n)
        q = Model(spec).q
        runs = [
            (s, False) for s in family.SOLVES if s == "kernel" or n <= family.CLOSED_FORM_MAX_LINKS
        ]
        runs += [("kernel", True)] if parametric else []
        if n > family.CLOSED_FORM_MAX_LINKS:
            if closed_form_timeout:
                ok, secs = closed_form_within(n, closed_form_timeout)
                print(
                    f"  N = {n}, closed form: "
                    + (
                        f"derived in {secs:.0f} s (not compiled)"
                        if ok
                        else f"not derived in {secs:.0f} s (stopped): impractical, the kernel solve"
                    )
                )
            else:
                print(
                    f"  N = {n}, closed form: not derived (beyond "
                    f"family.CLOSED_FORM_MAX_LINKS = {family.CLOSED_FORM_MAX_LINKS}; "
                    "--closed-form-timeout S tries it)"
                )
        costs = {}
        for solve, para in runs:
            label = "parametric" if para else solve
            folder = Path(tmp) / f"n{n}_{label.replace(' ', '_')}"
            package, wall, cpu = build(spec, solve, folder, para)
            costs[label] = map_cost(package, repeats, q)
            print(
                f"  N = {n}, {label:11s}: {costs[label] * 1e6:9.1f} us per map ({took(wall, cpu)})"
            )
        ratios = [
            f"{a} / {b} = {costs[a] / costs[b]:.2f}"
            for a, b in (("kernel", "closed form"), ("parametric", "kernel"))
            if a in costs and b in costs
        ]
        if ratios:
            print(f"  N = {n}: " + ", ".join(ratios))


def largest(links, tmp):
    """Derive and compile cold a model's own package of each N (the kernel solve), the
    limit MAX_LINKS lifted for the measurement."""
    print(
        f"the largest models (the limit: swimcore.model.spec.MAX_LINKS = "
        f"{spec_module.MAX_LINKS}), derived and compiled cold with the kernel solve:"
    )
    limit = spec_module.MAX_LINKS
    spec_module.MAX_LINKS = max(links)
    try:
        for n in links:
            _, wall, cpu = build(ModelSpec(lengths=[1.0] * n), "kernel", Path(tmp) / f"largest{n}")
            print(f"  N = {n}: {took(wall, cpu)}, {sum(wall):.1f} s in all")
    finally:
        spec_module.MAX_LINKS = limit


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--links", type=int, nargs="*", default=[2, 3, 4, 6], help="N of the maps (none: no maps)"
    )
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument(
        "--no-parametric",
        action="store_true",
        help="skip the parametric packages (their cold derive is the longest)",
    )
    ap.add_argument(
        "--closed-form-timeout",
        type=float,
        default=None,
        help="try the closed form beyond family.CLOSED_FORM_MAX_LINKS, stopped "
        "after this many seconds",
    )
    ap.add_argument(
        "--largest",
        type=int,
        nargs="*",
        default=[],
        help="also derive and compile these N cold (the limit's measurement)",
    )
    ap.add_argument(
        "--skip",
        nargs="*",
        choices=("model", "orbit"),
        default=[],
        help="leave out the new model through swimcore.Model, the orbit against scipy",
    )
    ap.add_argument(
        "--quick", action="store_true", help="N = 2 and 3, 5 repeats, no parametric packages"
    )
    args = ap.parse_args()
    if args.quick:
        args.links, args.repeats, args.no_parametric = [2, 3], 5, True
    with tempfile.TemporaryDirectory() as tmp:
        maps(args.links, args.repeats, not args.no_parametric, args.closed_form_timeout, tmp)
        if args.largest:
            largest(args.largest, tmp)
        if "model" not in args.skip:
            (cold, cold_cpu), (warm, warm_cpu) = cold_model(tmp)
            print(
                f"new three-link model through swimcore.Model: cold (derive + compile) "
                f"{cold:.1f} s, {cold_cpu:.1f} s of CPU (goal < 60 s), warm (a second "
                f"process) {warm:.2f} s, {warm_cpu:.2f} s of CPU"
            )
    if "orbit" in args.skip:
        return
    model = Model(lengths=[1, 1, 1])
    orbit = nlink.find_orbit(P, "backward", model=model)
    guess = orbit.z0 + 0.02
    (t_ours, t_ref), (ours, ref) = median_times(
        [
            lambda: nlink.find_orbit(P, "backward", guess=guess, model=model),
            lambda: reference_orbit(model.spec, P, guess.copy()),
        ],
        max(3, args.repeats // 5),
    )
    z_ref, moduli, V_ref = ref
    print(
        f"one orbit of the three-link model (backward, {P}, from 0.02 away): swimcore "
        f"{t_ours * 1e3:.2f} ms, scipy {t_ref * 1e3:.0f} ms, ratio {t_ref / t_ours:.0f} "
        f"(goal >= 300); |dz0| {np.max(np.abs(ours.z0 - z_ref)):.1e}, |dV| "
        f"{abs(ours.V - V_ref):.1e}, |d|mu|| "
        f"{np.max(np.abs(np.exp(ours.log_multipliers) - moduli)):.1e}"
    )


if __name__ == "__main__":
    main()
