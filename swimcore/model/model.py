"""A model of the family with its generated code: ``Model()`` (the paper's), ``Model(path)``,
``Model(lengths=[1, 1, 1])``, ``Model(spec)``.

Every model has the same interface, that of derive/core/family.py: ``rhs``,
``rhs_monodromy``, ``rhs_variational`` and ``rhs_model_sensitivities``, all taking
(t, theta, phi_1..phi_{N-1}, beta, gamma, omega).  The paper's model uses the committed
``generated/`` package (its rhs, rhs_monodromy and rhs_variational have these layouts for
N = 2); every other model, and the paper's model sensitivities, the package derived and
compiled on first use into the per-user cache (swimcore/model/cache.py).  A model is
validated when it is made; nothing is derived before its code is first asked for.

``model.with_values({"lengths[1]": 2.0})`` and ``model.replace(lengths=[1, 2])`` give the
model at changed values with no new derivation: a *parametric* model, whose code is the
parametric package of its number of links (derive/core/family.py's parametric_package:
the model parameters q a run-time vector, ``Model.q``), shared by every model of N links.
A parametric model never takes the paper's path (generated/), even at the paper's values,
so that a model varied about the paper's stays on one code path.
"""

import functools
import importlib
import os
import re
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import cache
from .spec import PAPER, ModelSpec

PARAMETER_NAMES = ("beta", "gamma", "omega")

_PAPER_MODULES = {
    "rhs": "generated.model",
    "rhs_monodromy": "generated.variational",
    "rhs_variational": "generated.variational",
}


def state_names(n: int) -> tuple[str, ...]:
    """(theta, phi_1, ..., phi_{N-1}); for N = 2 the paper's (theta, phi)."""
    return ("theta",) + (("phi",) if n == 2 else tuple(f"phi_{j}" for j in range(1, n)))


def model_parameter_names(n: int) -> tuple[str, ...]:
    """The model parameters of ``rhs_model_sensitivities``, in its order: every length but
    the head's and every stiffness but the first joint's (they are the units), every
    magnetisation and magnetisation angle, the drag ratio, the ellipticity."""
    return (
        tuple(f"lengths[{i}]" for i in range(1, n))
        + tuple(f"stiffness[{j}]" for j in range(1, n - 1))
        + tuple(f"magnetization[{i}]" for i in range(n))
        + tuple(f"magnetization_angle[{i}]" for i in range(n))
        + ("drag_ratio", "ellipticity")
    )


