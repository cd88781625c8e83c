"""find_orbit, flow_map and stroboscopic_map for any model of the family: the
paper's model (model None, or a Model, ModelSpec or file that is the paper's however
written) goes to orbits.py exactly as it is; any other model to nlink.py, in N dimensions.

The dispatch sits here, above both, rather than in orbits.py: nlink builds on orbits (its
ChainOrbit is an Orbit), so orbits importing nlink would be an import cycle.
"""

import functools
import inspect

from . import nlink, orbits


def _dispatch(paper, chain, adapt=None):
    """``paper`` with a keyword ``model``: ``chain`` for a model other than the paper's
    (``adapt(model, kwargs)`` adjusts its keywords first)."""

    @functools.wraps(paper)
    def function(*args, model=None, **kwargs):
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
    at = len(params) - (params and params[-1].kind == inspect.Parameter.VAR_KEYWORD)
    params.insert(at, inspect.Parameter("model", inspect.Parameter.KEYWORD_ONLY, default=None))
    function.__signature__ = signature.replace(parameters=params)
    function.__doc__ = (paper.__doc__ or "") + (
        "\n    ``model``: a swimcore.Model, ModelSpec or model file (None: the paper's); any "
        f"model but the paper's runs in N dimensions (nlink.{chain.__name__}).\n"
    )
    return function


def _method(model, kwargs):
    """orbits.find_orbit's method "symmetric" for a model without the half-period symmetry
    is full-period shooting ("periodic": the orbit says which); none given: the model's."""
    if kwargs.get("method") == "symmetric" and not model.has_symmetry:
        kwargs["method"] = "periodic"


find_orbit = _dispatch(orbits.find_orbit, nlink.find_orbit, _method)
flow_map = _dispatch(orbits.flow_map, nlink.flow_map)
stroboscopic_map = _dispatch(orbits.stroboscopic_map, nlink.stroboscopic_map)
