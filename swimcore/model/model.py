"""A model of the family with its generated code: ``Model()`` (the paper's), ``Model(path)``,
``Model(lengths=[1, 1, 1])``, ``Model(spec)`` (issue 19).

Every model has the same interface, that of derive/core/family.py: ``rhs``,
``rhs_monodromy``, ``rhs_variational`` and ``rhs_model_sensitivities``, all taking
(t, theta, phi_1..phi_{N-1}, beta, gamma, omega).  The paper's model uses the committed
``generated/`` package (its rhs, rhs_monodromy and rhs_variational have these layouts for
N = 2); every other model, and the paper's model sensitivities, the package derived and
compiled on first use into the per-user cache (swimcore/model/cache.py).  A model is
validated when it is made; nothing is derived before its code is first asked for.
"""
import functools
import importlib

from . import cache
from .spec import PAPER, ModelSpec

PARAMETER_NAMES = ("beta", "gamma", "omega")

_PAPER_MODULES = {"rhs": "generated.model", "rhs_monodromy": "generated.variational",
                  "rhs_variational": "generated.variational"}


def state_names(n):
    """(theta, phi_1, ..., phi_{N-1}); for N = 2 the paper's (theta, phi)."""
    return ("theta",) + (("phi",) if n == 2 else tuple(f"phi_{j}" for j in range(1, n)))


def model_parameter_names(n):
    """The model parameters of ``rhs_model_sensitivities``, in its order: every length but
    the head's and every stiffness but the first joint's (they are the units), every
    magnetisation and magnetisation angle, the drag ratio, the ellipticity."""
    return (tuple(f"lengths[{i}]" for i in range(1, n))
            + tuple(f"stiffness[{j}]" for j in range(1, n - 1))
            + tuple(f"magnetization[{i}]" for i in range(n))
            + tuple(f"magnetization_angle[{i}]" for i in range(n))
            + ("drag_ratio", "ellipticity"))


class Model:
    """A chain of N magnetic links and its generated right-hand sides."""

    def __init__(self, model=None, **keys):
        if isinstance(model, Model):
            model = model.spec
        if model is not None and keys:
            raise ValueError("model: give a model (file or ModelSpec) or keys, not both")
        if model is None:
            self.spec = ModelSpec(**keys)
        elif isinstance(model, ModelSpec):
            self.spec = model
        else:
            self.spec = ModelSpec.from_file(model)

    def __repr__(self):
        return f"Model({self.spec.name!r}, {self.n_links} links)"

    def __eq__(self, other):
        return isinstance(other, Model) and self.content_hash == other.content_hash

    def __hash__(self):
        return hash(self.content_hash)

    @property
    def name(self):
        return self.spec.name

    @property
    def n_links(self):
        return self.spec.n_links

    @property
    def has_symmetry(self):
        return self.spec.has_symmetry

    @functools.cached_property
    def content_hash(self):
        return self.spec.content_hash()

    @property
    def is_paper(self):
        """Whether this is the paper's model (however written): it uses generated/."""
        return self.content_hash == _PAPER_HASH

    @property
    def state_names(self):
        return state_names(self.n_links)

    @property
    def model_parameter_names(self):
        return model_parameter_names(self.n_links)

    parameter_names = PARAMETER_NAMES

    @property
    def solve(self):
        """How the code solves A u = b: "closed form" or "kernel" (derive/core/family.py)."""
        return "closed form" if self.is_paper else self.package.SOLVE

    @functools.cached_property
    def package(self):
        """The model's generated package from the cache (derived on first use)."""
        return cache.load(self.spec, f"{self.name!r}")

    def _function(self, name):
        if self.is_paper and name in _PAPER_MODULES:
            return getattr(importlib.import_module(_PAPER_MODULES[name]), name)
        return cache.function(self.package, name)

    @property
    def rhs(self):
        """(thetadot, phidot_1..phidot_{N-1}, xdot, ydot) = rhs(t, *z, beta, gamma, omega)."""
        return self._function("rhs")

    @property
    def rhs_monodromy(self):
        """zdot (N), then d zdot / d z row-major (N x N)."""
        return self._function("rhs_monodromy")

    @property
    def rhs_variational(self):
        """f (N + 2), d(zdot, xdot)/dz ((N + 1) x N), d(zdot, xdot)/d(beta, gamma, omega)
        ((N + 1) x 3), each row-major."""
        return self._function("rhs_variational")

    @property
    def rhs_model_sensitivities(self):
        """d(zdot, xdot) / d(model_parameter_names) row-major ((N + 1) x P)."""
        return self._function("rhs_model_sensitivities")


_PAPER_HASH = PAPER.content_hash()
