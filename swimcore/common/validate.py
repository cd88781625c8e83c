"""Argument checks at the boundary of every public function and CLI command, and the
atomic writing of outputs (docs/design.md, 'Validation and outputs').

Every check raises a one-line ``ValueError`` that names the argument and shows the value
as the user wrote it (``nan``, ``-1.0``, never ``np.float64(nan)``); the command line
prints it and exits 2.  Output paths are checked before any computation starts, and
outputs are written to a temporary file or folder beside the target and renamed onto it
when complete, so that an interrupted run leaves the previous output or nothing.

An error is an ``ArgumentError`` (a ``ValueError``) that knows the Python name of its
argument: the API prints it with that name, the command line renders it once, in
``cli.main``, with its own flag for each argument it has (``step_max`` -> ``--step-max``).
"""

import math
import numbers
import os
import re
import sys
import tempfile
from collections.abc import Callable, Collection, Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: the loosest relative integration tolerance accepted anywhere (looser answers are noise)
MAX_RTOL = 1e-3
#: the tightest: below a few ulps the integrator cannot take a step
MIN_RTOL = 1e-14
#: the loosest Newton residual tolerance accepted (angles, so 1e-3 rad is already coarse)
MAX_TOL = 1e-3
#: consecutive step halvings in continuation are bounded by log2 of this ratio
MAX_STEP_RATIO = 1e12
#: the largest basin grid (grid x grid trajectories; 2048^2 is about 4 million)
MAX_GRID = 2048
#: the largest point budget of a continuation
MAX_POINTS = 100_000
#: the largest step budget of one integration (fits the integrator's int64)
MAX_STEPS = 10**9


class ArgumentError(ValueError):
    """A bad value of the argument ``argument`` (its Python name).  The message is that
    name followed by ``text``; ``mentions`` are other arguments that ``text`` names as
    words.  ``render(name)`` spells every argument as ``name(argument)``: the command
    line passes its flags, so the API and the CLI share one validation and one wording."""

    def __init__(self, argument: str, text: str, mentions: Iterable[str] = ()) -> None:
        self.argument, self.text, self.mentions = argument, text, tuple(mentions)
        super().__init__(self.render())

    def __reduce__(self) -> tuple[type, tuple[str, str, tuple[str, ...]]]:  # pickled
        return type(self), (self.argument, self.text, self.mentions)

    def render(self, name: Callable[[str], str] = str) -> str:
        text = self.text
        for m in self.mentions:
            # mypy infers no lambda with a default (m=m binds this iteration's m)
            text = re.sub(rf"\b{re.escape(m)}\b", lambda _, m=m: name(m), text)  # type: ignore[misc]
        return f"{name(self.argument)} {text}"


def invalid(name: str, what: str, value: Any) -> ArgumentError:
    """The error "NAME must be WHAT, got VALUE" (value shown as typed)."""
    return ArgumentError(name, f"must be {what}, got {show(value)}")


def show(value: Any) -> str:
    """``value`` as the user wrote it: plain floats and ints, no numpy reprs."""
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, np.ndarray):
        return "[" + ", ".join(show(v) for v in value.ravel().tolist()) + "]"
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(show(v) for v in value) + ")"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _real(name: str, value: Any, what: str) -> float:
    """float(value) for a real number (not a bool, string or complex), else ValueError."""
    if (
        isinstance(value, (bool, np.bool_, str, bytes))
        or not isinstance(value, (numbers.Real, np.ndarray))
        or (isinstance(value, np.ndarray) and value.shape != ())
    ):
        raise invalid(name, what, value)
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise invalid(name, what, value) from None


def number(name: str, value: Any) -> float:
    """A finite real number."""
    v = _real(name, value, "a finite number")
    if not math.isfinite(v):
        raise invalid(name, "a finite number", value)
    return v


