"""Floquet multipliers in log form (Section 3.1), representable however unstable (or
strongly stable) the orbit.

The monodromy of a very unstable orbit overflows (spectral radius e^100 and more at small
omega) while det M = exp(int tr J dt) underflows (e^-1100 at omega = 0.05).  Both are
kept as logs: the product of the segment monodromies is normalised as it is formed,
M = e^s P with ||P||_F = 1, and log det M is the integral of tr J beside the state
(Liouville; ``integrate.I_LOGDET``).  For a 2x2 matrix the eigenvalues then follow from
tr P and det P = exp(log det M - 2 s): the large one from the quadratic formula (no
cancellation), the small one as det / large, in logs.  A strongly stable orbit's
monodromy would underflow within one shooting segment instead: the shooting mesh bounds
each segment's decay as it bounds its growth (shooting.strain), so the product stays
representable in this form (log spectral radius -9879 at beta 10, gamma 1, omega 1e-3).
"""

import math
import sys
from dataclasses import dataclass

import numpy as np


@dataclass
class LogMonodromy:
    """M = exp(log_scale) * P with ||P||_F = 1, and log det M."""

    P: np.ndarray
    log_scale: float
    log_det: float

    @classmethod
    def product(cls, jacobians, log_det):
        """M_{K-1} ... M_1 M_0 of the segment monodromies, normalised as it is formed
        (2 x 2 products in floats: a numpy call per product would cost more)."""
        a, b, c, d, s = 1.0, 0.0, 0.0, 1.0, 0.0
        for (m00, m01), (m10, m11) in np.asarray(jacobians, dtype=float).tolist():
            a, b, c, d = (
                m00 * a + m01 * c,
                m00 * b + m01 * d,
                m10 * a + m11 * c,
                m10 * b + m11 * d,
            )
            nrm = math.hypot(a, b, c, d)
            # not representable (a monodromy of subnormal entries has lost its digits:
            # single shooting gave log rho -1487, the subnormal floor, for -2470)
            if not (sys.float_info.min < nrm < math.inf):
                return cls(np.full((2, 2), np.nan), math.nan, math.nan)
            a, b, c, d, s = a / nrm, b / nrm, c / nrm, d / nrm, s + math.log(nrm)
        return cls(np.array([[a, b], [c, d]]), s, float(log_det))

    def squared(self):
        """(S M_half)^2 = M_half^2 for symmetric orbits (dS = -I)."""
        lm = LogMonodromy.product((self.P, self.P), 2 * self.log_det)
        lm.log_scale += 2 * self.log_scale
        return lm

    def matrix(self):
        """M itself (entries inf where it overflows)."""
        with np.errstate(over="ignore"):
            return self.P * _exp(self.log_scale)

    def scaled_det_shift(self, sigma):
        """det(M - sigma I) / (1 + ||M||_F): a smooth test function whose zero is a
        multiplier sigma (real), bounded however large M is."""
        s = self.log_scale
        norm = np.logaddexp(0.0, s)  # log(1 + e^s)
        return float(
            _exp(self.log_det - norm)
            - sigma * np.trace(self.P) * _exp(s - norm)
            + sigma * sigma * _exp(-norm)
        )


@dataclass
class Multipliers:
    """Floquet multipliers, largest modulus first: their values where representable
    (inf where they overflow, nan where they underflow) and the natural logs of their
    moduli, always finite."""

    values: np.ndarray  # complex, shape (2,)
    log_moduli: np.ndarray  # float, shape (2,), largest first

    @property
    def log_spectral_radius(self):
        return float(self.log_moduli[0])

    @property
    def spectral_radius(self):
        """inf where it overflows, nan where it underflows (as ``values``)."""
        return float(_value(self.log_moduli[0]))


def multipliers(lm):
    """The eigenvalues of M = e^s P (log_det = log det M) in log form."""
    P, s, L = lm.P, lm.log_scale, lm.log_det
    if not (math.isfinite(s) and math.isfinite(L)):
        return Multipliers(np.full(2, np.nan, complex), np.full(2, np.nan))
    tr = float(np.trace(P))
    d = _exp(L - 2 * s)  # det P, from Liouville (no cancellation)
    disc = tr * tr - 4 * d
    if disc >= 0:
        mu1 = 0.5 * (tr + math.copysign(math.sqrt(disc), tr))
        if mu1 == 0.0:  # P nilpotent to working accuracy
            return Multipliers(np.zeros(2, complex), np.array([-math.inf, -math.inf]))
        log1 = s + math.log(abs(mu1))
        log2 = L - log1
        sign2 = math.copysign(1.0, mu1)  # det > 0: both real multipliers have one sign
        vals = np.array([math.copysign(_value(log1), mu1), sign2 * _value(log2)], dtype=complex)
        return Multipliers(vals, np.array([log1, log2]))
    angle = math.atan2(math.sqrt(-disc), tr)
    r = _value(L / 2)
    vals = np.array(
        [
            r * complex(math.cos(angle), math.sin(angle)),
            r * complex(math.cos(angle), -math.sin(angle)),
        ]
    )
    return Multipliers(vals, np.array([L / 2, L / 2]))


def _value(log_modulus):
    """exp(log_modulus) as a multiplier's modulus: inf where it overflows, nan where it
    underflows (a multiplier is never 0; only its log is representable then)."""
    return math.nan if log_modulus < -708.0 else _exp(log_modulus)


def _exp(x):
    """exp without OverflowError: inf beyond the float range."""
    if math.isnan(x):
        return math.nan
    return math.exp(x) if x < 709.0 else math.inf
