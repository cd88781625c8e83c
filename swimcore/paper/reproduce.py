"""python -m swimcore reproduce: the paper's figures and numbers from nothing.

Writes fig2a ... fig5c (PNG and PDF), fig2_orbits.gif and explore.html (media.py),
report.md (the numbers behind the figures and a checklist of the paper's claims, each with
the number that decides it), verdicts.json, data.json and manifest.json into the output
folder.  ``quick`` uses coarser grids and steps (what CI runs); the verdicts must not
depend on it.

The output is atomic: everything is written into a temporary folder beside the target,
which replaces the target only when complete, with manifest.json (mode, settings,
parameters, tolerances, version, the sha256 of every file, ``"complete": true``) written
last.  An interrupted run leaves the previous output untouched (docs/design.md).

The figure steps are fig2.py .. fig5.py, atlas_maps.py and media.py; each takes (out, cfg,
data) and adds its numbers to data.  The steps are imported here and looked up by name
when run (STEPS, BEYOND), so that tests can replace each one (hence the noqa F401).
"""

import json
import time
from pathlib import Path

from tqdm import tqdm

from ..common import outputs
from ..model.params import Params

# the steps and sections, looked up by their names in STEPS and BEYOND (globals())
from .atlas_maps import atlas_maps  # noqa: F401
from .attractor_survey import attractor_survey  # noqa: F401
from .attractor_survey import section as attractor_section  # noqa: F401
from .beyond import optimum_beyond, optimum_section  # noqa: F401
from .claims import VERDICTS, claims, findings
from .claims.report import report
from .evidence import evidence  # noqa: F401
from .fig2 import fig2  # noqa: F401
from .fig3 import fig3  # noqa: F401
from .fig4 import fig4  # noqa: F401
from .fig5 import fig5  # noqa: F401
from .gamma0 import gamma0  # noqa: F401
from .gamma0 import section as gamma0_section  # noqa: F401
from .headline import headline  # noqa: F401
from .headline import section as headline_section  # noqa: F401
from .media import media  # noqa: F401
from .windows import FIG3, FIG4, FIG5

SETTINGS = {
    "full": {
        "basin_grid": 256,
        "curve_points": 96,
        "steps": 80,
        "atlas_grid": (100, 100),
        "optimum_points": 12,
        "animation": {"periods": 2, "frames_per_period": 40, "fps": 20, "dpi": 80},
    },
    "quick": {
        "basin_grid": 48,
        "curve_points": 20,
        "steps": 25,
        "atlas_grid": (30, 30),
        "optimum_points": 4,
        "animation": {"periods": 1, "frames_per_period": 24, "fps": 12, "dpi": 50},
    },
}

#: the steps (out, cfg, data) of the reproduction before the claims: (progress label, the
#: step's name in this module, looked up when run, so that tests can replace each one)
STEPS = [
    ("Fig. 2 (orbits, basins)", "fig2"),
    ("Fig. 3 (transition curves)", "fig3"),
    ("Fig. 4 (bifurcation diagrams)", "fig4"),
    ("Fig. 5 (speed, optima)", "fig5"),
    ("stability atlas (regime maps)", "atlas_maps"),
    ("Fig. 2(b) animated, the atlas's explorer page", "media"),
    ("evidence for the claims", "evidence"),
]

#: the report's 'Findings beyond the paper' beside the claims' own (claims.findings):
#: (progress label, the name in this module of a step (out, cfg, data) run after the
#: evidence and before the claims, the name of its section data -> (title, markdown)), in
#: the report's order (names, looked up when run, as the other steps).  A result the paper
#: does not state is added here (its figures to FIGURES), never as a claim.
BEYOND = [
    ("beyond the paper: fastest stable gait", "optimum_beyond", "optimum_section"),
    ("gamma -> 0 (atlas, surface, scaling)", "gamma0", "gamma0_section"),
    (
        "beyond the paper: the headline effect to first order in gamma",
        "headline",
        "headline_section",
    ),
    ("beyond the paper: every attractor", "attractor_survey", "attractor_section"),
]

#: the name of every step, in the order run
STEP_NAMES = [step for _, step in STEPS] + [step for _, step, _ in BEYOND]


#: what manifest.json records of the numerical settings (the library defaults used)
TOLERANCES = {
    "find_orbit": {"rtol": 1e-11, "atol": 1e-13, "tol": 1e-10},
    "continuation": {"rtol": 1e-11, "atol": 1e-13, "tol": 1e-10},
    "basins": {"rtol": 1e-7, "atol": 1e-9, "capture": 1e-3},
}


def _parameters():
    return {
        "fig2": {"a": Params(1.1, 1.0, 2.5).as_dict(), "b": Params(10.0, 1.0, 10.0).as_dict()},
        "fig3": {
            tag: {
                "start": p.as_dict(),
                "vary": vary,
                "over": "omega",
                "window": {k: list(v) for k, v in window.items()},
            }
            for tag, p, vary, window, _ in FIG3
        },
        "fig4": {
            tag: {"start": p.as_dict(), "vary": vary, "range": list(rng)}
            for tag, p, vary, rng, _ in FIG4
        },
        "fig5": {
            tag: {"start": p.as_dict(), "vary": vary, "to": to} for tag, p, vary, to, _ in FIG5
        },
    }


#: the command that manifest.json names: a folder whose manifest names it is ours to replace
COMMAND = "python -m swimcore reproduce"


