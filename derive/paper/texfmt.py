"""LaTeX for docs/derivation.md: the paper's notation, compact trig, and math that GitHub
renders as written: every display in a ```` ```math ```` fence (``math_block``), one
``aligned`` or matrix row per line, no display line longer than ``MAX_LINE`` characters;
prose reflowed so that no inline math spans a line break (``reflow``), and every inline
formula that holds a character Markdown acts on written ``$`...`$`` (``github_math``), so
that emphasis, escapes and lists never reach it.  ``render_problems`` lists what breaks these
rules."""

import re

import sympy as sp

from ..core.compare import max_relative_difference
from ..core.symbols import phi_dot, theta_dot
from .symbols import theta_ddot, vartheta, vartheta_ddot, vartheta_dot

MAX_LINE = 120  # the longest display line (GitHub scrolls, and a reader loses the row)
ROW = 104  # target length of one row of an aligned display, its lhs included
WIDTH = 100  # prose is reflowed to lines of about this length

NAMES = {
    vartheta: r"\tilde\theta",
    vartheta_dot: r"\dot{\tilde\theta}",
    vartheta_ddot: r"\ddot{\tilde\theta}",
    theta_dot: r"\dot\theta",
    theta_ddot: r"\ddot\theta",
    phi_dot: r"\dot\phi",
    sp.Symbol("phiddot", real=True): r"\ddot\phi",
    sp.Symbol("omega_printed", positive=True): r"\omega",
    sp.Symbol("epsilon", positive=True): r"\varepsilon",
}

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
        args = sp.Mul.make_args(expr)
        den = [a for a in args if a.is_Pow and a.exp.is_negative]
        nums = [a for a in args if a not in den and not a.is_Number]
        if den and len(nums) == 1 and nums[0].is_Add:
            coeff = sp.Mul(*[a for a in args if a.is_Number])
            D = sp.Mul(*[a.base**-a.exp for a in den])
            q = "" if coeff.q == 1 else f"{coeff.q} "
            d = tex(D, names) if not (q and D.is_Add) else r"\left(" + tex(D, names) + r"\right)"
            pre = f"{'-' if coeff < 0 else ''}\\frac{{{abs(coeff.p)}}}{{{q}{d}}}"
            inner = _rows(nums[0], names, max(width - len(pre) - 6, 30))
            inner[0] = pre + r"\Big[" + inner[0]
            inner[-1] += r"\Big]"
            return inner
        factors = sorted(sp.Mul.make_args(expr), key=lambda f: len(tex(f, names)))
        big, rest = factors[-1], sp.Mul(*factors[:-1])
        if big.is_Add:
            pre = tex(rest, names)
            inner = _rows(big, names, max(width - len(pre) - 6, 30))
            inner[0] = pre + r"\Big(" + inner[0]
            inner[-1] += r"\Big)"
            return inner
    return [s]


def _split(lhs, rhs, names):
    """The rows of ``rhs``: a sympy expression (split to fit, unless one row fits within
    ``MAX_LINE``), a LaTeX string (one row) or a list of LaTeX rows."""
    if isinstance(rhs, str):
        return [rhs]
    if isinstance(rhs, list):
        return rhs
    whole = tex(rhs, names)
    if len(lhs) + len(whole) + 12 <= MAX_LINE:
        return [whole]
    return _rows(rhs, names, ROW - len(lhs))


def _lines(lhs, rhs, names, rel):
    """The aligned lines ``lhs &rel row`` and ``&\\quad row`` of one equation."""
    rows = _split(lhs, rhs, names)
    return [f"{lhs} &{rel} {rows[0]}"] + [f"&\\quad {r}" for r in rows[1:]]


def math_block(body):
    """A display: ``body`` (LaTeX, one row per line) in a ```` ```math ```` fence."""
    return f"\n```math\n{body}\n```\n"


def display(lhs, rhs, tag=None, names=None, rel="="):
    """A display equation ``lhs = rhs`` (rhs a sympy expression or a LaTeX string)."""
    rows = _split(lhs, rhs, names)
    tagged = f" \\tag{{{tag}}}" if tag else ""
    if len(rows) == 1:
        body = f"{lhs} {rel} {rows[0]}{tagged}"
    else:
        lines = _lines(lhs, rhs, names, rel)
        body = "\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}" + tagged
    return math_block(body)


