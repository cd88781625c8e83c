"""The paper's analysis of the model: the printed equations and errata, the small-phi reduction,
harmonic balance, the asymptotics (Eq. 5-27) and docs/derivation.md.  Uses derive.core."""
