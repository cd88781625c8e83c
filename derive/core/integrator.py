"""The stage combinations of DOP853 written out with their coefficients as literals.

A generic loop over the Butcher tableau costs about half as much again as the model's
right-hand side; the unrolled form (zero coefficients dropped, one pass over the
components per stage) keeps swimcore's integrator overhead small.  The target
(generated/dop853.py) is emitted by ``python -m derive`` like the model code.
"""

import textwrap

from . import dop853_tableau as tab

N_STAGES = tab.N_STAGES


def _sum(terms):
    return " + ".join(f"{c!r} * K[{j}, i]" for j, c in terms) or "0.0"


def _terms(coefficients):
    return [(j, float(c)) for j, c in enumerate(coefficients) if c != 0.0]


def _stages():
    lines = [
        '@numba.njit(cache=True, error_model="numpy")',
        "def stage(s, y, h, K, out, n):",
        '    """out = y + h sum_j A[s, j] K[j]: the input of stage s (1 <= s < N_STAGES)."""',
    ]
    for s in range(1, N_STAGES):
        lines += [
            f"    {'if' if s == 1 else 'elif'} s == {s}:",
            "        for i in range(n):",
            f"            out[i] = y[i] + h * ({_sum(_terms(tab.A[s, :s]))})",
        ]
    return "\n".join(lines)


def _solution():
    return "\n".join(
        [
            '@numba.njit(cache=True, error_model="numpy")',
            "def solution(y, h, K, out, n):",
            '    """out = y + h sum_j B[j] K[j]: the 8th-order solution."""',
            "    for i in range(n):",
            f"        out[i] = y[i] + h * ({_sum(_terms(tab.B))})",
        ]
    )


def _error_norm():
    rows = [
        (j, float(tab.E5[j]), float(tab.E3[j]))
        for j in range(N_STAGES + 1)
        if tab.E5[j] != 0.0 or tab.E3[j] != 0.0
    ]
    e5 = " + ".join(f"{c5!r} * K[{j}, i]" for j, c5, _ in rows if c5 != 0.0)
    e3 = " + ".join(f"{c3!r} * K[{j}, i]" for j, _, c3 in rows if c3 != 0.0)
    return "\n".join(
        [
            '@numba.njit(cache=True, error_model="numpy")',
            "def error_norm(K, h, y, y_new, rtol, atol, n):",
            '    """DOP853\'s error norm from the 5th- and 3rd-order estimators (Hairer; as scipy)."""',
            "    e5 = 0.0",
            "    e3 = 0.0",
            "    for i in range(n):",
            "        inv = 1.0 / (atol + rtol * max(abs(y[i]), abs(y_new[i])))",
            f"        a5 = ({e5}) * inv",
            f"        a3 = ({e3}) * inv",
            "        e5 += a5 * a5",
            "        e3 += a3 * a3",
            "    if e5 == 0.0 and e3 == 0.0:",
            "        return 0.0",
            "    return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)",
        ]
    )


def render(header):
    """The module text; ``header`` is the common generated-file header."""
    nodes = textwrap.fill(
        ", ".join(repr(float(c)) for c in tab.C),
        88,
        initial_indent="    ",
        subsequent_indent="    ",
    )
    parts = [
        header + f"N_STAGES = {N_STAGES}",
        "#: the nodes c_s of the stages",
        f"C = (\n{nodes},\n)",
        "",
        "",
        "",
    ]
    funcs = [_stages(), _solution(), _error_norm()]
    return "\n".join(parts) + "\n\n\n".join(funcs) + "\n"
