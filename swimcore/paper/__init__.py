"""The paper's application: the reproduction, its claims and evidence, the paper's figures and
windows. Uses the whole library; nothing in the library uses it."""
