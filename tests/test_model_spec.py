"""ModelSpec (swimcore/model/spec.py): the paper's model by default, files and keywords,
the content hash, the symmetry, and one one-line ValueError naming the key per bad model."""

import math
import os
from pathlib import Path

import pytest

from swimcore.model.spec import KEYS, MAX_LINKS, PAPER, ModelSpec

ROOT = Path(__file__).resolve().parents[1]
PAPER_VALUES = dict(
    lengths=(1.0, 1.0),
    stiffness=(1.0,),
    magnetization=(1.0, 0.0),
    magnetization_angle=(0.0, 0.0),
    drag_ratio=2.0,
    ellipticity=0.0,
)


def _content(spec):
    return {k: getattr(spec, k) for k in KEYS if k != "name"}


def test_default_is_the_papers_model():
    assert _content(ModelSpec()) == PAPER_VALUES
    assert ModelSpec().n_links == 2 and ModelSpec().name == "paper"


def test_empty_file_and_papers_file_are_the_papers_model(tmp_path):
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert _content(ModelSpec.from_file(empty)) == PAPER_VALUES
    assert ModelSpec.from_file(empty).name == "empty"  # named after the file
    assert ModelSpec.from_file(ROOT / "models" / "paper.toml") == PAPER


def test_three_link_file():
    spec = ModelSpec.from_file(ROOT / "models" / "three_link.toml")
    assert spec.n_links == 3 and spec.name == "three_link"
    assert _content(spec) == dict(
        lengths=(1.0,) * 3,
        stiffness=(1.0,) * 2,
        magnetization=(1.0, 0.0, 0.0),
        magnetization_angle=(0.0,) * 3,
        drag_ratio=2.0,
        ellipticity=0.0,
    )


@pytest.mark.parametrize(
    "key,value",
    [
        ("lengths", [1, 1, 1]),
        ("stiffness", [1, 1]),
        ("magnetization", [1, 0, 0]),
        ("magnetization_angle", [0, 0, 0]),
    ],
)
def test_omitted_lists_take_the_papers_values_for_n_links(key, value):
    """N comes from any list key; the others are the paper's, generalised to N links."""
    assert ModelSpec(**{key: value}) == ModelSpec(lengths=[1, 1, 1], name="model")
    assert (
        ModelSpec(**{key: value}).content_hash()
        == ModelSpec(
            lengths=[1.0, 1.0, 1.0],
            stiffness=[1.0, 1.0],
            magnetization=[1.0, 0.0, 0.0],
            magnetization_angle=[0.0, 0.0, 0.0],
        ).content_hash()
    )


def test_from_dict_replace_and_toml_round_trip(tmp_path):
    spec = ModelSpec.from_dict(
        {
            "lengths": [1, 2.5, 0.5],
            "magnetization": [0, 1, -1],
            "magnetization_angle": [0.1, 0, -0.2],
            "drag_ratio": 1.5,
            "ellipticity": 0.5,
            "name": "odd",
        }
    )
    path = tmp_path / "odd.toml"
    path.write_text(spec.to_toml())
    assert ModelSpec.from_file(path) == spec
    assert spec.replace(drag_ratio=3).drag_ratio == 3.0
    assert spec.replace(drag_ratio=3).lengths == spec.lengths
    with pytest.raises(ValueError, match="drag_ratio"):
        spec.replace(drag_ratio=-1)


def test_content_hash_is_the_same_for_the_same_model_written_differently(tmp_path):
    written = tmp_path / "written.toml"
    written.write_text(
        'ellipticity = -0.0\ndrag_ratio = 2\nname = "other"\n'
        "magnetization = [1, 0]\nlengths = [1, 1.0]\n"
    )
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    hashes = {
        PAPER.content_hash(),
        ModelSpec.from_file(written).content_hash(),
        ModelSpec.from_file(empty).content_hash(),
        ModelSpec.from_file(ROOT / "models" / "paper.toml").content_hash(),
    }
    assert len(hashes) == 1 and len(hashes.pop()) == 64


@pytest.mark.parametrize(
    "change",
    [
        dict(lengths=[1, 1.5]),
        dict(stiffness=[1, 1]),
        dict(magnetization=[1, 1e-6]),
        dict(magnetization_angle=[0, 0.1]),
        dict(drag_ratio=1.5),
        dict(ellipticity=0.5),
        dict(lengths=[1, 1, 1]),
    ],
)
def test_content_hash_differs_for_another_model(change):
    assert ModelSpec(**change).content_hash() != PAPER.content_hash()


@pytest.mark.parametrize(
    "change,symmetric",
    [
        ({}, True),
        (dict(magnetization=[1, 1]), True),
        (dict(lengths=[1, 2, 1]), True),
        (dict(magnetization_angle=[0.0, 0.2]), True),  # the tail is not magnetised
        (dict(magnetization_angle=[0.3, 0.0]), True),  # the paper's swimmer turned
        (dict(magnetization=[1, 1], magnetization_angle=[0.0, 0.2]), False),
        (dict(ellipticity=0.5), False),
    ],
)
def test_has_symmetry(change, symmetric):
    assert ModelSpec(**change).has_symmetry is symmetric


