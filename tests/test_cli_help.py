"""The command line reads as one tool: every option of every subcommand says what it is (and
its unit or default), and `python -m swimcore --help` lists every command once, with one
line, under the group of the library layer it runs."""

import subprocess
import sys
from pathlib import Path

from swimcore.cli import GROUPS, build_parser

ROOT = Path(__file__).resolve().parents[1]


def test_every_option_has_a_help_text():
    parser = build_parser()
    missing = [
        f"{name} {a.option_strings[-1]}"
        for name, p in parser.commands.items()
        for a in p._actions
        if a.option_strings and a.dest != "help" and not (a.help or "").strip()
    ]
    assert not missing, "options without a help text: " + ", ".join(missing)


def test_help_lists_each_command_once_by_group():
    out = subprocess.run(
        [sys.executable, "-m", "swimcore", "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    lines = out.splitlines()
    commands = build_parser().commands
    for title, names in GROUPS:
        at = lines.index(f"{title}:")
        for k, name in enumerate(names, 1):
            words = lines[at + k].split()
            assert words[0] == name and len(words) > 2, lines[at + k]
    listed = [ln.split()[0] for ln in lines if ln.startswith("  ") and ln.split()[0] in commands]
    assert sorted(listed) == sorted(commands)  # each once, none left out
