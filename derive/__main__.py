"""python -m derive [--check]: regenerate generated/, docs/derivation.md with its figures
(docs/figures/, derive/paper/figures.py) and the packages of the committed model files
(models/*.toml -> models/generated/<name>/); python -m derive --model FILE
[--out DIR]: the package of any model (derive/core/family.py)."""

import argparse
import os
import sys
import time
from pathlib import Path

# the checkout's root (derive/ sits in it); sympy is imported only once the run starts, so a
# Ctrl-C while it loads is handled like any other (_run)
ROOT = Path(__file__).resolve().parent.parent
GENERATED_DIR = ROOT / "generated"
MODELS_DIR = ROOT / "models"
#: where the package of each committed model file is kept, compared by --check
MODEL_PACKAGES_DIR = MODELS_DIR / "generated"
#: the paper's model file: generated/model.py and generated/variational.py (what swimcore's
#: paper path imports) are its package's modules, byte for byte (one pipeline for
#: every model; derive/paper keeps the derivation that the paper prints, and
#: tests/test_paper_package.py holds the two equal symbolically)
PAPER_MODEL = MODELS_DIR / "paper.toml"
#: generated/'s modules that are the paper's model package's, with their functions in order
PAPER_MODULES = {"model": slice(0, 1), "variational": slice(1, 3)}


def paper_spec():
    """models/paper.toml, refused unless it is the paper's model (swimcore takes generated/
    for the paper's model however written, swimcore/model/model.py)."""
    from swimcore.model.spec import PAPER

    spec = _read_model(PAPER_MODEL)
    if spec.content_hash() != PAPER.content_hash():
        raise SystemExit(
            f"{PAPER_MODEL} is not the paper's model (an empty model file): "
            "generated/ holds the paper's model's code"
        )
    return spec


def all_targets():
    """Every module of generated/ -> (docstring, source, builder of its functions): the
    paper's model's (its package's, derive/core/family.py), then the paper's analysis'."""
    from .core import family
    from .paper.targets import TARGETS as PAPER

    model = {
        name: (
            f"the paper's model package's {name}.py",
            family.SOURCE,
            lambda part=part: family.right_hand_sides(paper_spec())[part],
        )
        for name, part in PAPER_MODULES.items()
    }
    return {**model, **PAPER}


def render_all():
    """{path: text} of every generated file, in a fixed order."""
    from .core.codegen import header, render_module
    from .core.provenance import source_hash
    from .paper import figures
    from .paper.report import render_report
    from .paper.targets import TARGETS as PAPER

    digest = source_hash()
    files = {GENERATED_DIR / "__init__.py": _package_init(digest)}
    paper = model_files(paper_spec(), MODEL_PACKAGES_DIR / PAPER_MODEL.stem)
    for name in PAPER_MODULES:
        files[GENERATED_DIR / f"{name}.py"] = paper[
            MODEL_PACKAGES_DIR / PAPER_MODEL.stem / f"{name}.py"
        ]
    for name, (title, src, build) in PAPER.items():
        files[GENERATED_DIR / f"{name}.py"] = render_module(title, src, build(), digest)
    from .core import integrator

    ops = sum(int(c != 0) for c in integrator.tab.A.flat) + 2 * len(integrator.tab.B)
    files[GENERATED_DIR / "dop853.py"] = integrator.render(
        header(
            "DOP853 stage combinations and error norm, coefficients written out.",
            "derive/core/integrator.py, derive/core/dop853_tableau.py",
            digest,
            ops,
        )
    )
    files.update(figures.render(ROOT / "docs" / "figures"))
    files[ROOT / "docs" / "derivation.md"] = render_report()
    readme = ROOT / "README.md"
    files[readme] = _with_errata_table(readme.read_text(encoding="utf-8"))
    for path in sorted(MODELS_DIR.glob("*.toml")):
        files.update(model_files(_read_model(path), MODEL_PACKAGES_DIR / path.stem))
    return files


def _read_model(path):
    from swimcore.model.spec import ModelSpec

    return ModelSpec.from_file(path)


def model_files(spec, out, solve=None):
    """{path: text} of a model's package in the folder ``out``."""
    from .core.family import package

    return {out / name: text for name, text in package(spec, solve).items()}


START, END = "<!-- errata:start -->", "<!-- errata:end -->"


def _with_errata_table(readme):
    """README.md with the errata table between its markers regenerated from
    derive/paper/errata.py."""
    from .paper.errata import TEXT_SLIPS, markdown_table, notes_table

    if START not in readme or END not in readme:
        raise SystemExit("README.md lacks the errata markers")
    head, rest = readme.split(START, 1)
    _, tail = rest.split(END, 1)
    slips = "\n".join(f"- {s}" for s in TEXT_SLIPS)
    body = (
        f"{markdown_table()}\n\nNot errata: approximations that the print makes on purpose "
        f"(docs/derivation.md has the order analysis):\n\n{notes_table()}\n\n"
        f"Slips in the text (not equations):\n\n{slips}\n"
    )
    return f"{head}{START}\n{body}{END}{tail}"