def positive(
    name: str, value: Any, maximum: float | None = None, minimum: float | None = None
) -> float:
    """A finite number > 0 (and within [minimum, maximum] when given)."""
    # the common case, a float, without _real's checks
    v = value if type(value) is float else _real(name, value, _positive_what(maximum, minimum))
    if not (
        math.isfinite(v)
        and v > 0
        and (maximum is None or v <= maximum)
        and (minimum is None or v >= minimum)
    ):
        raise invalid(name, _positive_what(maximum, minimum), value)
    return v


def _positive_what(maximum: float | None, minimum: float | None) -> str:
    """What ``positive`` asks for (formatted only for an error: f-strings cost)."""
    if maximum is None and minimum is None:
        return "a positive finite number"
    if minimum is None:
        return f"a positive finite number <= {maximum:g}"
    return f"a finite number in [{minimum:g}, {maximum:g}]"


#: what ``in_range`` asks of a value, by kind, for the range [lo, hi]
_RANGE_WHAT = {
    "positive": "a positive finite number within [{lo:g}, {hi:g}]",
    "zero or size": "a finite number, 0 or of size within [{lo:g}, {hi:g}]",
    "size": "a finite number of size at most {hi:g}",
}


def in_range(name: str, value: Any, lo: float, hi: float, kind: str = "positive") -> float:
    """A finite number within a range: ``kind`` "positive" lo <= v <= hi, "zero or size"
    v = 0 or lo <= |v| <= hi, "size" |v| <= hi.  The one-line error names the range."""
    what = _RANGE_WHAT[kind].format(lo=lo, hi=hi)
    v = _real(name, value, what)
    size = abs(v)
    ok = math.isfinite(v) and (
        lo <= v <= hi
        if kind == "positive"
        else (v == 0 or lo <= size <= hi)
        if kind == "zero or size"
        else size <= hi
    )
    if not ok:
        raise invalid(name, what, value)
    return v


def nonnegative(name: str, value: Any) -> float:
    v = _real(name, value, "a non-negative finite number")
    if not (math.isfinite(v) and v >= 0):
        raise invalid(name, "a non-negative finite number", value)
    return v


def integer(name: str, value: Any, minimum: int = 1, maximum: int | None = None) -> int:
    """An integer (an integral float is accepted) in [minimum, maximum]."""

    def what() -> str:  # formatted only for an error: f-strings cost
        return (
            f"an integer >= {minimum}"
            if maximum is None
            else f"an integer in [{minimum}, {maximum}]"
        )

    if type(value) is int:  # the common case, without the ABC checks
        v = value
    elif isinstance(value, (bool, np.bool_)):
        raise invalid(name, what(), value)
    elif isinstance(value, numbers.Integral):
        v = int(value)
    else:
        f = _real(name, value, what())
        if not (math.isfinite(f) and f.is_integer()):
            raise invalid(name, what(), value)
        v = int(f)
    if v < minimum or (maximum is not None and v > maximum):
        raise invalid(name, what(), value)
    return v


def grid_shape(name: str, value: Any, minimum: int = 2, maximum: int = MAX_GRID) -> tuple[int, ...]:
    """A grid over two axes: N (N x N) or (N, M), one list of one value being N; each an
    integer in [minimum, maximum].  The one convention of every --grid of two axes."""
    what = f"one integer N (N x N) or two, N M, each in [{minimum}, {maximum}]"
    if isinstance(value, (str, bytes, dict)):
        raise invalid(name, what, value)
    if isinstance(value, (numbers.Real, np.ndarray)) and np.asarray(value).ndim == 0:
        items = [value, value]
    else:
        try:
            items = list(value)
        except TypeError:
            raise invalid(name, what, value) from None
        if len(items) == 1:
            items = items * 2
    if len(items) != 2:
        raise invalid(name, what, value)
    try:
        return tuple(integer(name, v, minimum, maximum) for v in items)
    except ArgumentError:
        raise invalid(name, what, value) from None


def choice(name: str, value: Any, options: Collection[str]) -> str:
    if not isinstance(value, str) or value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise invalid(name, f"one of {listed}", value)
    return value


