"""The Fourier basis of the numerical harmonic balance and its solution (hbnum.py for the
paper's model, hbchain.py for any model of the family)."""

import math
from dataclasses import dataclass

import numpy as np

from ..model.params import Params


class Basis:
    """Fourier basis up to harmonic N sampled at M times over one period."""

    def __init__(self, n_harmonics, omega, n_samples=None):
        if int(n_harmonics) < 1:
            raise ValueError(f"n_harmonics must be >= 1, got {n_harmonics!r}")
        self.N = int(n_harmonics)
        self.M = n_samples or max(64, 8 * self.N + 16)
        self.omega = omega
        self.t = np.arange(self.M) * (2 * math.pi / omega) / self.M
        cols, dcols, ddcols = [np.ones(self.M)], [np.zeros(self.M)], [np.zeros(self.M)]
        for k in range(1, self.N + 1):
            c, s, kw = np.cos(k * omega * self.t), np.sin(k * omega * self.t), k * omega
            cols += [c, s]
            dcols += [-kw * s, kw * c]
            ddcols += [-(kw**2) * c, -(kw**2) * s]
        self.E, self.dE, self.ddE = (np.array(cols).T, np.array(dcols).T, np.array(ddcols).T)
        self.P = np.linalg.pinv(self.E)  # Galerkin projection
        self.size = 2 * self.N + 1

    def project(self, samples):
        return self.P @ samples


@dataclass
class HarmonicSolution:
    params: Params
    model: str
    n_harmonics: int
    coefficients: np.ndarray  # (variables, 2N+1)
    residual: float
    converged: bool

    @property
    def z0(self):
        """(theta(0), phi(0)) (phi only for Eq. 4): the sum of the cos coefficients."""
        c = self.coefficients
        return np.array([c[i, 0] + c[i, 1::2].sum() for i in range(c.shape[0])])

    @property
    def theta_mean(self):
        return float(self.coefficients[0, 0])