def _foreign(folder):
    """Why ``folder`` is not an earlier output of reproduce (None when it is one): its
    manifest.json names COMMAND, and it holds only the files that the manifest lists."""
    path = folder / outputs.MANIFEST
    try:
        m = json.loads(path.read_text())
    except FileNotFoundError:
        return f"no {outputs.MANIFEST}"
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        return f"{path} cannot be read: {exc}"
    if not isinstance(m, dict) or not str(m.get("command", "")).startswith(COMMAND):
        return f"{path} is not of {COMMAND}"
    listed = set(m.get("files") or ()) | {outputs.MANIFEST}
    return outputs.unlisted(folder, listed.__contains__)


def output_folder(name, out):
    """``out`` as a Path when reproduce may replace it: missing, empty, or an earlier
    output of reproduce (outputs.py); ValueError naming ``name`` otherwise."""
    return outputs.output_folder(name, out, "reproduce", _foreign)


def reproduce(out="reproduction", quick=False, progress=True):
    """Run everything; returns (data, checklist).  ``out`` is replaced atomically; it must
    be missing, empty or an earlier output of reproduce (checked before anything runs)."""
    final = output_folder("out", out)
    with outputs.atomic_folder(final) as tmp:
        data, checklist = _reproduce(tmp, quick, progress)
        outputs.write_manifest(
            tmp,
            {
                "command": COMMAND + (" --quick" if quick else ""),
                "mode": data["mode"],
                "settings": SETTINGS[data["mode"]],
                "parameters": _parameters(),
                "tolerances": TOLERANCES,
                "seconds": data["seconds"],
                "verdicts": {c["id"]: c["verdict"] for c in checklist},
            },
        )
    return data, checklist


def _reproduce(out, quick, progress):
    mode = "quick" if quick else "full"
    cfg = SETTINGS[mode]
    data = {"mode": mode, "choices": []}
    t0 = time.perf_counter()
    steps = STEPS + [(label, step) for label, step, _ in BEYOND]
    bar = tqdm(steps, desc="reproduce", unit="figure", disable=not progress)
    for label, step in bar:
        bar.set_postfix_str(label)
        globals()[step](out, cfg, data)
    checklist = claims(data)
    seconds = time.perf_counter() - t0
    data["seconds"] = seconds
    (out / "report.md").write_text(_report(data, checklist, mode, seconds))
    (out / "verdicts.json").write_text(
        json.dumps({c["id"]: c["verdict"] for c in checklist}, indent=1, sort_keys=True) + "\n"
    )
    (out / "data.json").write_text(outputs.dumps(data, indent=1, default=float))
    return data, checklist


def _report(data, checklist, mode, seconds):
    """report.md, with the claims' findings and every BEYOND section after the claims."""
    beyond = findings(data) + [globals()[section](data) for _, _, section in BEYOND]
    return report(data, checklist, mode, seconds, beyond)


FIGURES = (
    "fig2a",
    "fig2b",
    "fig2c",
    "fig3a",
    "fig3b",
    "fig4a",
    "fig4b",
    "fig4c",
    "fig5a",
    "fig5b",
    "fig5c",
    "atlas",
    "atlas_rho",
    "optimum",
    "gamma0",
)


class Expectations(dict):
    """Expected verdicts, with the file they came from (``source``)."""

    source = None


def expectations(path):
    """The expected verdicts in ``path``: a non-empty JSON object {claim id: verdict};
    ValueError (one line) when the file is missing, empty, not such an object."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ValueError(f"--expect {path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"--expect {path}: cannot be read ({exc})") from None
    if not text.strip():
        raise ValueError(f"--expect {path}: the file is empty")
    try:
        want = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"--expect {path}: not JSON ({exc})") from None
    if not isinstance(want, dict) or not want:
        raise ValueError(f"--expect {path}: must be a non-empty JSON object {{claim id: verdict}}")
    for k, v in want.items():
        if v not in VERDICTS:
            raise ValueError(
                f"--expect {path}: claim {k} has verdict {v!r}, not one of "
                f"{', '.join(map(repr, VERDICTS))}"
            )
    out = Expectations(want)
    out.source = path
    return out


def check(out, expected):
    """Problems (a list of strings) with a reproduction in ``out`` against expected verdicts
    (a file, or the dict that ``expectations`` read from it before the run: an expectation
    file inside ``out`` is replaced by the run).

    The output must be complete (manifest.json, every file matching its hash, every
    figure) and the expectation must hold a verdict for every claim of the run, and no
    other: a partial expectation file cannot make the check vacuous.
    """
    out = Path(out)
    want = expected if isinstance(expected, dict) else expectations(expected)
    expected = getattr(expected, "source", expected)
    problems = []
    try:
        outputs.read_manifest(out)
    except ValueError as exc:
        problems.append(str(exc))
    problems += [
        f"missing {out / f'{n}.{e}'}"
        for n in FIGURES
        for e in ("png", "pdf")
        if not (out / f"{n}.{e}").exists()
    ]
    if not (out / "report.md").exists():
        problems.append(f"missing {out / 'report.md'}")
    try:
        got = json.loads((out / "verdicts.json").read_text())
    except (OSError, ValueError):
        return [*problems, f"missing or unreadable {out / 'verdicts.json'}"]
    for k in sorted(set(got) | set(want)):
        if k not in want:
            problems.append(
                f"claim {k}: no expected verdict in {expected} (it must list every claim)"
            )
        elif k not in got:
            problems.append(f"claim {k}: expected in {expected} but not checked by this run")
        elif got[k] != want[k]:
            problems.append(f"claim {k}: {got[k]} here, {want[k]} in the full run")
    return problems
