"""A model of the family: a planar chain of N >= 2 magnetic links, from a TOML
file or keywords, the paper's two-link swimmer by default (DESIGN.md, 'Model family').

Dimensionless as the paper's Section 2: c_t = 1, the head's length l = 1, the first joint's
stiffness k = 1, the magnetisation scale h = 1.  Link 1 is the head.  An omitted key takes
the paper's value, generalised to N links where N is set by another key (equal links,
equal joints, only the head magnetised, along its axis); an empty file is the paper's model.
"""

import hashlib
import json
import math
import os
import stat
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Self

import numpy as np

from ..common import validate

#: the most links a model may have: deriving and emitting a model's package (A(q), b(q, t)
#: and their derivatives, solved in the kernel; derive/core/family.py) grows fast with N
#: (measured on 2 shared cores: 4 s at N = 4, 19 s at N = 6, 45 s at N = 8, then its
#: compilation, 16 s at N = 4), so beyond 8 links a first use would take minutes
MAX_LINKS = 8

#: the range of a model's numbers, as ratios to the head's (its length, the first joint's
#: stiffness, the magnetisation scale h, c_t): lengths, stiffnesses and the drag ratio
#: within it, every magnetisation 0 or its size within it, the angles and the ellipticity
#: at most its upper end in size.  Across it an orbit is found or said not to converge,
#: with no non-finite number in its JSON (tests/test_model_input.py; docs/models.md lists
#: where orbits converge); far beyond it the linear algebra breaks down (a tail of length
#: 1e300 gave LAPACK's "SVD did not converge")
RANGE = (1e-6, 1e6)
#: the largest model file read (a model file is a few lines; /dev/zero is endless)
MAX_FILE_BYTES = 1 << 20

#: the keys of a model file, in the order of the issue's example
KEYS = (
    "name",
    "lengths",
    "stiffness",
    "magnetization",
    "magnetization_angle",
    "drag_ratio",
    "ellipticity",
)
#: the list keys and how many values each has for N links
_LIST_SIZE = {
    "lengths": lambda n: n,
    "stiffness": lambda n: n - 1,
    "magnetization": lambda n: n,
    "magnetization_angle": lambda n: n,
}


def _paper_lists(n: int) -> dict[str, tuple[float, ...]]:
    """The paper's values generalised to N links."""
    return {
        "lengths": (1.0,) * n,
        "stiffness": (1.0,) * (n - 1),
        "magnetization": (1.0,) + (0.0,) * (n - 1),
        "magnetization_angle": (0.0,) * n,
    }


def _is_list(value: Any) -> bool:
    return isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray) and value.ndim == 1)


def _links(keys: Mapping[str, Any]) -> tuple[str | None, int]:
    """N from the first list key given (2, the paper's, when none is)."""
    for key in _LIST_SIZE:
        value = keys.get(key)
        if value is None:
            continue
        if not _is_list(value):
            raise ValueError(f"{key} must be a list of numbers, got {validate.show(value)}")
        n = len(value) + (1 if key == "stiffness" else 0)
        if n < 2:
            raise ValueError(f"{key} must describe N >= 2 links, got {len(value)} values")
        if n > MAX_LINKS:
            raise ValueError(
                f"{key} describes {n} links; models of at most {MAX_LINKS} links "
                f"are supported (deriving one takes about 45 s at N = 8 "
                f"and grows fast with N)"
            )
        return key, n
    return None, 2


def _numbers(
    key: str, value: Any, n: int, first_key: str | None, check: Callable[[str, Any], float]
) -> tuple[float, ...]:
    if not _is_list(value):
        raise ValueError(f"{key} must be a list of numbers, got {validate.show(value)}")
    want = _LIST_SIZE[key](n)
    if len(value) != want:
        raise ValueError(
            f"{key} must have {want} values for the {n} links of {first_key}, got {len(value)}"
        )
    return tuple(check(f"{key}[{i}]", v) + 0.0 for i, v in enumerate(value))


#: how each key's numbers lie in RANGE (validate.in_range)
_RANGE_KIND = {
    "lengths": "positive",
    "stiffness": "positive",
    "drag_ratio": "positive",
    "magnetization": "zero or size",
    "magnetization_angle": "size",
    "ellipticity": "size",
}


