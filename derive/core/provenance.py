"""What generated code is generated from: the hash of derive/'s sources.  No sympy here, so
that the library can tell whether a cached model's package is current without loading it
(swimcore/model/cache.py)."""

import hashlib
from pathlib import Path

DERIVE_DIR = Path(__file__).resolve().parent.parent


def source_hash(under="."):
    """sha256 over the derive/ sources (sorted by path): what the files are generated from;
    ``under="core"``: derive/core's alone (all that a model's package comes from, since
    derive/core never imports derive/paper)."""
    h = hashlib.sha256()
    for path in sorted((DERIVE_DIR / under).rglob("*.py")):
        h.update(path.relative_to(DERIVE_DIR).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()