def system(pairs, tag=None, names=None):
    """Several equations ``lhs = rhs`` aligned under one tag."""
    lines = []
    for lhs, rhs, *rel in pairs:
        lines += _lines(lhs, rhs, names, rel[0] if rel else "=")
    tagged = f" \\tag{{{tag}}}" if tag else ""
    return math_block("\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}" + tagged)


def matrix(lhs, M, tag=None, names=None, factor=None):
    """A small matrix written out (its entries must be short)."""
    rows = [" & ".join(tex(M[i, j], names) for j in range(M.shape[1])) for i in range(M.shape[0])]
    pre = (
        "" if factor is None else (factor if isinstance(factor, str) else tex(factor, names)) + " "
    )
    tagged = f" \\tag{{{tag}}}" if tag else ""
    return math_block(
        f"{lhs} = {pre}\\begin{{pmatrix}}\n" + " \\\\\n".join(rows) + f"\n\\end{{pmatrix}}{tagged}"
    )


def same(compact, derived, what, ranges=None):
    """Raise unless ``compact`` (what the document shows) equals ``derived``."""
    d = max_relative_difference(compact, derived, ranges=ranges)
    if not d < 1e-20:
        raise RuntimeError(
            f"docs/derivation.md: the form shown for {what} differs from the "
            f"derivation (relative difference {d:.3g})"
        )
    return compact


MATH_FENCE = "```math"


def display_lines(text):
    """The lines of ``text`` inside its ```` ```math ```` displays."""
    out, inside = [], False
    for line in text.splitlines():
        s = line.strip()
        if not inside and s == MATH_FENCE:
            inside = True
        elif inside and s == "```":
            inside = False
        elif inside:
            out.append(line)
    return out


#: what Markdown acts on inside a plain $...$: emphasis and strikethrough marks, table pipes,
#: HTML and entities, link brackets, code spans, and a backslash before anything but a letter
#: (CommonMark's escapes: \\, \, \; \{ ...)
RISKY = re.compile(r"[_*|<>&~\[\]`]|\\[^A-Za-z]")


def inline_math(line):
    """The inline formulas of one Markdown line outside code spans: a list of
    ``(start, end, source, coded)``, ``line[start:end]`` the whole span with its dollars and
    ``coded`` true for the ``$`...`$`` form."""
    spans, i, n = [], 0, len(line)
    while i < n:
        ch = line[i]
        if ch == "`":  # a code span: skip to the closing run of as many backticks
            run = len(line[i:]) - len(line[i:].lstrip("`"))
            j = line.find("`" * run, i + run)
            i = n if j < 0 else j + run
        elif ch == "\\":
            i += 2
        elif ch == "$" and line.startswith("$`", i):
            j = line.find("`$", i + 2)
            if j < 0:
                raise ValueError(f"an unclosed $`...`$ in: {line[:80]}")
            spans.append((i, j + 2, line[i + 2 : j], True))
            i = j + 2
        elif ch == "$":
            j = i + 1
            while j < n and (line[j] != "$" or line[j - 1] == "\\"):
                j += 1
            if j == n:
                raise ValueError(f"inline math across a line break in: {line[:80]}")
            spans.append((i, j + 1, line[i + 1 : j], False))
            i = j + 1
        else:
            i += 1
    return spans


def _prose_lines(text):
    """(line number, line) of ``text`` outside code and math fences."""
    fenced = False
    for n, line in enumerate(text.split("\n"), 1):
        if line.strip().startswith("```"):
            fenced = not fenced
        elif not fenced:
            yield n, line


def github_math(text):
    """``text`` with every plain inline formula that Markdown would act on (``RISKY``)
    written ``$`...`$``: GitHub renders its code span's text as the formula, verbatim."""
    lines = text.split("\n")
    for n, line in _prose_lines(text):
        out, last = [], 0
        for i, j, src, coded in inline_math(line):
            if line.lstrip().startswith("|") and "|" in src:
                raise ValueError(f"a | inside a formula splits a table row: {line[:80]}")
            if not coded and RISKY.search(src):
                out += [line[last:i], f"$`{src}`$"]
                last = j
        lines[n - 1] = "".join(out) + line[last:]
    return "\n".join(lines)


_LIST_ITEM = re.compile(r"^(\s*)(- |\d+\. |> )")


