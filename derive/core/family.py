"""A model's generated package: the same interface for every model of the family.

``package(spec)`` renders, for a model (swimcore.model.spec.ModelSpec or any object with
its attributes), the files of one self-contained package:

- ``__init__.py``: what the package is: N_LINKS, STATE_NAMES, PARAMETER_NAMES (beta,
  gamma, omega), MODEL_PARAMETER_NAMES, HAS_SYMMETRY, SOLVE, MODEL (the model's keys but
  its name: a package depends on the model's content alone), CONTENT_HASH, SOURCE_HASH;
- ``model.py``: ``rhs(t, theta, phi_1..phi_{N-1}, beta, gamma, omega)`` ->
  (thetadot, phidot_1..phidot_{N-1}, xdot, ydot): Eq. 4 and Eq. 25 generalised;
- ``variational.py``: ``rhs_monodromy`` -> zdot (N), then d zdot / d z row-major (N x N);
  ``rhs_variational`` -> f (N + 2), then d(zdot, xdot) / d z row-major ((N + 1) x N),
  then d(zdot, xdot) / d(beta, gamma, omega) row-major ((N + 1) x 3).  For N = 2 these are
  the layouts of generated/variational.py;
- ``flow.py``: the compiled adaptive DOP853 flow of z, x, y, the means, the monodromy and
  the sensitivities (derive/core/flow.py's template, the levels of
  swimcore/dynamics/integrate.py for N links);
- ``sensitivities.py``: ``rhs_model_sensitivities`` -> d(zdot, xdot) / d(model parameters)
  row-major ((N + 1) x P), the parameters MODEL_PARAMETER_NAMES: every length but the
  head's and every stiffness but the first joint's (the units), every magnetisation and
  magnetisation angle, the drag ratio and the ellipticity.

``parametric_package(n)`` renders the same files for N links with the model parameters q
as run-time arguments (every function takes them after omega, the flow as a vector): one
package for every model of N links, so that a model at changed values (a continuation or
an optimisation in a tail length) needs no derivation.  It always takes
the kernel solve; its cost against a model's own package is PARAMETRIC_COST.

Two solves of A u = b (A9 for N links, derive/core/chain.py): "closed form", u = A^-1 b
solved symbolically (A12 generalised) and differentiated; "kernel", A(q) and b(q, t) and
their derivatives generated and solved in the kernel by a written-out Cholesky
factorisation (derive/core/linsolve.py), the derivatives by implicit differentiation,
A du/ds = db/ds - (dA/ds) u for every direction s.  The model sensitivities always take
the kernel solve (the closed form is derived at the model's values, not in symbols).
"""

import functools
import json

import sympy as sp

from . import chain, flow, linsolve
from .codegen import Function, comments, output_symbol, render_module
from .provenance import source_hash
from .symbols import PARAMS, t, theta

SOLVES = ("closed form", "kernel")

#: the closed form up to 3 links, the kernel solve beyond, measured (2 shared cores):
#: compiled, the closed form is the faster, rhs / rhs_monodromy / rhs_variational in
#: 146 / 146 / 252 ns against 142 / 194 / 316 ns at N = 2 and 218 / 351 / 610 ns against
#: 429 / 659 / 878 ns at N = 3, for a longer derivation (N = 3: 10 s against 2 s; both
#: compile in 8 s); at N = 4 its symbolic solve alone took 6 minutes, the kernel solve's
#: whole package 4 s
CLOSED_FORM_MAX_LINKS = 3

#: a parametric package's cost against a model's own (closed form, constants compiled in),
#: measured on 2 shared cores (ns per call of the flow's derivative at the levels of rhs /
#: rhs_monodromy / rhs_variational; one stroboscopic map with its monodromy at beta = 10,
#: gamma = 1, omega = 10).  So a model keeps its own package, and only a model at changed
#: values (Model.with_values, Model.replace) takes the parametric one; cold, deriving and
#: compiling the parametric package took 36 s at N = 3 (its own: 30 s)
PARAMETRIC_COST = {
    2: "rhs / rhs_monodromy / rhs_variational 368 / 432 / 592 ns against 365 / 430 / 580 ns; "
    "a stroboscopic map 706 us against 457 us",
    3: "rhs / rhs_monodromy / rhs_variational 857 / 1169 / 1710 ns against 283 / 450 / 342 "
    "ns; a stroboscopic map 1234 us against 411 us",
}

COMMAND = "python -m derive --model <model file>"
SOURCE = "derive/core/family.py, derive/core/chain.py"

#: model parameter symbols' names in the model file's keys
_KEYS = {"l": "lengths", "k": "stiffness", "M": "magnetization", "alpha": "magnetization_angle"}


