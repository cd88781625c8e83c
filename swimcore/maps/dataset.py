"""The atlas as an xarray Dataset: the tiles assembled on the grid, the variables' attributes
(CF flags, units, what each means) and the run's provenance.
"""

import hashlib
import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..dynamics.orbits import EQUILIBRIUM_RESOLUTION
from .grid import BRANCHES, STATUS

#: how ``asymmetric_exist`` is decided (stored in the dataset's attributes)
ASYMMETRIC_DETECTION = (
    "Lefschetz fixed-point index. Each hyperbolic fixed point z* of the stroboscopic map F "
    "has index sign det(I - M) (M its monodromy). F is the time-T map of a flow on the "
    "(theta mod 2 pi, phi) cylinder, homotopic to the identity, and maps a compact annulus "
    "(|phi| bounded by the spring) into itself, so the indices of all its fixed points sum "
    "to the Euler characteristic of the annulus, 0. If index(forward) + index(backward) != 0 "
    "further period-T orbits must exist; they are the asymmetric orbits (they come in pairs "
    "exchanged by the symmetry S, of equal index; at the subcritical pitchfork of the "
    "backward orbit the pair of saddles, index -1 each, balances the stable backward orbit). "
    "Values: 1 exist (forced by the index), 0 not forced (index sum 0: none need exist, "
    "pairs of opposite index are not excluded), -1 unknown (a symmetric orbit did not "
    "converge)."
)


AMPLITUDE = (
    "half the peak-to-peak of theta(t) (resp. phi(t)) over one period, i.e. "
    "max |theta - c| (max |phi|) for the symmetric orbit: sampled at "
    "{n} points per half period (the half period suffices by the symmetry), the "
    "interval beside the largest sample integrated again with 16 samples, and a "
    "parabola through the largest of those and its neighbours"
)


#: what ``{branch}_unresolved`` flags (orbits.EQUILIBRIUM_RESOLUTION)
UNRESOLVED = (
    f"the orbit passes within {EQUILIBRIUM_RESOLUTION:g} (|cos theta|) of theta = "
    "+-pi/2, the exact equilibria at gamma = 0 (beta / omega above about 20 "
    "there): rounding decides the orbit, so its values, the stability included, "
    "are not resolved in double precision (find_orbit's Orbit.unresolved); the "
    "other variables keep the values computed"
)


def _software_version():
    try:
        from importlib.metadata import version

        v = version("swimmer")
    except Exception:
        v = "unknown"
    try:
        import subprocess

        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            cwd=Path(__file__).parent,
        ).stdout.strip()
    except Exception:
        head = ""
    return f"swimmer {v}" + (f" (git {head})" if head else "")


def _fingerprint(kind, grid, settings):
    spec = {"kind": kind, "grid": {**asdict(grid)}, "settings": settings}
    text = json.dumps(spec, sort_keys=True, default=list)
    return {"key": hashlib.sha256(text.encode()).hexdigest()[:16], "spec": json.loads(text)}


def _assemble(grid, tasks, results, varspec):
    ng = len(grid.gammas)
    nb, no = grid.shape
    data = {}
    for name, dt in varspec.items():
        fill = np.nan if dt is float else 0
        data[name] = np.full((ng, nb, no), fill, dtype=dt)
    for n, (t, _) in tasks.items():
        g, bs, os_ = t
        for name in varspec:
            data[name][g, bs, os_] = results[n][name]
    return data


def _dataset(grid, data, attrs, var_attrs):
    import xarray as xr

    coords = {
        "beta": ("beta", grid.axis("beta"), {"long_name": "beta = b h / k"}),
        "omega": ("omega", grid.axis("omega"), {"long_name": "omega = Omega t_k"}),
    }
    several = len(grid.gammas) > 1
    if several:
        coords["gamma"] = ("gamma", np.array(grid.gammas), {"long_name": "gamma = c h / k"})
        dims = ("gamma", "beta", "omega")
    else:
        coords["gamma"] = ((), grid.gammas[0], {"long_name": "gamma = c h / k"})
        dims = ("beta", "omega")
    variables = {}
    for name, arr in data.items():
        variables[name] = (dims, arr if several else arr[0], var_attrs.get(name, {}))
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def _orbit_var_attrs(settings):
    flag = {"flag_values": np.arange(len(STATUS), dtype=np.int8), "flag_meanings": " ".join(STATUS)}
    desc = {
        "converged": "the shooting converged (residual below tol at the final "
        "integration tolerance)",
        "stable": "converged and every Floquet multiplier has modulus < 1",
        "log_spectral_radius": "natural log of max |Floquet multiplier|; NaN where not converged",
        "V": "mean speed (x(T) - x(0)) / T",
        "X": "net displacement x(T) - x(0)",
        "theta_amplitude": AMPLITUDE.format(n=settings["amplitude_samples"]),
        "phi_amplitude": AMPLITUDE.format(n=settings["amplitude_samples"]),
        "theta0": "theta(0) of the orbit (modulo 2 pi about its mean)",
        "phi0": "phi(0) of the orbit",
        "fixed_point_index": "sign det(I - M): +1 node/focus/flip, -1 saddle",
        "leading_multiplier_sign": "sign of the largest multiplier: +1 real positive "
        "(loses stability through a pitchfork or fold), -1 real "
        "negative (period doubling), 0 complex pair",
        "status": "why the point did (not) converge",
        "iterations": "Newton iterations",
        "equilibrium_distance": "min |cos theta(t)| over the orbit, its distance to "
        "theta = +-pi/2 (exact equilibria at gamma = 0): "
        "cos(theta_amplitude) where that exceeds 1e-3, else "
        "orbits.equilibrium_distance (find_orbit's guard)",
        "unresolved": UNRESOLVED,
    }
    out = {}
    for b in BRANCHES:
        for k, text in desc.items():
            out[f"{b}_{k}"] = {
                "description": f"{b} orbit: {text}",
                **(flag if k == "status" else {}),
            }
    out["asymmetric_exist"] = {
        "description": "whether asymmetric period-T orbits exist",
        "flag_values": np.array([-1, 0, 1], dtype=np.int8),
        "flag_meanings": "unknown not_forced exist",
        "detection": ASYMMETRIC_DETECTION,
    }
    return out


def _common_attrs(kind, grid, settings, fp, info, scheduler):
    attrs = {
        "title": f"swimmer {kind} atlas",
        "software_version": _software_version(),
        "gammas": np.array(grid.gammas),
        "beta_range": np.array(grid.beta),
        "omega_range": np.array(grid.omega),
        "grid": np.array(grid.shape, dtype=np.int32),
        "log_axes": ",".join(grid.log) or "none",
        "tile": np.array(grid.tile, dtype=np.int32),
        "fingerprint": fp["key"],
        "settings": json.dumps(settings, sort_keys=True),
        "run_on": "dask.distributed" if scheduler is not None else "local processes",
        "seconds": float(info["seconds"]),
        "tiles": int(info["tiles"]),
        "tiles_reused": int(info["tiles_reused"]),
        "tile_seconds": float(info["tile_seconds"]),
        "worker_cpu_seconds": np.array(info["worker_cpu_seconds"] or [0.0]),
        "conventions_note": "docs/design.md of the swimmer project ('Conventions'): "
        "beta = bh/k, gamma = ch/k, omega = Omega t_k; forward orbit "
        "theta mean 0, backward pi",
    }
    for k, v in settings.items():
        attrs[f"setting_{k}"] = (
            "solver default: max(1e-10, the integration's noise floor)" if v is None else v
        )
    return attrs
