"""The atlas's checkpoint: one .npz per finished tile beside the output, written atomically,
with the spec they belong to (atlas.json); a folder that is not ours is never touched.
"""

import json
import os
import re
from pathlib import Path

import numpy as np

from ..common import outputs

#: the marker of a checkpoint folder (the grid and settings its tiles belong to)
SPEC = "atlas.json"


#: the files of a checkpoint folder: its marker, tiles, and their parts being written
_OURS = re.compile(r"atlas\.json|g\d+-b\d+-o\d+\.npz|\.(atlas\.json|g\d+-b\d+-o\d+)\.\d+\.part")


def _spec_key(folder):
    """The fingerprint key in ``folder``'s atlas.json; ValueError naming the file when it
    cannot be read or is not a checkpoint's."""
    path = Path(folder) / SPEC
    try:
        spec = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ValueError(
            f"{path} cannot be read ({' '.join(str(exc).split())}): not a checkpoint of the atlas"
        ) from None
    if not isinstance(spec, dict) or not isinstance(spec.get("fingerprint"), str):
        raise ValueError(f"{path} holds no fingerprint: not a checkpoint of the atlas")
    return spec["fingerprint"]


def _foreign(folder):
    """Why ``folder`` is not an atlas checkpoint (None when it is): an atlas.json that
    says so, and nothing but tiles beside it (outputs.py)."""
    if not (folder / SPEC).exists():
        return f"no {SPEC}"
    try:
        _spec_key(folder)
    except ValueError as exc:
        return str(exc)
    return outputs.unlisted(folder, _OURS.fullmatch)


def _clear(folder):
    """Remove a checkpoint's files from ``folder`` (and nothing else)."""
    for f in Path(folder).iterdir():
        if _OURS.fullmatch(f.name):
            f.unlink()


def _replace(path, write):
    """write(file object) to a part file beside ``path``, then renamed onto it."""
    tmp = path.with_name(
        f".{path.name[:-4] if path.suffix == '.npz' else path.name}.{os.getpid()}.part"
    )
    with open(tmp, "wb") as f:  # a file object: no .npz appended
        write(f)
    os.replace(tmp, path)


class Checkpoint:
    """Tiles as .npz files in a folder, with the grid and settings they belong to
    (atlas.json).  Made when the first tile is saved, so that a run that fails before
    leaves no folder; a folder that is not a checkpoint is refused before (_run)."""

    def __init__(self, folder, fingerprint, resume):
        self.folder = Path(folder)
        self.fingerprint = fingerprint
        self.folder.mkdir(parents=True, exist_ok=True)
        spec = self.folder / SPEC
        if spec.exists() and _spec_key(self.folder) != fingerprint["key"]:
            # another run's tiles: never cleared (only a run's own checkpoint is)
            raise ValueError(
                f"the tiles in {self.folder} belong to another grid or other settings "
                "(remove the folder, or name another)"
            )
        if not (resume and spec.exists()):
            _clear(self.folder)
            text = json.dumps(
                {"fingerprint": fingerprint["key"], "spec": fingerprint["spec"]}, indent=1
            )
            _replace(spec, lambda f: f.write(text.encode()))

    def load(self, name):
        path = self.folder / f"{name}.npz"
        if not path.exists():
            return None
        try:
            with np.load(path, allow_pickle=False) as f:
                res = {k: f[k] for k in f.files if k != "stats"}
                res["stats"] = json.loads(str(f["stats"]))
            return res
        except Exception:  # a torn or foreign file: compute the tile again
            return None

    def save(self, name, result):
        arrays = {k: v for k, v in result.items() if k != "stats"}
        _replace(
            self.folder / f"{name}.npz",
            lambda f: np.savez(f, stats=np.array(json.dumps(result["stats"])), **arrays),
        )
