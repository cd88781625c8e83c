"""LaTeX for docs/derivation.md: the paper's notation, compact trig, and displays that
GitHub renders (blank lines around ``$$``, ``aligned`` rows, ``\\tag``) with no line
longer than ``MAX_LINE`` characters."""
import re

import sympy as sp

from ..core.compare import max_relative_difference
from ..core.symbols import phi_dot, theta_dot
from .symbols import theta_ddot, vartheta, vartheta_ddot, vartheta_dot

MAX_LINE = 300
ROW = 170          # target length of one row of an aligned display

NAMES = {vartheta: r"\tilde\theta", vartheta_dot: r"\dot{\tilde\theta}",
         vartheta_ddot: r"\ddot{\tilde\theta}", theta_dot: r"\dot\theta",
         theta_ddot: r"\ddot\theta", phi_dot: r"\dot\phi",
         sp.Symbol("phiddot", real=True): r"\ddot\phi",
         sp.Symbol("omega_printed", positive=True): r"\omega",
         sp.Symbol("epsilon", positive=True): r"\varepsilon"}

_TRIG = re.compile(r"\\(sin|cos)(\^\{\d+\})?\{\\left\((.+?) \\right\)\}")
_SINGLE = re.compile(r"\\?[A-Za-z]+|\\tilde\\theta")


def _trig(m):
    fn, power, arg = m.group(1), m.group(2) or "", m.group(3)
    if _SINGLE.fullmatch(arg):
        return f"\\{fn}{power}{arg}" if arg.startswith("\\") else f"\\{fn}{power} {arg}"
    return f"\\{fn}{power}({arg})"


def tex(expr, names=None):
    """sp.latex in the paper's notation, with sin(phi) written \\sin\\phi."""
    s = sp.latex(expr, symbol_names={**NAMES, **(names or {})})
    for _ in range(3):
        s = _TRIG.sub(_trig, s)
    return s


def _rows(expr, names, width):
    """LaTeX rows (each at most about ``width`` characters) whose concatenation is ``expr``."""
    s = tex(expr, names)
    if len(s) <= width:
        return [s]
    if expr.is_Add:
        rows, cur = [], ""
        for i, term in enumerate(sp.Add.make_args(expr)):
            ts = tex(term, names)
            piece = ts if i == 0 or ts.startswith("-") else "+ " + ts
            if len(ts) > width:
                if cur:
                    rows.append(cur)
                sub = _rows(term, names, width)
                if not (i == 0 or sub[0].startswith("-")):
                    sub[0] = "+ " + sub[0]
                rows += sub[:-1]
                cur = sub[-1]
                continue
            if cur and len(cur) + len(piece) + 1 > width:
                rows.append(cur)
                cur = piece
            else:
                cur = f"{cur} {piece}".strip()
        rows.append(cur)
        return rows
    if expr.is_Mul:
        num, den = sp.fraction(expr)
        if den != 1:
            inner = _rows(sp.expand(num) if not num.is_Add else num, names, width)
            if len(inner) > 1:
                inner[0] = r"\frac{1}{" + tex(den, names) + r"}\Big[" + inner[0]
                inner[-1] += r"\Big]"
                return inner
        factors = sorted(sp.Mul.make_args(expr), key=lambda f: len(tex(f, names)))
        big, rest = factors[-1], sp.Mul(*factors[:-1])
        if big.is_Add:
            inner = _rows(big, names, width)
            inner[0] = tex(rest, names) + r"\Big(" + inner[0]
            inner[-1] += r"\Big)"
            return inner
    return [s]


def display(lhs, rhs, tag=None, names=None, rel="="):
    """A display equation ``lhs = rhs`` (rhs a sympy expression or a LaTeX string)."""
    rows = [rhs] if isinstance(rhs, str) else _rows(rhs, names, ROW)
    tagged = f" \\tag{{{tag}}}" if tag else ""
    if len(rows) == 1 and len(lhs) + len(rows[0]) < ROW:
        body = f"{lhs} {rel} {rows[0]}{tagged}"
    else:
        lines = [f"{lhs} &{rel} {rows[0]}"] + [f"&\\quad {r}" for r in rows[1:]]
        body = "\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}" + tagged
    return f"\n$$\n{body}\n$$\n"


def system(pairs, tag=None, names=None):
    """Several equations ``lhs = rhs`` aligned under one tag."""
    lines = []
    for lhs, rhs, *rel in pairs:
        rows = [rhs] if isinstance(rhs, str) else _rows(rhs, names, ROW)
        r = rel[0] if rel else "="
        lines.append(f"{lhs} &{r} {rows[0]}")
        lines += [f"&\\quad {x}" for x in rows[1:]]
    tagged = f" \\tag{{{tag}}}" if tag else ""
    return "\n$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}" + tagged + "\n$$\n"


def matrix(lhs, M, tag=None, names=None, factor=None):
    """A small matrix written out (its entries must be short)."""
    rows = [" & ".join(tex(M[i, j], names) for j in range(M.shape[1])) for i in range(M.shape[0])]
    pre = f"{tex(factor, names)} " if factor is not None else ""
    tagged = f" \\tag{{{tag}}}" if tag else ""
    return (f"\n$$\n{lhs} = {pre}\\begin{{pmatrix}}\n" + " \\\\\n".join(rows)
            + f"\n\\end{{pmatrix}}{tagged}\n$$\n")


def details(summary, body):
    """A collapsed block (GitHub renders math inside when blank lines surround it)."""
    return f"\n<details>\n<summary>{summary}</summary>\n\n{body.strip()}\n\n</details>\n"


def same(compact, derived, what, ranges=None):
    """Raise unless ``compact`` (what the document shows) equals ``derived``."""
    d = max_relative_difference(compact, derived, ranges=ranges)
    if not d < 1e-20:
        raise RuntimeError(f"docs/derivation.md: the form shown for {what} differs from the "
                           f"derivation (relative difference {d:.3g})")
    return compact


def longest_line(text):
    return max((len(line) for line in text.splitlines()), default=0)


def display_lines(text):
    """The lines of ``text`` inside $$ ... $$ displays."""
    out, inside = [], False
    for line in text.splitlines():
        if line.strip() == "$$":
            inside = not inside
            continue
        if inside:
            out.append(line)
    return out
