"""The model: its dimensionless parameters (Params, from_physical) and its generated code.
Uses swimcore.common."""