def _package_init(digest):
    names = ", ".join(sorted(all_targets()))
    return (
        "# This file was generated by `python -m derive`; do not edit it by hand.\n"
        f"# Source hash (sha256 of every derive/ source): {digest}\n"
        f'"""Generated numba modules: {names}.\n\n'
        "Installs in read-only locations cannot hold numba's cache next to the sources: then\n"
        'NUMBA_CACHE_DIR is pointed at a user cache folder before numba is imported."""\n'
        "import os\n\n"
        "if 'NUMBA_CACHE_DIR' not in os.environ and "
        "not os.access(os.path.dirname(__file__), os.W_OK):\n"
        "    os.environ['NUMBA_CACHE_DIR'] = os.path.join(os.path.expanduser('~'), '.cache', "
        "'swimmer', 'numba')\n"
    )


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m derive",
        description="Regenerate generated/ (numba code), docs/derivation.md and the packages of "
        "models/*.toml (models/generated/) from the sympy derivation; with "
        "--model, the package of one model file; with --check, only report "
        "files that are stale.",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="exit 1 naming each file that regeneration would change",
    )
    parser.add_argument(
        "--model", metavar="FILE", help="emit the generated package of this model file instead"
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        help="with --model: the package's folder (default: the per-user "
        "model cache that swimcore uses, compiled there)",
    )
    parser.add_argument(
        "--solve",
        choices=("closed-form", "kernel"),
        help="with --model --out: how A u = b is solved (default: the "
        "closed form up to 3 links, the kernel solve beyond)",
    )
    args = parser.parse_args(argv)
    if args.model is not None:
        return _model_main(args)
    for flag in ("out", "solve"):
        if getattr(args, flag) is not None:
            print(f"python -m derive: error: --{flag} needs --model", file=sys.stderr)
            return 2
    if not (ROOT / "README.md").is_file() or not (ROOT / "docs").is_dir():
        print(
            f"python -m derive: error: needs a source checkout of swimmer (README.md and "
            f"docs/ beside derive/), not an installed copy at {ROOT}",
            file=sys.stderr,
        )
        return 2
    t0 = time.perf_counter()
    return _emit(render_all(), args.check, "generated files", t0, "python -m derive")


def _model_main(args):
    """--model FILE [--out DIR]: the model is read and validated first (one line, exit 2)."""
    from swimcore.common import outputs

    try:
        spec = _read_model(args.model)
        if args.out is None:
            if args.solve is not None or args.check:
                raise ValueError(
                    f"--{'solve' if args.solve else 'check'} needs --out (the "
                    "cache holds each model's package as swimcore derives it)"
                )
        else:
            out = outputs.output_folder(
                "--out", args.out, "python -m derive --model", _foreign_to_package
            )
    except ValueError as exc:
        print(f"python -m derive: error: {exc}", file=sys.stderr)
        return 2
    if args.out is None:
        from swimcore.model import cache

        folder = cache.entry(spec)
        cache.load(spec, repr(spec.name))
        print(f"model {spec.name!r}: its package is {folder}")
        return 0
    t0 = time.perf_counter()
    solve = None if args.solve is None else args.solve.replace("-", " ")
    return _emit(
        model_files(spec, out, solve),
        args.check,
        f"model {spec.name!r} files",
        t0,
        "python -m derive --model FILE --out DIR"
        + (f" --solve {args.solve}" if args.solve else ""),
    )


#: what a folder written by --model --out may hold
PACKAGE_FILES = ("__init__.py", "model.py", "variational.py", "sensitivities.py", "flow.py")


def _foreign_to_package(folder):
    from swimcore.common import outputs

    return outputs.unlisted(
        folder, lambda name: name in PACKAGE_FILES or name.startswith("__pycache__/")
    )


def _emit(files, check, what, t0, command):
    """Compare (``check``) or write {path: text} (rendered since ``t0``); with ``check``,
    exit status 1 naming stale files and the ``command`` that regenerates them."""
    stale = [p for p, text in files.items() if not p.exists() or _read(p, text) != text]
    if check:
        if stale:
            for p in stale:
                print(f"stale: {_shown(p)}", file=sys.stderr)
            print(f"run `{command}` to regenerate", file=sys.stderr)
            return 1
        print(f"{what} are up to date ({len(files)} files, {time.perf_counter() - t0:.1f} s)")
        return 0
    for p in stale:
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp")
        if isinstance(files[p], bytes):
            tmp.write_bytes(files[p])
        else:
            tmp.write_text(files[p], encoding="utf-8")
        os.replace(tmp, p)  # atomic: an interrupted run leaves each file old or new, never half
    cleared = _clear_numba_caches() if any(p.parent == GENERATED_DIR for p in stale) else 0
    print(
        f"wrote {len(stale)} of {len(files)} files in {time.perf_counter() - t0:.1f} s"
        + (f"; cleared {cleared} numba cache files beside the sources" if cleared else "")
    )
    return 0


def _read(path, like):
    """The file as bytes or text, whichever ``like`` is (figures are bytes)."""
    return path.read_bytes() if isinstance(like, bytes) else path.read_text(encoding="utf-8")


def _shown(path):
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


def _clear_numba_caches():
    """Remove numba's cache files beside the sources (swimcore/, generated/): numba keys a
    cached kernel on its own source file only, so a kernel that inlines a regenerated
    function would otherwise keep running the old code.  Returns how many were removed."""
    n = 0
    for folder in ("swimcore", "generated"):
        for path in (ROOT / folder / "__pycache__").glob("*.nb[ic]"):
            path.unlink(missing_ok=True)
            n += 1
    return n


def _run():
    """main() as a command: Ctrl-C ends it with one line and exit 130, never a traceback
    (files are written only after everything is rendered, so nothing is left half-done)."""
    try:
        return main()
    except KeyboardInterrupt:
        print(
            "python -m derive: interrupted (each file is either as before or regenerated "
            "whole; run it again to finish)",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(_run())