def state_symbols(n):
    """z = (theta, phi_1, ..., phi_{N-1}) (for N = 2: the paper's (theta, phi))."""
    return (theta, *chain.chain_symbols(n).joints)


def arguments(n, parametric=False):
    """(t, theta, phi_1..phi_{N-1}, beta, gamma, omega): every generated function's; a
    parametric package's functions take the model parameters q after them (in the order
    of ``model_parameter_names``)."""
    q = chain.chain_symbols(n).parameters() if parametric else ()
    return (t, *state_symbols(n), *PARAMS, *q)


def model_parameter_names(n):
    """The model parameters of the sensitivities, as the model file names them
    (``lengths[1]``, ..., ``drag_ratio``, ``ellipticity``)."""
    s = chain.chain_symbols(n)
    names = []
    for p in s.parameters():
        if p == s.drag_ratio:
            names.append("drag_ratio")
        elif p == s.ellipticity:
            names.append("ellipticity")
        else:
            key, index = str(p).split("_")
            names.append(f"{_KEYS[key]}[{int(index) - 1}]")
    return tuple(names)


def default_solve(n):
    return "closed form" if n <= CLOSED_FORM_MAX_LINKS else "kernel"


def _world(u0, u1, cos_t, sin_t):
    """(xdot, ydot) from the head's (v_t, v_n) (A13)."""
    return cos_t * u0 - sin_t * u1, sin_t * u0 + cos_t * u1


@functools.cache
def _system_derivative(n, s):
    """(dA/ds, db/ds) of the chain in symbolic model parameters (shared by every function
    and every model of N links).  A depends on the joint angles and the drag (A8), not on
    theta or the field."""
    A, b = chain.assembled_system(n)
    dA = A.applyfunc(lambda e: e.diff(s)) if s in A.free_symbols else sp.zeros(*A.shape)
    return dA, b.applyfunc(lambda e: e.diff(s))


class _Kernel:
    """The pieces of a kernel-solve function: its outputs (A, b and their derivatives in
    the directions asked; cos theta and sin theta where ``world``), then the steps solving
    for u and every du/ds.  Directions are symbols: the state's, the field's or the model's
    parameters.  ``first``: how many directions make the outputs computed first, by the
    same code as a function of those directions alone (codegen.Function.first)."""

    def __init__(self, n, values, directions, world=True, first=None):
        self.n, self.size, self.parametric = n, n + 2, not values
        A_sym, b_sym = chain.assembled_system(n)
        A, b = A_sym.xreplace(values), b_sym.xreplace(values)
        self.outputs, self.first = [], ()
        a = {(i, j): self._input(A[i, j]) for i in range(self.size) for j in range(i + 1)}
        c = [self._input(e) for e in b]
        derivatives = []
        for k, s in enumerate(directions):
            if k == first:
                self.first = tuple(range(len(self.outputs)))
            dA, db = (m.xreplace(values) for m in _system_derivative(n, s))
            derivatives.append(
                (
                    {(i, j): self._input(dA[i, j]) for i in range(self.size) for j in range(i + 1)},
                    [self._input(e) for e in db],
                )
            )
        if world:
            self.cos_t, self.sin_t = self._input(sp.cos(theta)), self._input(sp.sin(theta))
        factor = linsolve.cholesky(a, self.size)
        steps, u = linsolve.solve(factor, c, "u")
        steps = factor[0] + steps
        self.u, self.du = u, []
        for k, (dA, db) in enumerate(derivatives):
            rhs = [
                db[i]
                - sum((dA[max(i, j), min(i, j)] * u[j] for j in range(self.size)), sp.Integer(0))
                for i in range(self.size)
            ]
            more, du = linsolve.solve(factor, rhs, f"du{k}")
            steps += more
            self.du.append(du)
        self.steps = tuple(steps)

    def _input(self, expr):
        if expr == 0:
            return sp.Integer(0)
        self.outputs.append(expr)
        return output_symbol(len(self.outputs) - 1)

    def f(self):
        """(thetadot, phidot_j, xdot, ydot)."""
        return tuple(self.u[2:]) + _world(self.u[0], self.u[1], self.cos_t, self.sin_t)

    def rows(self, k, with_x=True, dtheta=False):
        """d(zdot, xdot)/ds_k; ``dtheta``: s_k is theta, which also turns (v_t, v_n) (A13)."""
        du = self.du[k]
        out = list(du[2:])
        if with_x:
            xdot = _world(du[0], du[1], self.cos_t, self.sin_t)[0]
            if dtheta:
                xdot -= _world(self.u[0], self.u[1], self.cos_t, self.sin_t)[1]
            out.append(xdot)
        return out

    def function(self, name, returns, doc):
        return Function(
            name,
            arguments(self.n, self.parametric),
            tuple(self.outputs),
            doc,
            inline=True,
            first=self.first,
            steps=self.steps,
            returns=tuple(returns),
            optimizations=None,
        )