def point(name: str, value: Any, n: int = 2) -> NDArray[np.float64]:
    """A vector of n finite numbers (tuple, list or array)."""
    if isinstance(value, (str, bytes)):
        raise invalid(name, f"{n} finite numbers", value)
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise invalid(name, f"{n} finite numbers", value) from None
    if arr.shape != (n,) or not all(map(math.isfinite, arr.tolist())):
        raise invalid(name, f"{n} finite numbers", value)
    return arr


def interval(name: str, value: Any) -> tuple[float, float]:
    """(lo, hi): two finite numbers, lo < hi."""
    what = "two finite numbers lo < hi"
    if isinstance(value, (str, bytes)):
        raise invalid(name, what, value)
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise invalid(name, what, value) from None
    try:
        lo, hi = (_real(name, v, what) for v in (lo, hi))
    except ArgumentError:
        raise invalid(name, what, value) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise invalid(name, what, value)
    return lo, hi


def param_value(name: str, vary: str, value: Any) -> float:
    """``value`` as a value of parameter ``vary`` (finite; omega > 0)."""
    v = number(name, value)
    if vary == "omega" and v <= 0:
        raise invalid(name, "a positive omega", value)
    return v


def range_end(name: str, vary: str, value: Any, start: float) -> float:
    """``value`` as the end of a range of ``vary`` that starts at ``start``: a value of
    ``vary`` (param_value) other than the start (else the range is empty)."""
    v = param_value(name, vary, value)
    if v == start:
        raise ArgumentError(
            name, f"must differ from the start {vary} = {show(start)} (the range is empty)"
        )
    return v


def flag(name: str, value: Any) -> bool:
    """True or False (a truthy string or number is not a yes)."""
    if not isinstance(value, (bool, np.bool_)):
        raise invalid(name, "True or False", value)
    return bool(value)


def special_point(
    name: str, value: Any, kind: str | None = None, width: int = 2
) -> tuple[NDArray[np.float64], tuple[float, ...]]:
    """A special point found by continuation: a dict with its shooting "nodes" (or its
    "z0", one node) and "mesh" (the node times as fractions 0 = f0 < ... < fK = 1 of the
    period); with ``kind``, of that "type" and at a finite "value" of the parameter.
    Returns (nodes as a (K, width) array, mesh fractions); ``width``: the states' N."""
    what = (
        "a special point: a dict with 'nodes' (or 'z0') and 'mesh'"
        if kind is None
        else f"a {kind} of the branch: a dict with 'type', 'value', 'nodes' (or 'z0'), 'mesh'"
    )
    if (
        not isinstance(value, dict)
        or not ("nodes" in value or "z0" in value)
        or (kind is not None and value.get("type") != kind)
    ):
        raise invalid(name, what, value)
    if kind is not None:
        number(f"{name}['value']", value.get("value"))
    raw = value["nodes"] if "nodes" in value else value["z0"]
    per_node = f"finite numbers, {'two' if width == 2 else width} per node"
    try:
        size = np.size(np.array(raw, dtype=float))
    except (TypeError, ValueError, OverflowError):
        raise invalid(f"{name}['nodes']", per_node, raw) from None
    if size < width or size % width:
        raise invalid(f"{name}['nodes']", per_node, raw)
    nodes = point(f"{name}['nodes']", np.ravel(np.array(raw, dtype=float)), size).reshape(-1, width)
    mesh = point(f"{name}['mesh']", value.get("mesh", (0.0, 1.0)), nodes.shape[0] + 1)
    if not (mesh[0] == 0.0 and mesh[-1] == 1.0 and np.all(np.diff(mesh) > 0)):
        raise invalid(
            f"{name}['mesh']", "increasing fractions of the period from 0 to 1", value.get("mesh")
        )
    return nodes, tuple(float(f) for f in mesh)


