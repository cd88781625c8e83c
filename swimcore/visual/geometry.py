"""Where the links of a chain are (docs/models.md, 'Geometry'): link i at the angle
theta_i = theta - (phi_1 + ... + phi_{i-1}), the head's centre at (x, y), link i + 1
trailing link i; its magnetisation at the angle theta_i + alpha_i; the field B(t)."""

import math

import numpy as np


def link_angles(z):
    """theta_i of every link, (..., N), from the states z = (theta, phi_1, ...) (..., N)."""
    z = np.asarray(z, dtype=float)
    a = np.zeros_like(z)
    a[..., 1:] = -np.cumsum(z[..., 1:], axis=-1)
    return z[..., :1] + a


def chain_points(lengths, z, x, y):
    """The N + 1 ends of the links, (..., N + 1, 2): the head's tip, the joints in order,
    the tail's end.  ``z`` (..., N) the states, ``x``, ``y`` (...) the head's centre."""
    lengths = np.asarray(lengths, dtype=float)
    ang = link_angles(z)
    t = np.stack([np.cos(ang), np.sin(ang)], axis=-1)  # (..., N, 2) unit vectors along links
    tip = (
        np.stack([np.asarray(x, float), np.asarray(y, float)], axis=-1)
        + 0.5 * lengths[0] * t[..., 0, :]
    )
    steps = -lengths[:, None] * t  # each link from its front end to its back end
    return np.concatenate([tip[..., None, :], tip[..., None, :] + np.cumsum(steps, axis=-2)], -2)


def link_centres(points):
    """The centre of every link, (..., N, 2), from ``chain_points``."""
    return 0.5 * (points[..., :-1, :] + points[..., 1:, :])


def magnet_directions(spec, z):
    """Unit vectors (..., N, 2) of every link's magnetisation (along theta_i + alpha_i)."""
    ang = link_angles(z) + np.asarray(spec.magnetization_angle, dtype=float)
    return np.stack([np.cos(ang), np.sin(ang)], axis=-1)


def field(spec, params, t):
    """B(t) = (gamma + epsilon beta cos(omega t), beta sin(omega t)), (..., 2)."""
    t = np.asarray(t, dtype=float)
    w = params.omega * t
    bx = params.gamma + spec.ellipticity * params.beta * np.cos(w)
    return np.stack([bx, params.beta * np.sin(w)], axis=-1)


def largest_field(spec, params):
    """The largest |B(t)| over a period (sampled finely: its scale on a drawing)."""
    return float(
        np.max(np.linalg.norm(field(spec, params, np.linspace(0, params.period, 257)), axis=-1))
    )


def extent(points, margin=0.35):
    """(xmin, xmax, ymin, ymax) of ``points`` (..., 2), widened by ``margin``."""
    p = np.asarray(points).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    lo, hi = p.min(axis=0) - margin, p.max(axis=0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def wrap(theta, centre=0.0):
    """theta modulo 2 pi within pi of ``centre``."""
    return np.remainder(np.asarray(theta) - centre + math.pi, 2 * math.pi) - math.pi + centre