def _row_major(columns):
    """Entries (row i, column k) row-major from the columns d(rows)/ds_k."""
    return [col[i] for i in range(len(columns[0])) for col in columns]


_DOCS = {
    "rhs": "(thetadot, phidot_1..phidot_{N-1}, xdot, ydot): Eq. 4 and Eq. 25 for N links.",
    "rhs_monodromy": "zdot (N), then d zdot / d z row-major (N x N): what the monodromy needs.",
    "rhs_variational": (
        "f (N + 2), then d(zdot, xdot) / d z row-major ((N + 1) x N), then "
        "d(zdot, xdot) / d(beta, gamma, omega) row-major ((N + 1) x 3)."
    ),
    "rhs_model_sensitivities": (
        "d(zdot, xdot) / d(MODEL_PARAMETER_NAMES) row-major ((N + 1) x P), by the kernel solve."
    ),
}


def _values(n, spec):
    """{model parameter symbol: value} of a model; {} (the symbols kept) for None, the
    parametric package of N links."""
    return {} if spec is None else chain.chain_symbols(n).values(spec)


def _kernel_functions(n, spec):
    z = state_symbols(n)
    values = _values(n, spec)
    rhs = _Kernel(n, values, ())
    mono = _Kernel(n, values, z, world=False)
    var = _Kernel(n, values, z + PARAMS, first=len(z))
    zcols = [var.rows(k, dtheta=(k == 0)) for k in range(n)]
    pcols = [var.rows(n + k) for k in range(3)]
    return (
        rhs.function("rhs", rhs.f(), _DOCS["rhs"]),
        mono.function(
            "rhs_monodromy",
            tuple(mono.u[2:]) + tuple(_row_major([mono.rows(k, with_x=False) for k in range(n)])),
            _DOCS["rhs_monodromy"],
        ),
        var.function(
            "rhs_variational",
            var.f() + tuple(_row_major(zcols)) + tuple(_row_major(pcols)),
            _DOCS["rhs_variational"],
        ),
    )


def _closed_form_functions(spec):
    n = len(spec.lengths)
    z = state_symbols(n)
    f = chain.dimensionless_rhs(spec)
    rows = sp.Matrix(f[: n + 1])
    dz, dp = rows.jacobian(z), rows.jacobian(PARAMS)
    mono = tuple(f[:n]) + tuple(dz[:n, :])
    # the monodromy's outputs first and on their own: rhs_variational and rhs_monodromy
    # agree to the last bit (codegen.Function.first)
    first = tuple(range(n)) + tuple(range(n + 2, n + 2 + n * n))
    args = arguments(n)
    return (
        Function("rhs", args, f, _DOCS["rhs"], inline=True),
        Function("rhs_monodromy", args, mono, _DOCS["rhs_monodromy"], inline=True),
        Function(
            "rhs_variational",
            args,
            tuple(f) + tuple(dz) + tuple(dp),
            _DOCS["rhs_variational"],
            inline=True,
            first=first,
        ),
    )


def _sensitivities(n, spec):
    params = chain.chain_symbols(n).parameters()
    k = _Kernel(n, _values(n, spec), params)
    return k.function(
        "rhs_model_sensitivities",
        _row_major([k.rows(i) for i in range(len(params))]),
        _DOCS["rhs_model_sensitivities"],
    )


def _content(spec):
    """The model's keys but its name, as the package records them."""
    keys = (
        "lengths",
        "stiffness",
        "magnetization",
        "magnetization_angle",
        "drag_ratio",
        "ellipticity",
    )
    return {
        key: list(v) if isinstance(v, (tuple, list)) else v
        for key in keys
        for v in (getattr(spec, key),)
    }


def _chosen(spec, solve):
    """``solve``, checked, or the model's default (``default_solve``)."""
    solve = default_solve(len(spec.lengths)) if solve is None else solve
    if solve not in SOLVES:
        raise ValueError(f"solve must be one of {', '.join(SOLVES)}, got {solve!r}")
    return solve


def package(spec, solve=None):
    """{file name: text} of the model's package; ``solve``: "closed form" or "kernel"
    (default: ``default_solve``)."""
    return dict(_package(spec, _chosen(spec, solve)))


def right_hand_sides(spec, solve=None):
    """(rhs, rhs_monodromy, rhs_variational) of the model's package (codegen.Function):
    what its model.py and variational.py render (generated/ holds the paper's model's,
    derive/__main__.py)."""
    return _right_hand_sides(spec, _chosen(spec, solve))


