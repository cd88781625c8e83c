"""The model-generic pipeline: symbols, the chain's mechanics (drag law, force balance), the
dimensionless equations, variational equations and the numba code generator.  Uses sympy only."""
