"""What crosses the unit circle at a located bifurcation of the paper's symmetric orbit
(transition_numeric's ``crossing``; chain.crossing is the same for N links)."""

import numpy as np

from ..dynamics import shooting
from ..dynamics.floquet import multipliers

#: how close to the unit circle the crossing multiplier of M must be to be named (its
#: distance at a located crossing is the location's error, ~1e-9)
CROSSING_TOLERANCE = 1e-4


def crossing(params, special_point, branch="backward", rtol=1e-11, atol=1e-13):
    """What crosses the unit circle at a located bifurcation of the symmetric orbit
    (``special_point`` of a continuation, at ``params``), read from the multipliers there.

    Returns {"multipliers": those of M = M_half^2 ([re, im] each, largest first; null where
    not representable), "half_multipliers": those of M_half, "multiplier": "+1", "-1" or
    "complex pair" (the multiplier of M nearest the unit circle, named when within
    CROSSING_TOLERANCE of it; None otherwise), and the criticality: for a pitchfork the
    cubic normal-form coefficient (normal_form.pitchfork_coefficient), for a fold none
    (a saddle-node has no criticality), for the others not computed}."""
    from .normal_form import pitchfork_coefficient

    nodes = np.asarray(special_point["nodes"], float).reshape(-1, 2)
    seg = shooting.evaluate(
        params, nodes, "symmetric", shooting.Mesh(tuple(special_point["mesh"])), rtol, atol
    )
    half = multipliers(seg.log_monodromy())
    full = multipliers(seg.log_monodromy().squared())
    k = int(np.argmin(np.abs(full.log_moduli)))
    mu = complex(full.values[k])
    name = None
    if abs(full.log_moduli[k]) <= CROSSING_TOLERANCE and np.isfinite(mu):
        name = (
            "complex pair" if abs(mu.imag) > CROSSING_TOLERANCE else "+1" if mu.real > 0 else "-1"
        )

    def listed(vals):
        return [[float(m.real), float(m.imag)] if np.isfinite(m) else None for m in vals]

    out = {
        "multipliers": listed(full.values),
        "half_multipliers": listed(half.values),
        "multiplier": name,
    }
    if special_point["type"] == "pitchfork":
        out.update(pitchfork_coefficient(params, special_point, branch))
    else:
        out.update(
            {
                "criticality_coefficient": None,
                "criticality_coefficient_error": None,
                "normal_form_criticality": (
                    "none (a fold)" if special_point["type"] == "fold" else "not computed"
                ),
            }
        )
    return out