def transition_window(
    name: str, vary: str, near: Any, window: Any, floor_fraction: float
) -> tuple[float, float, float, float]:
    """(near, lo, hi, step_min): the search range near (1 -+ window) of a transition in
    ``vary`` (omega from 1e-3), continued in steps of a tenth of it down to step_min, 1e-6
    or ``floor_fraction`` of the range where that is narrower (a transition at a tiny
    gamma, gamma_c ~ 1e-5 near gamma -> 0): near is nonzero (the window is a fraction of
    it), the floor a normal double, and the step in [step_min, MAX_STEP_RATIO step_min]."""
    near = param_value(name, vary, near)
    window = positive("window", window, 0.99)
    if near == 0:
        raise ArgumentError(name, "must be nonzero (the window is a fraction of it)")
    step_min = min(1e-6, floor_fraction * 2 * abs(near) * window)
    if not step_min >= sys.float_info.min:
        # the floor would be a subnormal number (or 0): below double precision's normal
        # range, where the steps and the range itself lose their digits
        floor = sys.float_info.min / floor_fraction
        raise ArgumentError(
            name,
            f"must be at least {floor / (2 * window):.2g} in magnitude "
            f"with window = {show(window)} (a search range {name} "
            f"(1 -+ window) narrower than {floor:.2g} is below double "
            f"precision), got {show(near)}",
            (name, "window"),
        )
    lo, hi = sorted((near * (1 - window), near * (1 + window)))
    lo = max(lo, 1e-3) if vary == "omega" else lo
    if not step_min <= (hi - lo) / 10 <= MAX_STEP_RATIO * step_min:
        raise ArgumentError(
            name,
            f"must give a search range {vary} = {name} (1 -+ window) "
            f"{10 * step_min:g} to {10 * MAX_STEP_RATIO * step_min:g} "
            f"wide{' (omega >= 1e-3)' if vary == 'omega' else ''}, "
            f"got {show(near)} with window = {show(window)}",
            (name, "window"),
        )
    return near, lo, hi, step_min


def callback(name: str, value: Any) -> Callable[..., Any] | None:
    """None or a callable (a progress report)."""
    if value is not None and not callable(value):
        raise invalid(name, "None or a function", value)
    return value


def tolerances(rtol: Any, atol: Any, tol: Any = None) -> tuple[float, ...]:
    """Integration tolerances rtol in [MIN_RTOL, MAX_RTOL], atol in (0, 1]; Newton tol."""
    out: tuple[float, ...] = (
        positive("rtol", rtol, MAX_RTOL, MIN_RTOL),
        positive("atol", atol, 1.0),
    )
    if tol is not None:
        out += (positive("tol", tol, MAX_TOL),)
    return out


def steps(step: Any, step_min: Any, step_max: Any) -> tuple[float, float, float]:
    """Continuation step bounds: positive, finite, step_min <= step_max, and a ratio of at
    most MAX_STEP_RATIO between the largest and step_min (so the halvings are bounded).
    A bound that does not fit step_min is the larger step's error: step_min is the fixed
    floor (the command line has no option for it)."""
    step, step_min, step_max = (
        positive("step", step),
        positive("step_min", step_min),
        positive("step_max", step_max),
    )
    if step_min > step_max:
        raise ArgumentError(
            "step_max",
            f"must be >= step_min = {show(step_min)}, got {show(step_max)}",
            ("step_min",),
        )
    name, big = ("step", step) if step > step_max else ("step_max", step_max)
    if big / step_min > MAX_STEP_RATIO:
        raise ArgumentError(
            name,
            f"must be at most {MAX_STEP_RATIO:g} times step_min = "
            f"{show(step_min)}, got {show(big)}",
            ("step_min",),
        )
    return step, step_min, step_max


def step_bounds(
    step: Any, step_min: Any, step_max: Any, span: float, parts: float
) -> tuple[float, float, float]:
    """``steps`` for a continuation over a range ``span`` wide; step_max None gives the
    default span / parts, at least 0.05 and within MAX_STEP_RATIO of step_min (a huge
    range must not make the default invalid)."""
    if step_max is None:
        step_max = min(max(0.05, span / parts), MAX_STEP_RATIO * positive("step_min", step_min))
    return steps(step, step_min, step_max)