class Model:
    """A chain of N magnetic links and its generated right-hand sides."""

    spec: ModelSpec
    parametric: bool

    def __init__(
        self,
        model: "Model | ModelSpec | str | os.PathLike[str] | None" = None,
        *,
        parametric: bool = False,
        **keys: Any,
    ) -> None:
        self.parametric = bool(parametric)
        if isinstance(model, Model):
            self.parametric = self.parametric or model.parametric
            model = model.spec
        if model is not None and keys:
            raise ValueError("model: give a model (file or ModelSpec) or keys, not both")
        if model is None:
            self.spec = ModelSpec(**keys)
        elif isinstance(model, ModelSpec):
            self.spec = model
        else:
            self.spec = ModelSpec.from_file(model)

    def __repr__(self) -> str:
        return (
            f"Model({self.spec.name!r}, {self.n_links} links"
            f"{', parametric' if self.parametric else ''})"
        )

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Model)
            and self.content_hash == other.content_hash
            and self.parametric == other.parametric
        )

    def __hash__(self) -> int:
        return hash((self.content_hash, self.parametric))

    @functools.cached_property
    def q(self) -> NDArray[np.float64]:
        """The model parameters' values in the order of ``model_parameter_names`` (the
        run-time vector of a parametric package; a model's own package ignores it)."""
        return np.array([self.value(name) for name in self.model_parameter_names])

    def value(self, name: str) -> float:
        """The value of a model parameter (``lengths[1]``, ``drag_ratio``, ...)."""
        key, index = parse_parameter(name, self.n_links)
        v = getattr(self.spec, key)
        return float(v if index is None else v[index])

    def with_values(self, values: dict[str, float], name: str = "values") -> "Model":
        """The model with some model parameters changed ({"lengths[1]": 2.0, ...}, the
        names of ``model_parameter_names``), validated as a model file is (one-line
        errors naming the key); a parametric model (no derivation: the module docstring)."""
        if not isinstance(values, dict):
            raise ValueError(
                f"{name} must be a dict of model parameter values, got {type(values).__name__}"
            )
        keys = self.spec.as_dict()
        for key, v in values.items():
            field, index = parse_parameter(key, self.n_links, name)
            if index is None:
                keys[field] = v
            else:
                keys[field] = list(keys[field])
                keys[field][index] = v
        return self.replace(**{k: keys[k] for k in keys if k != "name"})

    def replace(self, **keys: Any) -> "Model":
        """The model with some of its file's keys changed (``lengths=[1, 2]``), validated
        as a model file is; a parametric model (no derivation: the module docstring)."""
        return Model(self.spec.replace(**keys), parametric=True)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def n_links(self) -> int:
        return self.spec.n_links

    @property
    def has_symmetry(self) -> bool:
        return self.spec.has_symmetry

    @functools.cached_property
    def content_hash(self) -> str:
        return self.spec.content_hash()

    @property
    def is_paper(self) -> bool:
        """Whether this is the paper's model (however written): it uses generated/."""
        return self.content_hash == _PAPER_HASH and not self.parametric

    @property
    def state_names(self) -> tuple[str, ...]:
        return state_names(self.n_links)

    @property
    def model_parameter_names(self) -> tuple[str, ...]:
        return model_parameter_names(self.n_links)

    parameter_names = PARAMETER_NAMES

    @property
    def solve(self) -> str:
        """How the code solves A u = b: "closed form" or "kernel" (derive/core/family.py)."""
        return "closed form" if self.is_paper else self.package.SOLVE

    @functools.cached_property
    def package(self) -> ModuleType:
        """The model's generated package from the cache (derived on first use): its own,
        or for a parametric model the parametric package of its number of links."""
        return cache.load(self.spec, f"{self.name!r}", self.parametric)

    def _function(self, name: str) -> Callable[..., Any]:
        if self.is_paper and name in _PAPER_MODULES:
            return getattr(importlib.import_module(_PAPER_MODULES[name]), name)
        fn = cache.function(self.package, name)
        if not self.parametric:
            return fn
        q = tuple(self.q)
        return lambda *args: fn(*args, *q)

    @property
    def rhs(self) -> Callable[..., Any]:
        """(thetadot, phidot_1..phidot_{N-1}, xdot, ydot) = rhs(t, *z, beta, gamma, omega)."""
        return self._function("rhs")

    @property
    def rhs_monodromy(self) -> Callable[..., Any]:
        """zdot (N), then d zdot / d z row-major (N x N)."""
        return self._function("rhs_monodromy")

    @property
    def rhs_variational(self) -> Callable[..., Any]:
        """f (N + 2), d(zdot, xdot)/dz ((N + 1) x N), d(zdot, xdot)/d(beta, gamma, omega)
        ((N + 1) x 3), each row-major."""
        return self._function("rhs_variational")

    @property
    def rhs_model_sensitivities(self) -> Callable[..., Any]:
        """d(zdot, xdot) / d(model_parameter_names) row-major ((N + 1) x P)."""
        return self._function("rhs_model_sensitivities")


def parse_parameter(name: str, n: int, argument: str | None = None) -> tuple[str, int | None]:
    """(model file key, index or None) of a model parameter's name; one-line errors
    naming it (and ``argument``, where given)."""
    where = f"{argument}: " if argument else ""
    names = model_parameter_names(n)
    if name not in names:
        m = re.fullmatch(r"(lengths|stiffness)\[0\]", str(name))
        why = (
            f" ({m.group(1)}[0] is the unit, 1)"
            if m
            else f" (the model parameters of {n} links: {', '.join(names)})"
        )
        raise ValueError(f"{where}unknown model parameter {name!r}{why}")
    m = re.fullmatch(r"(\w+)\[(\d+)\]", name)
    return (m.group(1), int(m.group(2))) if m else (name, None)


_PAPER_HASH = PAPER.content_hash()

#: what the API takes as a model: a Model, a ModelSpec or a model file's path
ModelLike = Model | ModelSpec | str | os.PathLike[str]
