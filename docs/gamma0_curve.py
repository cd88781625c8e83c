"""The stability surface gamma_c(beta, omega) of the backward orbit continued as two-parameter
curves into gamma -> 0 (the paper's closing question, Sec. 4): the pitchfork
curve (curves.transition_curve, vary gamma) along beta = 6 from omega = 0.5 down and
along omega = 0.5 from beta = 6 up, a few of its points checked against
``transition --vary gamma --method numeric``, and the scaling laws of maps/gamma0.py
fitted on each (its criterion, fixed before the curves were computed).

Run from the repository root (a few minutes; not part of the test suite or the
reproduction, whose gamma0 step computes the surface as roots in ln gamma):

    PYTHONPATH=$PWD python docs/gamma0_curve.py [--out gamma0_curves.json]

What it showed (2026-12, rtol 1e-11):
- beta = 6: omega 0.5 -> 0.2158 in 17 points, gamma_c 1.94e-3 -> 3.15e-7, ending at the
  step floor (below gamma_c ~ 3e-7 the test function's rounding, ~5e-9, exceeds the
  corrector's noise floor, which counts the shooting rows only).  gamma_c ~
  exp(p beta / omega) holds with p = -0.5537 +- 0.0008 over beta / omega 12 .. 25.3
  (gamma_c 1.3e-6 .. 1.9e-3), the local slope settling to -0.5448 by beta / omega 27.8;
  as a power of omega the exponent drifts (12.3, only over 4 points).
- omega = 0.5: beta 6 -> 30 in 30 points, gamma_c 1.94e-3 -> 2.56e-5; no law holds over
  the run: the local power exponent d ln gamma_c / d ln beta drifts from -3.19 to -1.94
  (and -1.66 from beta 30 to 52, where a run to 80 had reached after 46 points and
  530 s, its steps shrinking near beta 48.6 and growing again: gamma_c 1.03e-5 there,
  so gamma ~ 1e-6 lies at beta in the hundreds on this line).
- Against transition --method numeric: within 1e-7 at gamma_c >= 3e-6 (beta 6) and
  4e-9 at beta 17.3; 1.2e-6 at gamma_c ~ 6e-7 and 3e-7, where the orbit passes within
  7e-7 of theta = 3 pi / 2 and its multiplier moves by 3e-5 for a change of 3e-13 in its
  node (so gamma_c is known to ~4e-5 there by any method, while the orbit guard,
  orbits.EQUILIBRIUM_RESOLUTION = 1e-8, does not flag it); at beta = 30 the transition is
  off by 6e-6 (ln rho of find_orbit changes sign within 3e-7 of the curve's value, not
  at the transition's).
"""

import argparse
import json
import subprocess
import sys
import time

from swimcore import Params
from swimcore.bifurcations.curves import transition_curve
from swimcore.maps.gamma0 import scaling_fit

#: (fixed, over, start, to, near gamma_c at the start, first step)
LINES = (
    ({"beta": 6.0}, "omega", 0.5, 0.2, 2e-3, 0.02),
    ({"omega": 0.5}, "beta", 6.0, 30.0, 2e-3, 0.2),
)


def line(fixed, over, start, to, near, step):
    params = Params(**{"beta": 1.0, "gamma": 0.0, "omega": 1.0, **fixed, over: start})
    t0 = time.perf_counter()
    c = transition_curve(
        params,
        "gamma",
        over,
        to,
        near=near,
        step=step,
        max_points=300,
        criticality=False,
        vary_range=(1e-9, 1.0),
    )
    x, g = c.arrays()
    ratio = x / fixed["omega"] if over == "beta" else fixed["beta"] / x
    return {
        "fixed": fixed,
        "over": over,
        "values": x.tolist(),
        "gamma_c": g.tolist(),
        "stop_reason": c.stop_reason,
        "seconds": time.perf_counter() - t0,
        "fits": {
            "power": scaling_fit(x, g, "power"),
            "exponential (beta / omega)": scaling_fit(ratio, g, "exponential"),
        },
    }


def check(res, every=4):
    """transition --vary gamma --method numeric at every ``every``-th point of a line."""
    out = []
    for x, g in list(zip(res["values"], res["gamma_c"]))[::every]:
        p = {**res["fixed"], res["over"]: x}
        cmd = [
            sys.executable,
            "-m",
            "swimcore",
            "transition",
            "--vary",
            "gamma",
            "--beta",
            repr(p["beta"]),
            "--omega",
            repr(p["omega"]),
            "--method",
            "numeric",
            "--near",
            repr(g),
            "--json",
        ]
        r = subprocess.run(cmd, capture_output=True, text=True, check=False)
        value = json.loads(r.stdout)["value"] if r.returncode == 0 else None
        out.append(
            {
                res["over"]: x,
                "curve": g,
                "transition": value,
                "relative": None if value is None else (value - g) / g,
            }
        )
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the curves, fits and checks (.json)")
    args = ap.parse_args()
    result = []
    for spec in LINES:
        res = line(*spec)
        res["checks"] = check(res)
        result.append(res)
        print(
            f"{res['fixed']}, over {res['over']}: {len(res['values'])} points, gamma_c "
            f"{res['gamma_c'][0]:.3g} -> {res['gamma_c'][-1]:.3g} ({res['stop_reason']}, "
            f"{res['seconds']:.0f} s)"
        )
        for name, fit in res["fits"].items():
            print(
                f"  {name}: "
                + (
                    f"slope {fit['slope']:.4g} +- {fit['slope_error']:.2g} over {fit['range']}"
                    if fit["holds"]
                    else "holds nowhere"
                )
            )
        for c in res["checks"]:
            print(
                f"  check at {res['over']} = {c[res['over']]:.6g}: curve {c['curve']:.10g}, "
                f"transition {c['transition']}, relative {c['relative']}"
            )
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