BAD = [
    (dict(lenghts=[1, 1]), "unknown model key 'lenghts'"),
    (dict(lengths=[1, 1, 1], stiffness=[1]), "stiffness must have 2 values"),
    (dict(lengths=[1, 1], magnetization=[1, 0, 0]), "magnetization must have 2 values"),
    (dict(magnetization=[1, 0], magnetization_angle=[0]), "magnetization_angle must have 2 values"),
    (dict(lengths=[1]), "lengths must describe N >= 2 links"),
    (dict(stiffness=[]), "stiffness must describe N >= 2 links"),
    (dict(lengths=[1.0] * (MAX_LINKS + 1)), f"at most {MAX_LINKS} links"),
    (dict(lengths=[1, 0]), r"lengths\[1\] must be a positive finite number"),
    (dict(lengths=[1, -2]), r"lengths\[1\] must be a positive finite number"),
    (dict(stiffness=[1, 0], lengths=[1, 1, 1]), r"stiffness\[1\] must be a positive"),
    (dict(lengths=[2, 1]), r"lengths\[0\] must be 1"),
    (dict(stiffness=[0.5]), r"stiffness\[0\] must be 1"),
    (dict(lengths=[1, math.inf]), r"lengths\[1\] must be a positive finite number"),
    (dict(magnetization=[1, math.nan]), r"magnetization\[1\] must be a finite number"),
    (dict(magnetization_angle=[math.inf, 0]), r"magnetization_angle\[0\] must be a finite"),
    (dict(drag_ratio=math.nan), "drag_ratio must be a positive finite number"),
    (dict(ellipticity=-math.inf), "ellipticity must be a finite number"),
    (dict(magnetization=[0, 0.0]), "magnetization must not be all 0"),
    (dict(drag_ratio=0), "drag_ratio must be a positive finite number"),
    (dict(drag_ratio=-2), "drag_ratio must be a positive finite number"),
    (dict(drag_ratio="2"), "drag_ratio must be a positive finite number"),
    (dict(ellipticity=True), "ellipticity must be a finite number"),
    (dict(lengths=[1, "1"]), r"lengths\[1\] must be a positive finite number"),
    (dict(magnetization=[1, [0]]), r"magnetization\[1\] must be a finite number"),
    (dict(lengths=1.0), "lengths must be a list of numbers"),
    (dict(lengths=[1, 1], stiffness=1.0), "stiffness must be a list of numbers"),
    (dict(drag_ratio=[2.0]), "drag_ratio must be a positive finite number"),
    (dict(name=3), "name must be a non-empty string"),
    (dict(name=""), "name must be a non-empty string"),
]


@pytest.mark.parametrize("keys,message", BAD, ids=[m for _, m in BAD])
def test_bad_model_one_line_naming_the_key(keys, message):
    with pytest.raises(ValueError, match=message) as info:
        ModelSpec(**keys)
    assert "\n" not in str(info.value)
    with pytest.raises(ValueError, match=message):
        ModelSpec.from_dict(keys)


TOML_BAD = [
    ("lengths = [1, -1]", r"lengths\[1\] must be a positive"),
    ("drag_ratio = nan", "drag_ratio must be a positive finite number"),
    ("magnetization = [inf, 0]", r"magnetization\[0\] must be a finite number"),
    ("lengths = [1, true]", r"lengths\[1\] must be a positive finite number"),
    ("[lengths]\na = 1", "lengths must be a list of numbers"),
    ("[extra]\na = 1", "unknown model key 'extra'"),
    ("magnetization = [0, 0]", "magnetization must not be all 0"),
]


@pytest.mark.parametrize("text,message", TOML_BAD, ids=[m for _, m in TOML_BAD])
def test_bad_model_file_names_the_file_and_the_key(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text + "\n")
    with pytest.raises(ValueError, match=f"model file {path}: {message}") as info:
        ModelSpec.from_file(path)
    assert "\n" not in str(info.value)


def _written(name, content, message):
    def make(folder):
        path = folder / name
        path.write_bytes(content)
        return path, message

    return make


BAD_FILES = {
    "missing": lambda folder: (folder / "missing.toml", "no such file"),
    "folder": lambda folder: (folder, "is a folder"),
    "unreadable": lambda folder: (
        _written("a_file", b"", "")(folder)[0] / "model.toml",
        "cannot be read",
    ),  # a path through a file
    "not TOML": _written("bad.toml", b"lengths = [1, 1", "not TOML"),
    "not UTF-8": _written("bin.toml", b"name = '\xff'", "not TOML"),
}


@pytest.mark.parametrize("make", BAD_FILES.values(), ids=BAD_FILES.keys())
def test_bad_file_one_line_naming_the_file(tmp_path, make):
    path, message = make(tmp_path)
    with pytest.raises(ValueError, match=f"model file {path}: {message}") as info:
        ModelSpec.from_file(path)
    assert "\n" not in str(info.value)


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files without permission")
def test_file_without_read_permission(tmp_path):
    path = tmp_path / "private.toml"
    path.write_text("")
    path.chmod(0)
    with pytest.raises(ValueError, match=f"model file {path}: cannot be read"):
        ModelSpec.from_file(path)
