"""find_orbit, flow_map and stroboscopic_map for any model of the family: the
paper's model (model None, or a Model, ModelSpec or file that is the paper's however
written) goes to orbits.py exactly as it is; any other model to nlink.py, in N dimensions.

The dispatch sits here, above both, rather than in orbits.py: nlink builds on orbits (its
ChainOrbit is an Orbit), so orbits importing nlink would be an import cycle.
"""

import functools
import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model import Model
from ..model.model import ModelLike
from ..model.params import ParamsLike
from . import nlink, orbits


def _dispatch(
    paper: Callable[..., Any],
    chain: Callable[..., Any],
    adapt: Callable[[Model, dict[str, Any]], None] | None = None,
) -> Callable[..., Any]:
    """``paper`` with a keyword ``model``: ``chain`` for a model other than the paper's
    (``adapt(model, kwargs)`` adjusts its keywords first)."""

    @functools.wraps(paper)
    def function(*args: Any, model: ModelLike | None = None, **kwargs: Any) -> Any:
        if model is not None:
            model = nlink.as_model(model)
            if not model.is_paper:
                if adapt is not None:
                    adapt(model, kwargs)
                return chain(*args, model=model, **kwargs)
        return paper(*args, **kwargs)

    # the signature help() shows: the paper's, with ``model`` before any **kwargs
    signature = inspect.signature(paper)
    params = list(signature.parameters.values())
    at = len(params) - (bool(params) and params[-1].kind == inspect.Parameter.VAR_KEYWORD)
    params.insert(at, inspect.Parameter("model", inspect.Parameter.KEYWORD_ONLY, default=None))
    # inspect reads __signature__ (typeshed's function type does not declare it)
    function.__signature__ = signature.replace(parameters=params)  # type: ignore[attr-defined]
    function.__doc__ = (paper.__doc__ or "") + (
        "\n    ``model``: a swimcore.Model, ModelSpec or model file (None: the paper's); any "
        f"model but the paper's runs in N dimensions (nlink.{chain.__name__}).\n"
    )
    return function


def _method(model: Model, kwargs: dict[str, Any]) -> None:
    """orbits.find_orbit's method "symmetric" for a model without the half-period symmetry
    is full-period shooting ("periodic": the orbit says which); none given: the model's."""
    if kwargs.get("method") == "symmetric" and not model.has_symmetry:
        kwargs["method"] = "periodic"


if TYPE_CHECKING:
    # what the dispatchers take and return (orbits.py's arguments, with ``model``);
    # the defaults are orbits.py's (nlink.py's for a model of the family)

    def find_orbit(
        params: ParamsLike,
        branch: str = ...,
        guess: ArrayLike | None = ...,
        method: str | None = ...,
        tol: float | None = ...,
        max_iter: int = ...,
        rtol: float = ...,
        atol: float = ...,
        homotopy_steps: int = ...,
        max_steps: int = ...,
        *,
        model: ModelLike | None = None,
    ) -> orbits.Orbit: ...

    def flow_map(
        params: ParamsLike,
        z0: ArrayLike,
        t1: float,
        rtol: float = ...,
        atol: float = ...,
        max_steps: int = ...,
        *,
        model: ModelLike | None = None,
    ) -> orbits.MapResult | nlink.ChainMap: ...

    def stroboscopic_map(
        params: ParamsLike, z0: ArrayLike, *, model: ModelLike | None = None, **tol: Any
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...

else:
    find_orbit = _dispatch(orbits.find_orbit, nlink.find_orbit, _method)
    flow_map = _dispatch(orbits.flow_map, nlink.flow_map)
    stroboscopic_map = _dispatch(orbits.stroboscopic_map, nlink.stroboscopic_map)
