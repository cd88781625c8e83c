"""The parameters that can be optimised (bifurcations/optimize.py), with their domains,
and the check of a box of them.

Each entry names its column in the sensitivities d(.)/dp that the integrator carries
(integrate.py: p = (beta, gamma, omega)); ``parameters(model)`` adds a model's own (a
length or stiffness ratio, a magnetisation or its angle, the drag ratio, the ellipticity:
Model.model_parameter_names), columns 3, 4, ... of nlink.orbit_derivatives.
"""

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..common import validate

if TYPE_CHECKING:
    from .model import Model


@dataclass(frozen=True)
class Parameter:
    """An optimisable parameter: its column in the sensitivities d(.)/dp and its domain
    (values > ``lower``)."""

    name: str
    index: int
    lower: float
    meaning: str


PARAMETERS = {
    "beta": Parameter("beta", 0, -math.inf, "oscillating field amplitude b h / k"),
    "gamma": Parameter("gamma", 1, -math.inf, "static field c h / k"),
    "omega": Parameter("omega", 2, 0.0, "field frequency Omega t_k"),
}


#: the domains of the model parameters (swimcore.model.spec validates a model the same way)
_MODEL_LOWER = {"lengths": 0.0, "stiffness": 0.0, "drag_ratio": 0.0}
_MODEL_MEANING = {
    "lengths": "link length / the head's",
    "stiffness": "joint stiffness / the first joint's",
    "magnetization": "link magnetisation / h",
    "magnetization_angle": "magnetisation angle to the link, radians",
    "drag_ratio": "c_n / c_t",
    "ellipticity": "the field's ellipticity",
}


def parameters(model: "Model | None" = None) -> dict[str, Parameter]:
    """{name: Parameter} of the field's parameters and, with a ``model``
    (swimcore.model.Model), its own."""
    if model is None:
        return dict(PARAMETERS)
    out = dict(PARAMETERS)
    for k, name in enumerate(model.model_parameter_names):
        key = name.split("[")[0]
        out[name] = Parameter(name, 3 + k, _MODEL_LOWER.get(key, -math.inf), _MODEL_MEANING[key])
    return out


def check_box(
    over: str | Iterable[str],
    bounds: Any,
    fixed: Mapping[str, Any] | None,
    over_name: str = "over",
    bounds_name: str = "bounds",
    fixed_name: str = "{}",
    model: "Model | None" = None,
) -> tuple[list[str], NDArray[np.float64], NDArray[np.float64], dict[str, float]]:
    """(names, lo, hi, fixed values) from the parameters optimised (the field's and, with
    a ``model``, its own), their bounds (one (lo, hi) pair each) and the fixed values of
    the field's others (a model parameter not optimised keeps the model's value);
    one-line ValueErrors that name the argument (``fixed_name`` formats a fixed
    parameter's name)."""
    known = parameters(model)
    over = [over] if isinstance(over, str) else list(over)
    if not over:
        raise ValueError(f"{over_name} must name at least one parameter")
    for name in over:
        if name not in known:
            raise ValueError(
                f"{over_name}: unknown parameter {validate.show(name)} (known: {', '.join(known)})"
            )
    if len(set(over)) < len(over):
        raise ValueError(f"{over_name} names a parameter twice: {' '.join(over)}")
    pairs: NDArray[np.object_] | list[Any] = (
        np.asarray(bounds, dtype=object).reshape(-1) if bounds is not None else []
    )
    if len(pairs) != 2 * len(over):
        raise ValueError(
            f"{bounds_name} needs a (lo, hi) pair for each of {', '.join(over)} "
            f"({2 * len(over)} numbers), got {validate.show(list(pairs))}"
        )
    lo, hi = np.empty(len(over)), np.empty(len(over))
    for i, name in enumerate(over):
        lo[i], hi[i] = validate.interval(f"{bounds_name} of {name}", pairs[2 * i : 2 * i + 2])
        if lo[i] <= known[name].lower:
            raise ValueError(
                f"{bounds_name} of {name} must lie above "
                f"{known[name].lower:g}, got {validate.show(lo[i])}"
            )
    fixed = dict(fixed or {})
    for name in fixed:
        if name in over:
            raise ValueError(
                f"{fixed_name.format(name)} is optimised ({over_name}): give "
                f"its range in {bounds_name}, not a value"
            )
        if name not in PARAMETERS:
            raise ValueError(f"{fixed_name.format(name)}: unknown parameter")
    for name, par in PARAMETERS.items():
        if name in over:
            continue
        if fixed.get(name) is None:
            raise ValueError(f"{fixed_name.format(name)} is required (it is held fixed)")
        fixed[name] = validate.number(fixed_name.format(name), fixed[name])
        if fixed[name] <= par.lower:
            raise ValueError(
                f"{fixed_name.format(name)} must be > {par.lower:g}, got "
                f"{validate.show(fixed[name])}"
            )
    return over, lo, hi, fixed