def max_points(value: Any, name: str = "max_points") -> int:
    return integer(name, value, 2, MAX_POINTS)


def domain_problem(vary: str, value: Any, start: float | None = None) -> str | None:
    """Why a root ``value`` of a transition condition in ``vary`` is not a transition, or
    None.  Outside the domain (not finite; omega <= 0), or, from a start ``start``, at
    omega <= 1e-6 start: Newton running to the edge omega = 0, where the harmonic
    conditions have a root at gamma = 0 that is no bifurcation (Eq. 20; Eq. 13-15)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return f"the root {show(value)} is not a number"
    if not math.isfinite(v):
        return f"the root {vary} = {show(v)} is not finite"
    if vary == "omega" and not v > (0.0 if start is None else 1e-6 * abs(float(start))):
        return (
            f"the root omega = {v:.3g} is the edge omega = 0 of the domain omega > 0, "
            f"not a bifurcation"
        )
    return None


def branch_side(theta_mean: float) -> str:
    """'forward' where the mean angle is nearer 0 than pi (modulo 2 pi), else 'backward'."""
    return "forward" if abs(math.remainder(theta_mean, 2 * math.pi)) < math.pi / 2 else "backward"


def branch_found(orbit: Any) -> Any:  # a dynamics.orbits.Orbit (a layer above this one)
    """``orbit`` when its label matches what was found, else a failed copy saying what was.

    Symmetric shooting finds the orbit of its centre by construction (its means are
    exactly (c, 0)); full-period shooting ("periodic") finds whatever orbit its guess
    leads to, so its label is checked against the computed theta mean: an orbit whose
    mean lies on the other side (nearer the other centre) does not answer the call.
    """
    if not orbit.converged or orbit.method != "periodic":
        return orbit
    side = branch_side(orbit.theta_mean)
    if side == orbit.branch:
        return orbit
    import dataclasses

    return dataclasses.replace(
        orbit,
        converged=False,
        stable=None,
        stability=None,
        message=f"found an orbit on the {side} side (theta mean {orbit.theta_mean:.6g}), "
        f"not a {orbit.branch} orbit",
    )


def boolean(name: str, value: Any) -> bool:
    """True or False (numpy's bools too); not 0/1, strings or None."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {show(value)}")
    return bool(value)


# ---------------------------------------------------------------------------- outputs


def _writable_folder(name: str, folder: Path, path: Any) -> None:
    if not folder.exists():
        raise ValueError(f"{name} {path}: the folder {folder} does not exist")
    if not folder.is_dir():
        raise ValueError(f"{name} {path}: {folder} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".swimmer-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(
            f"{name} {path}: the folder {folder} is not writable ({exc.strerror or exc})"
        ) from None


def output_file(name: str, path: Any, suffixes: Collection[str] | None = None) -> Path:
    """A file path that can be written: not a folder, its folder exists and is writable,
    its suffix one of ``suffixes`` when given.  Checked before any computation starts."""
    if not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise ValueError(f"{name} must be a file name, got {show(path)}")
    p = Path(path)
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise ValueError(f"{name} must end in {', '.join(suffixes)}, got {path}")
    if p.is_dir():
        raise ValueError(f"{name} {path} is a folder; give a file name")
    _writable_folder(name, p.parent if str(p.parent) else Path("."), path)
    return p


def output_folder(name: str, path: Any) -> Path:
    """A folder that can be (re)written atomically: not a file; its nearest existing
    ancestor is a writable folder (missing parents are created, as by mkdir -p; the new
    output is built beside the target and renamed onto it)."""
    if not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise ValueError(f"{name} must be a folder name, got {show(path)}")
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{name} {path} is a file, not a folder")
    ancestor = p.absolute().parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    _writable_folder(name, ancestor, path)
    return p