def _in_range(name: str, value: Any) -> float:
    """``value`` of the model key ``name`` (``lengths[1]``, ``drag_ratio``) in RANGE."""
    return validate.in_range(name, value, *RANGE, _RANGE_KIND[name.split("[")[0]])


def _unit_first(key: str, values: tuple[float, ...], what: str) -> None:
    if values[0] != 1.0:
        raise ValueError(
            f"{key}[0] must be 1 ({key} are in units of {what}), got {validate.show(values[0])}"
        )


#: magnetisation angles this close modulo pi are one tilt (ModelSpec.symmetry_angle): the
#: rounding of an angle written as a + pi
SAME_TILT = 1e-12


def _read(path: Any) -> bytes:
    """The bytes of the model file ``path``: a regular file of at most MAX_FILE_BYTES (a
    FIFO would block, /dev/zero never end; an int is no path, not a file descriptor)."""
    if isinstance(path, (bool, int)) or not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"a model file must be a path, got {validate.show(path)}")
    try:
        # O_NONBLOCK: opening a FIFO does not wait for a writer; fstat then refuses it
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except FileNotFoundError:
        raise ValueError(f"model file {path}: no such file") from None
    except OSError as exc:
        raise ValueError(f"model file {path}: cannot be read ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise ValueError(f"model file {path}: is a folder, not a file")
        if not stat.S_ISREG(info.st_mode):
            raise ValueError(f"model file {path}: not a regular file (a model file is a TOML file)")
        if info.st_size > MAX_FILE_BYTES:
            raise ValueError(
                f"model file {path}: {info.st_size} bytes, more than a model file's "
                f"{MAX_FILE_BYTES} at most"
            )
        data = os.read(fd, MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ValueError(f"model file {path}: cannot be read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if len(data) > MAX_FILE_BYTES:
        raise ValueError(f"model file {path}: more than a model file's {MAX_FILE_BYTES} bytes")
    return data


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string: quotes, backslashes and the control characters
    TOML forbids bare (U+0000-U+001F but tab, U+007F) escaped, everything else as is
    (json.dumps would write an emoji as a surrogate pair, which TOML refuses)."""
    out = []
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif c == "\t" or (c >= " " and c != "\x7f"):
            out.append(c)
        else:
            out.append(f"\\u{ord(c):04X}")
    return '"' + "".join(out) + '"'


@dataclass(frozen=True, init=False)
class ModelSpec:
    """A chain of N links: ``ModelSpec(lengths=[1, 1, 1])``, ``ModelSpec.from_file(path)``.

    lengths (N values, in units of the head's: lengths[0] = 1), stiffness (N - 1 joint
    stiffnesses in units of the first's: stiffness[0] = 1), magnetization (N values in
    units of h, not all 0), magnetization_angle (N angles of each link's magnetisation to
    its axis, radians), drag_ratio c_n / c_t > 0 (the paper: 2), ellipticity epsilon of
    the field B(t) = (gamma + epsilon beta cos(omega t), beta sin(omega t)).
    """

    name: str
    lengths: tuple[float, ...]
    stiffness: tuple[float, ...]
    magnetization: tuple[float, ...]
    magnetization_angle: tuple[float, ...]
    drag_ratio: float
    ellipticity: float

    def __init__(self, **keys: Any) -> None:
        unknown = [k for k in keys if k not in KEYS]
        if unknown:
            raise ValueError(f"unknown model key {unknown[0]!r} (the keys are {', '.join(KEYS)})")
        first_key, n = _links(keys)
        fields = {"name": keys.get("name", "paper" if not keys else "model")}
        if not isinstance(fields["name"], str) or not fields["name"].strip():
            raise ValueError(
                f"name must be a non-empty string, got {validate.show(fields['name'])}"
            )
        try:
            fields["name"].encode("utf-8")
        except UnicodeEncodeError:
            raise ValueError(
                f"name must be text a file can hold (UTF-8), got {validate.show(fields['name'])}"
            ) from None
        for key, default in _paper_lists(n).items():
            value = keys.get(key)
            fields[key] = (
                default if value is None else _numbers(key, value, n, first_key, _in_range)
            )
        _unit_first("lengths", fields["lengths"], "the head's length")
        _unit_first("stiffness", fields["stiffness"], "the first joint's stiffness")
        if not any(fields["magnetization"]):
            raise ValueError("magnetization must not be all 0: nothing would drive the swimmer")
        fields["drag_ratio"] = _in_range("drag_ratio", keys.get("drag_ratio", 2.0))
        fields["ellipticity"] = _in_range("ellipticity", keys.get("ellipticity", 0.0))
        for key, value in fields.items():
            # + 0.0 turns -0.0 into 0.0: the same model, the same canonical form
            object.__setattr__(
                self, key, value if key == "name" or isinstance(value, tuple) else value + 0.0
            )

    @classmethod
    def from_dict(cls, keys: dict[str, Any]) -> Self:
        """A model from a mapping of the file's keys (a parsed TOML document)."""
        if not isinstance(keys, dict):
            raise ValueError(f"a model must be a table of keys, got {validate.show(keys)}")
        bad = [k for k in keys if not isinstance(k, str)]
        if bad:
            raise ValueError(f"unknown model key {bad[0]!r} (the keys are {', '.join(KEYS)})")
        return cls(**keys)

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Self:
        """A model from a TOML file (named after the file unless it says ``name``); every
        error is one line naming the file."""
        try:
            keys = tomllib.loads(_read(path).decode("utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ValueError(f"model file {path}: not TOML ({exc})") from None
        try:
            return cls.from_dict({"name": Path(path).stem, **keys})
        except ValueError as exc:
            raise ValueError(f"model file {path}: {exc}") from None

    @property
    def n_links(self) -> int:
        return len(self.lengths)

    @property
    def symmetry_angle(self) -> float | None:
        """The angle a in [0, pi) of the half-period symmetry, or None where there is none.

        The internal dynamics are invariant under turning or reflecting the whole chain
        except for the magnetic torques tau_i = M_i |B| sin(arg B - theta_i - alpha_i).
        Without ellipticity B(t + T/2) is B(t) reflected in the x axis, and reflecting the
        chain in the line at angle c (theta_i -> 2 c - theta_i) turns each tau_i into
        -tau_i exactly where 2 (c + alpha_i) = 0 mod 2 pi.  So the symmetry
        S(theta, phi) = (2 theta_c - theta, -phi) exists where every magnetised link's
        alpha_i is one angle alpha modulo pi, with theta_c = -alpha or pi - alpha: a chain
        whose magnetised links all carry the same tilt is the untilted chain turned by it
        (the paper's swimmer with its head magnetised at alpha to its axis is the paper's
        orbit turned by -alpha, V = V0 cos alpha).  A field with ellipticity has none."""
        if self.ellipticity != 0.0:
            return None
        tilts = [a for m, a in zip(self.magnetization, self.magnetization_angle) if m != 0.0]
        if any(abs(math.remainder(a - tilts[0], math.pi)) > SAME_TILT for a in tilts):
            return None
        return tilts[0] % math.pi

    @property
    def has_symmetry(self) -> bool:
        """Whether the half-period symmetry exists (``symmetry_angle``)."""
        return self.symmetry_angle is not None

    def as_dict(self) -> dict[str, Any]:
        """The model written out: every key, lists as lists."""
        return {
            key: list(v) if isinstance(v, tuple) else v
            for key in KEYS
            for v in (getattr(self, key),)
        }

    def replace(self, **changes: Any) -> "ModelSpec":
        """A copy with some keys changed (validated as a new model)."""
        return ModelSpec(**{**self.as_dict(), **changes})

    def content_hash(self) -> str:
        """sha256 of the model's content: every key but the name, numbers as their exact
        float repr, so that the same model written differently (omitted keys, 1 for 1.0,
        another key order, another name) hashes the same."""
        content = {k: v for k, v in self.as_dict().items() if k != "name"}
        text = json.dumps(content, sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode()).hexdigest()

    def to_toml(self) -> str:
        """The model as a TOML file's text (read back by ``from_file``)."""
        lines = [f"name = {toml_string(self.name)}"]
        for key in KEYS[1:]:
            value = getattr(self, key)
            lines.append(
                f"{key} = [{', '.join(map(repr, value))}]"
                if isinstance(value, tuple)
                else f"{key} = {value!r}"
            )
        return "\n".join(lines) + "\n"


PAPER = ModelSpec()
