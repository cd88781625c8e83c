"""The model: its dimensionless parameters (Params, from_physical), the model family's
ModelSpec and Model with its generated code.  Uses swimcore.common, and derive/ only to
derive a model's code on first use (imported inside swimcore/model/cache.py's functions)."""

from .model import Model  # noqa: F401