def _wrap(words, width, first, rest):
    """Lines of at most about ``width`` characters from ``words`` (math spans kept whole)."""
    lines, cur = [], first
    for w in words:
        if cur.strip() and len(cur) + 1 + len(w) > width:
            lines.append(cur.rstrip())
            cur = rest + w
        else:
            cur = (cur + " " + w) if cur.strip() and not cur.endswith(" ") else cur + w
    lines.append(cur.rstrip())
    return lines


def _math_words(text):
    """``text`` split at spaces outside inline math ($...$)."""
    words, cur, inside = [], "", False
    for ch in text:
        if ch == "$":
            inside = not inside
        if ch == " " and not inside:
            if cur:
                words.append(cur)
            cur = ""
        else:
            cur += ch
    if inside:
        raise RuntimeError(f"docs/derivation.md: unclosed inline math in: {text[:80]}")
    if cur:
        words.append(cur)
    return words


def _reflow_block(lines, width):
    """One prose block (no blank line inside) reflowed; list items and quotes keep their
    markers and hang their continuation lines."""
    items = []  # (marker prefix, hanging indent, text)
    for line in lines:
        m = _LIST_ITEM.match(line)
        if m:
            indent, marker = m.group(1), m.group(2)
            hang = indent + ("> " if marker == "> " else " " * len(marker))
            if marker == "> " and items and items[-1][0].endswith("> "):
                items[-1][2].append(line[m.end() :].strip())
                continue
            items.append([indent + marker, hang, [line[m.end() :].strip()]])
        elif items:
            items[-1][2].append(line.strip())
        else:
            items.append(["", "", [line.strip()]])
    out = []
    for first, hang, texts in items:
        out += _wrap(_math_words(" ".join(texts)), width, first, hang)
    return out


def reflow(text, width=WIDTH):
    """Markdown ``text`` with its prose blocks rewrapped at spaces outside inline math;
    displays, code fences, tables, headings and HTML are left as they are."""
    out, block, fenced = [], [], False

    def flush():
        if block:
            out.extend(_reflow_block(block, width))
            block.clear()

    for line in text.split("\n"):
        s = line.strip()
        if s.startswith("```"):
            flush()
            fenced = not fenced
            out.append(line)
        elif fenced or not s or s.startswith(("|", "#", "<")):
            flush()
            out.append(line)
        else:
            block.append(line)
    flush()
    return "\n".join(out)


def render_problems(text):
    """What keeps GitHub from rendering the math of ``text`` as written: a list of
    ``(line number, rule, line)``.  The rules: no ``$$`` (a display goes in a ```` ```math ````
    fence, one matrix or ``aligned`` row per line, ``\\\\`` only at a line's end, no line
    over ``MAX_LINE`` characters); no plain inline ``$...$`` that Markdown would act on
    (``RISKY``: write it ``$`...`$``); no inline math across a line break; no letter or digit
    directly before an opening ``$`` (or after a closing one); no math inside
    ``<details>``."""
    problems, details = [], False
    math_lines = set()
    inside = False
    for n, line in enumerate(text.split("\n"), 1):
        s = line.strip()
        if not inside and s == MATH_FENCE:
            inside = True
        elif inside and s == "```":
            inside = False
        elif inside:
            math_lines.add(n)
            if len(line) > MAX_LINE:
                problems.append((n, f"display line over {MAX_LINE} characters", line))
            if "\\\\" in s.rstrip("\\").rstrip() or s.count("\\\\") > 1:
                problems.append((n, "more than one row on a display line", line))
    for n, line in _prose_lines(text):
        if n in math_lines:
            continue
        s = line.strip()
        if "<details>" in s:
            details = True
        if "</details>" in s:
            details = False
        if details and "$" in s:
            problems.append((n, "math inside <details>", line))
        if "$$" in s:
            problems.append((n, "a $$ display (write it in a ```math fence)", line))
            continue
        try:
            spans = inline_math(line)
        except ValueError:
            problems.append((n, "inline math across a line break", line))
            continue
        for i, j, src, coded in spans:
            if not coded and RISKY.search(src):
                problems.append((n, "risky inline math (write it $`...`$)", line))
            if i > 0 and line[i - 1].isalnum():
                problems.append((n, "letter or digit before an opening $", line))
            if j < len(line) and line[j].isalnum():
                problems.append((n, "letter or digit after a closing $", line))
    return problems
