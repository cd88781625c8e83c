"""Beyond the paper: every attractor, not only the two symmetric orbits, at the
paper's Fig. 2 points and at gamma = 0 (beta 6, omega 0.5, where the backward basin is
largest), by swimcore.attractors on its default 24 x 24 grid of initial conditions.  The
full run adds a 3 x 3 x 3 attractor atlas (gamma 0, 0.06, 1; beta 0.5 .. 10; omega 0.5 ..
20, log-spaced; 12 x 12 initial conditions per point): where nothing but period-1 exists,
the section says so with the search's coverage."""

import json

from ..maps.atlas import attractor_atlas
from ..maps.attractors import attractors
from ..model.params import Params

TITLE = "Every attractor (not only the symmetric orbits)"
#: the points searched in every run: Fig. 2(a), 2(b) and a point at gamma = 0
POINTS = {
    "Fig. 2(a)": (1.1, 1.0, 2.5),
    "Fig. 2(b)": (10.0, 1.0, 10.0),
    "gamma = 0": (6.0, 0.0, 0.5),
}
#: the full run's attractor atlas
ATLAS = dict(
    gamma=[0.0, 0.06, 1.0],
    beta=(0.5, 10.0),
    omega=(0.5, 20.0),
    grid=(3, 3),
    log=("beta", "omega"),
    basin_grid=(12, 12),
)


def attractor_survey(out, cfg, data):
    """The reproduction's step: the attractors at POINTS; the atlas in the full run."""
    points = {}
    for name, p in POINTS.items():
        d = attractors(Params(*p)).to_dict()
        points[name] = {
            "params": list(p),
            "summary": d["summary"],
            "attractors": [
                {
                    k: a.get(k)
                    for k in ("type", "k", "winding", "basin_share", "branch", "symmetric")
                }
                for a in d["attractors"]
            ],
            "not_classified_share": d["coverage"]["not_classified_share"],
            "coverage": {k: d["coverage"][k] for k in ("grid", "transient", "k_max", "searched")},
        }
    survey = {"points": points}
    if data.get("mode", "full") == "full":
        ds = attractor_atlas(**ATLAS, progress=False)
        survey["atlas"] = {
            "types_found": ds.attrs["types_found"],
            "summary": ds.attrs["summary"],
            "search": json.loads(ds.attrs["search"]),
            "settings": ATLAS,
        }
    data["attractor_survey"] = survey


def section(data):
    """(title, markdown) of the report's 'Findings beyond the paper'."""
    d = data["attractor_survey"]
    lines = [
        "`swimcore.attractors` classifies the long-time behaviour of the stroboscopic "
        "map from a grid of initial conditions (period-1, period-k, tumbling, "
        "quasi-periodic, chaotic; docs/attractors.md).",
        "",
        "| point | (beta, gamma, omega) | attractors (basin share) | not classified |",
        "|---|---|---|---|",
    ]
    for name, p in d["points"].items():
        kinds = "; ".join(
            f"{a['type']}{' ' + a['branch'] if a.get('branch') else ''} "
            f"({100 * a['basin_share']:.1f} %)"
            for a in p["attractors"]
        )
        lines.append(
            f"| {name} | {tuple(p['params'])} | {kinds} | {100 * p['not_classified_share']:.1f} % |"
        )
    c = next(iter(d["points"].values()))["coverage"]
    lines += [
        "",
        f"Search per point: {c['grid'][0]} x {c['grid'][1]} initial conditions, "
        f"{c['transient']} periods of transient, periods up to k = {c['k_max']}.",
    ]
    if "atlas" in d:
        a = d["atlas"]
        lines += [
            "",
            f"Attractor atlas (gamma {a['settings']['gamma']}, beta "
            f"{a['settings']['beta']}, omega {a['settings']['omega']}, "
            f"{a['settings']['grid'][0]} x {a['settings']['grid'][1]} log grid, "
            f"{a['settings']['basin_grid'][0]} x {a['settings']['basin_grid'][1]} "
            f"initial conditions): types found: {a['types_found']}. "
            f"{a['summary']}",
        ]
    else:
        lines += [
            "",
            "(The quick run searches these points only; the full run adds an attractor atlas.)",
        ]
    return TITLE, "\n".join(lines)
