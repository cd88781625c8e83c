"""Emission of self-contained numba modules (the shape of SymForce's generated code).

Each generated file has a header (generated, by which command, from which derive/
module, not to be edited), the sha256 of the derive/ sources it came from, an
operation count, then per function the common subexpressions and the outputs.  The
target-language details live in ``NumbaPrinter`` (PyDy's codegen keeps them in a
printer class too).  Output is deterministic: cse names are x0, x1, ... in the order
sympy's cse produces them for a fixed input, and nothing depends on hash order.
"""

from dataclasses import dataclass

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter


class NumbaPrinter(PythonCodePrinter):
    """Prints scalar expressions as plain Python on the ``math`` module (numba compiles it)."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})

    def _print_Rational(self, expr):
        return f"({expr.p}.0/{expr.q}.0)"

    def _print_Integer(self, expr):
        # a float literal, however large: numba cannot type an integer literal beyond 64
        # bits (the closed form of a model with lengths such as 1.2 has coefficients of
        # 10^48), and the parser rounds the literal to the nearest float
        return f"{int(expr)}.0"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if exp == sp.S.Half:
            return f"math.sqrt({self._print(base)})"
        if exp.is_Integer and 1 <= abs(int(exp)) <= 4:
            # small integer powers as products: x**(-2.0) would be a call of libm's pow
            b = self.parenthesize(base, sp.printing.precedence.PRECEDENCE["Pow"])
            n = int(exp)
            if n == -1:
                return f"1.0/{b}"
            product = "*".join([b] * abs(n))
            return f"({product})" if n > 0 else f"(1.0/({product}))"
        return super()._print_Pow(expr, rational)


@dataclass(frozen=True)
class Function:
    """One generated function: name(args) -> tuple(outputs).  ``inline``: inlined into
    its compiled callers by numba itself (a right-hand side called once per integration
    stage): a call of another compiled function is an exception path for numba, and on
    such paths it keeps the caller's array arguments reference-counted, two atomic
    operations per array and call.  ``first``: indices of outputs computed first and on
    their own, by the same code as a function of those outputs alone, so that the two
    agree to the last bit (integrations at different levels take the same steps).
    ``steps`` and ``returns``: an algorithm written out after the outputs (a linear solve
    on them, derive/core/linsolve.py): assignments (symbol, expression) in order, whose
    expressions use the outputs as ``output_symbol(i)`` and the earlier steps; the function
    then returns ``returns`` instead of its outputs.  ``optimizations``: sympy cse's
    ("basic" factors terms first, which saves a few operations but costs time growing fast
    with the expressions' size: the kernel solve's many derivatives of A take None)."""

    name: str
    args: tuple
    outputs: tuple
    doc: str
    inline: bool = False
    first: tuple = ()
    steps: tuple = ()
    returns: tuple = ()
    optimizations: str | None = "basic"


def output_symbol(i):
    """The name output i of a function gets in its code (_o0, _o1, ...), for its steps."""
    return sp.Symbol(f"_o{i}", real=True)


def _function_source(fn, printer):
    rest = [i for i in range(len(fn.outputs)) if i not in fn.first]
    replacements, reduced = [], [None] * len(fn.outputs)
    for group in (fn.first, rest):
        if not group:
            continue
        exprs = [fn.outputs[i] for i in group]
        for sym, value in replacements:  # the first group's sines and cosines, reused
            if value.func in (sp.sin, sp.cos):
                exprs = [e.subs(value, sym) for e in exprs]
        reps, red = sp.cse(
            exprs,
            symbols=sp.numbered_symbols("x", start=len(replacements)),
            optimizations=fn.optimizations,
            order="canonical",
        )
        replacements += reps
        for i, e in zip(group, red):
            reduced[i] = e
    ops = sum(sp.count_ops(v) for _, v in replacements) + sum(sp.count_ops(e) for e in reduced)
    arg_names = ", ".join(str(a) for a in fn.args)
    inline = ', inline="always"' if fn.inline else ""
    lines = [
        f'@numba.njit(cache=True, error_model="numpy"{inline})',
        f"def {fn.name}({arg_names}):",
        f'    """{fn.doc}"""',
    ]
    if replacements:
        lines.append("    # intermediate terms")
        lines += [f"    {s} = {printer.doprint(v)}" for s, v in replacements]
    lines.append("    # outputs")
    outs = [printer.doprint(e) for e in reduced]
    lines += [f"    _o{i} = {o}" for i, o in enumerate(outs)]
    returned = [f"_o{i}" for i in range(len(outs))]
    if fn.steps:
        lines.append("    # steps")
        lines += [f"    {s} = {printer.doprint(v)}" for s, v in fn.steps]
        returned = [printer.doprint(e) for e in fn.returns]
        ops += sum(sp.count_ops(v) for _, v in fn.steps) + sum(map(sp.count_ops, fn.returns))
    lines.append("    return (" + ", ".join(returned) + ("," if len(returned) == 1 else "") + ")")
    return "\n".join(lines), ops


def comments(source_module, digest, ops, command, hashed, notes):
    """The comment lines that open every generated module: by what, from what, the hash."""
    return "\n".join(
        [
            "# " + "-" * 76,
            f"# This file was generated by `{command}`; do not edit it by hand.",
            f"# Generated from: {source_module}",
            f"# Source hash (sha256 of {hashed}): {digest}",
            f"# Operation count: {ops}",
            *(f"# {line}" for line in notes),
            "# " + "-" * 76,
        ]
    )


def header(
    title,
    source_module,
    digest,
    ops,
    command="python -m derive",
    hashed="every derive/ source",
    notes=(),
):
    """The common head of every generated module; ``notes``: further header lines (a model's
    package says which model and which solve)."""
    return (
        "\n".join(
            [
                comments(source_module, digest, ops, command, hashed, notes),
                f'"""{title}"""',
                "import math",
                "",
                "import numba",
                "",
                "",
            ]
        )
        + "\n"
    )


def render_module(title, source_module, functions, digest, **head):
    """The text of one generated module of sympy-derived functions (``head``: header's
    keywords)."""
    printer = NumbaPrinter()
    bodies, total = [], 0
    for fn in functions:
        text, ops = _function_source(fn, printer)
        bodies.append(text)
        total += ops
    return header(title, source_module, digest, total, **head) + "\n\n\n".join(bodies) + "\n"
