"""Dimensionless parameters (beta, gamma, omega) of Section 2 and their physical origin."""

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..common import validate

#: the dimensionless parameters, in the order of every (beta, gamma, omega) tuple
PARAM_NAMES = ("beta", "gamma", "omega")
PARAM_INDEX = {name: i for i, name in enumerate(PARAM_NAMES)}


def _finite(name: str, value: Any) -> float:
    return validate.number(name, value)


@dataclass(frozen=True)
class Params:
    """beta = b h / k, gamma = c h / k, omega = Omega t_k (Section 2); omega > 0."""

    beta: float
    gamma: float
    omega: float

    def __post_init__(self) -> None:
        for name in ("beta", "gamma"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        object.__setattr__(self, "omega", validate.positive("omega", self.omega))
        if not math.isfinite(2 * math.pi / self.omega):
            raise validate.ArgumentError(
                "omega",
                f"is too small: the period 2 pi / omega = "
                f"2 pi / {self.omega!r} is not a finite number",
            )

    @property
    def period(self) -> float:
        """T = 2 pi / omega, in units of t_k."""
        return 2 * math.pi / self.omega

    def replace(self, **changes: float) -> "Params":
        unknown = set(changes) - set(PARAM_NAMES)
        if unknown:
            raise ValueError(f"unknown parameter {sorted(unknown)[0]!r} (use beta, gamma, omega)")
        return Params(**{**self.as_dict(), **changes})

    def as_dict(self) -> dict[str, float]:
        return {"beta": self.beta, "gamma": self.gamma, "omega": self.omega}

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.beta, self.gamma, self.omega)


#: what the API takes as parameters: Params, {"beta": .., "gamma": .., "omega": ..} or a
#: (beta, gamma, omega) sequence
ParamsLike = Params | Mapping[str, float] | Sequence[float] | NDArray[np.float64]


def as_params(value: ParamsLike, name: str = "params") -> Params:
    """Params from a Params, a mapping (beta=, gamma=, omega=) or a (beta, gamma, omega)."""
    if isinstance(value, Params):
        return value
    if isinstance(value, dict):
        extra = set(value) - {"beta", "gamma", "omega"}
        missing = {"beta", "gamma", "omega"} - set(value)
        if extra or missing:
            raise validate.ArgumentError(
                name, f"must have the keys beta, gamma, omega, got {sorted(map(str, value))}"
            )
        return Params(**value)
    if isinstance(value, (tuple, list, np.ndarray)) and len(value) == 3:
        return Params(*value)
    raise validate.invalid(name, "Params, a dict or a (beta, gamma, omega) tuple", value)


@dataclass(frozen=True)
class Scales:
    """SI units of the dimensionless results: time t_k [s], length l [m], speed l / t_k [m/s]."""

    time: float
    length: float

    @property
    def speed(self) -> float:
        return self.length / self.time


def from_physical(
    l: float,  # noqa: E741 (the paper's link length)
    c_t: float,
    k: float,
    h: float,
    b: float,
    c: float,
    Omega: float,
) -> tuple[Params, Scales]:
    """Dimensionless parameters and scales from SI values (Section 2).

    l link length [m], c_t tangential drag coefficient [N s / m^2], k spring stiffness
    [N m / rad], h magnetisation [A m^2], b, c field amplitudes [T], Omega [rad/s].
    Returns (Params, Scales); multiply a dimensionless speed by ``scales.speed``.
    """
    vals = {
        n: _finite(n, v) for n, v in dict(l=l, c_t=c_t, k=k, h=h, b=b, c=c, Omega=Omega).items()
    }
    for n in ("l", "c_t", "k", "Omega"):
        validate.positive(n, vals[n])
    try:
        t_k = vals["c_t"] * vals["l"] ** 3 / vals["k"]
    except OverflowError:
        t_k = math.inf
    if not (math.isfinite(t_k) and t_k > 0 and math.isfinite(vals["l"] / t_k)):
        raise ValueError(f"c_t l^3 / k = {validate.show(t_k)} s is not a usable time scale")
    p = Params(
        beta=vals["b"] * vals["h"] / vals["k"],
        gamma=vals["c"] * vals["h"] / vals["k"],
        omega=vals["Omega"] * t_k,
    )
    return p, Scales(time=t_k, length=vals["l"])
