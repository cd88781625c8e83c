"""swimcore: fast numerics for the two-link magnetic microswimmer, on the generated code."""
