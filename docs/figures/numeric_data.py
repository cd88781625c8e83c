"""The numbers behind the figures of docs/derivation.md that need the full model: written to
docs/figures/numeric.json with the sha256 of this script, which `python -m derive` draws
from (derive never imports swimcore) and tests/test_figures_doc.py checks for staleness.

Run from the repository root when the numerics or this script change (about a minute):

    PYTHONPATH=$PWD python docs/figures/numeric_data.py
    python -m derive

It records: the forward and backward orbits over one period at the check point
(beta, gamma, omega) = (1, 0.06, 2); the first harmonic (a1, b1) of theta - pi on the
backward orbit along beta at gamma = 0.06, omega = 2 (shooting, Fourier coefficients of one
period); the stability transition beta_c(omega) of the backward orbit at gamma = 0.1
(Floquet: a multiplier at +1).
"""

import hashlib
import json
from pathlib import Path

import numpy as np

import swimcore
from swimcore.bifurcations.branches import transition_numeric
from swimcore.model.params import Params

HERE = Path(__file__).resolve().parent
OUT = HERE / "numeric.json"
CHECK = (1.0, 0.06, 2.0)
HB_BETAS = (0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
TRANSITION_OMEGAS = (1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0)
TRANSITION_GAMMA = 0.1
SAMPLES = 200


def _orbit(params, branch):
    o = swimcore.find_orbit(params, branch, rtol=1e-12, atol=1e-14, tol=1e-11)
    if not o.converged:
        raise RuntimeError(f"no {branch} orbit at {params}")
    tr = swimcore.simulate(params, o.z0, 1, SAMPLES)
    return o, tr


def orbits():
    p = Params(*CHECK)
    out = {}
    for branch in ("forward", "backward"):
        o, tr = _orbit(p, branch)
        out[branch] = {
            "t": tr.t.tolist(),
            "theta": tr.theta.tolist(),
            "phi": tr.phi.tolist(),
            "x": tr.x.tolist(),
            "V": float(o.V),
        }
    return out


def first_harmonic():
    """(a1, b1) of theta - pi on the backward orbit: 2 <(theta - pi) cos>, 2 <... sin>."""
    out = {"beta": [], "a1": [], "b1": []}
    g, w = CHECK[1], CHECK[2]
    for b in HB_BETAS:
        _, tr = _orbit(Params(b, g, w), "backward")
        u = (tr.theta - np.pi)[:-1]
        x = w * tr.t[:-1]
        out["beta"].append(b)
        out["a1"].append(float(2 * np.mean(u * np.cos(x))))
        out["b1"].append(float(2 * np.mean(u * np.sin(x))))
    return out


def transitions():
    out = {"omega": [], "beta_c": []}
    near = 1.0
    for w in TRANSITION_OMEGAS:
        r = transition_numeric(Params(near, TRANSITION_GAMMA, w), "beta", near)
        out["omega"].append(w)
        out["beta_c"].append(float(r["value"]))
        near = float(r["value"])
    return out


def main():
    data = {
        "made_by": hashlib.sha256(Path(__file__).read_bytes()).hexdigest(),
        "check_point": CHECK,
        "orbits": orbits(),
        "first_harmonic": first_harmonic(),
        "transition": {"gamma": TRANSITION_GAMMA, **transitions()},
    }
    OUT.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
