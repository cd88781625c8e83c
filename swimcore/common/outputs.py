"""Output folders a command may write (docs/design.md, 'Validation and outputs').

A command that writes a folder replaces it whole (``reproduce`` swaps a new one in) or
clears its own files in it (the atlas's tiles).  It may do so only where the folder is
missing, empty, or an earlier output of the same command: one whose marker file
(reproduce's manifest.json, the atlas checkpoint's atlas.json) says so and that holds
nothing the marker does not account for.  Anything else is refused with a one-line
``ValueError`` before anything is computed, and the user's files are left alone.  The
current folder and the folders above it are never written as outputs (a swap would take
the working directory away).
"""
import os
from pathlib import Path

from . import validate


def output_folder(name, path, command, foreign):
    """``path`` as a Path when ``command`` may write the folder there (else ValueError).

    ``foreign(folder)`` says why an existing folder that is not empty is not an earlier
    output of ``command`` (None when it is one).  The checks of
    ``validate.output_folder`` come first (not a file; a writable ancestor)."""
    p = validate.output_folder(name, path)
    if p.is_symlink():
        raise ValueError(f"{name} {path} is a symbolic link; name the folder itself")
    if not p.exists():
        return p
    if any(p.iterdir()):
        why = foreign(p)
        if why is not None:
            raise ValueError(f"{name} {path} is not empty and is not an earlier output of "
                             f"{command} ({why}); its files are left alone: name a new or "
                             "empty folder")
    real, cwd = p.resolve(), Path.cwd().resolve()
    if real == cwd or real in cwd.parents:
        where = "the current folder" if real == cwd else "a folder that holds the current one"
        raise ValueError(f"{name} {path} is {where}, which an output never replaces; "
                         "name another folder")
    return p


def files(folder):
    """The relative names (a/b.txt) of everything in ``folder`` that is not a folder
    (links to folders included, not followed), sorted."""
    folder = Path(folder)
    out = []
    for root, dirs, names in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out += [(rel / n).as_posix() for n in names]
        out += [(rel / d).as_posix() for d in dirs if os.path.islink(os.path.join(root, d))]
    return sorted(out)


def unlisted(folder, listed):
    """Why ``folder`` holds more than ``listed(name)`` accepts (None when it does not):
    the first few names it does not accept."""
    extra = [f for f in files(folder) if not listed(f)]
    if not extra:
        return None
    more = f" and {len(extra) - 3} more" if len(extra) > 3 else ""
    return f"it holds {', '.join(extra[:3])}{more}"