@functools.cache
def _right_hand_sides(spec, solve):
    if solve == "closed form":
        return _closed_form_functions(spec)
    return _kernel_functions(len(spec.lengths), spec)


@functools.cache
def _package(spec, solve):
    n = len(spec.lengths)
    content_hash = spec.content_hash()
    how = (
        "closed form, u = A^-1 b solved symbolically (A12 for N links) and differentiated"
        if solve == "closed form"
        else "kernel, A(q), b(q, t) generated and A u = b solved in the kernel by Cholesky"
    )
    how += (
        f" (the default up to {CLOSED_FORM_MAX_LINKS} links: family.CLOSED_FORM_MAX_LINKS)"
        if solve == default_solve(n)
        else " (chosen by --solve)"
    )
    notes = (
        f"Model: {n} links, content sha256 {content_hash}",
        f"Solve: {how}",
        "Model parameters: compiled in as constants (the model's values)",
    )
    fns = _right_hand_sides(spec, solve)
    return _files(n, spec, fns, notes, solve, content_hash)


@functools.cache
def parametric_package(n):
    """{file name: text} of the parametric package of N links: every function (and the
    flow) takes the model parameters q (``model_parameter_names``) as run-time arguments,
    the kernel solve of A(q) u = b(q, t), so that one package serves every model of N
    links: a model at changed values needs no derivation (a continuation in a
    model parameter, a design optimisation).  Its cost against a model's own
    package, measured: PARAMETRIC_COST."""
    notes = (
        f"Model: {n} links, parametric (the model parameters q are run-time arguments)",
        "Solve: kernel, A(q), b(q, t) generated and A u = b solved in "
        "the kernel by Cholesky (every N: a closed form in symbolic q is not derived)",
        f"Cost against a model's own package (constants compiled in): "
        f"{PARAMETRIC_COST.get(n, 'not measured')}",
    )
    return dict(_files(n, None, _kernel_functions(n, None), notes, "kernel", None))


def _files(n, spec, fns, notes, solve, content_hash):
    """The package's files (sorted (name, text) pairs); ``spec`` None: parametric."""
    digest = source_hash("core")
    head = dict(command=COMMAND, hashed="every derive/core source", notes=notes)
    sens_notes = (
        *notes[:1],
        "Solve: kernel (implicit differentiation of A u = b), for every model",
    )
    files = {
        "model.py": render_module(
            f"Right-hand side of the {n}-link swimmer (Eq. 4, Eq. 25 for N links).",
            SOURCE,
            fns[:1],
            digest,
            **head,
        ),
        "variational.py": render_module(
            f"Variational equations of the {n}-link swimmer "
            "(monodromy and sensitivities to beta, gamma, omega).",
            SOURCE,
            fns[1:],
            digest,
            **head,
        ),
        "sensitivities.py": render_module(
            f"Sensitivities of the {n}-link swimmer to its model parameters.",
            SOURCE,
            (_sensitivities(n, spec),),
            digest,
            **{**head, "notes": sens_notes},
        ),
    }
    files["flow.py"] = flow.render(
        n,
        comments(
            "derive/core/flow.py",
            digest,
            "none derived (a template)",
            COMMAND,
            "every derive/core source",
            notes[:1],
        ),
        parametric=spec is None,
    )
    files["__init__.py"] = _init(n, spec, solve, digest, content_hash, notes)
    return tuple(sorted(files.items()))


def _init(n, spec, solve, digest, content_hash, notes):
    names = tuple(str(s) for s in state_symbols(n))
    model = None if spec is None else json.dumps(_content(spec), sort_keys=True)
    lines = [
        f"# This file was generated by `{COMMAND}`; do not edit it by hand.",
        f"# Source hash (sha256 of every derive/core source): {digest}",
        *(f"# {line}" for line in notes),
        f'"""Generated numba modules of a {n}-link swimmer: model (rhs), variational '
        "(rhs_monodromy,\nrhs_variational), sensitivities (rhs_model_sensitivities); "
        'derive/core/family.py says\nwhat each returns."""',
        f"N_LINKS = {n}",
        f"STATE_NAMES = {names!r}",
        f"PARAMETER_NAMES = {tuple(str(p) for p in PARAMS)!r}",
        f"MODEL_PARAMETER_NAMES = {model_parameter_names(n)!r}",
        f"PARAMETRIC = {spec is None!r}",
        f"HAS_SYMMETRY = {None if spec is None else spec.has_symmetry!r}",
        f"SOLVE = {solve!r}",
        f"MODEL = {model}",
        f"CONTENT_HASH = {content_hash!r}",
        f"SOURCE_HASH = {digest!r}",
    ]
    return "\n".join(lines) + "\n"
