"""Test tiers: ``python -m pytest`` runs the default tier (every module, command and derived
equation at least once, in minutes); ``python -m pytest --full`` adds the tests marked
``slow`` (what CI runs). ``-m EXPRESSION`` selects by marker as usual and overrides both."""

import pytest


def pytest_addoption(parser):
    parser.addoption(
        "--full",
        action="store_true",
        help="run the whole suite: the default tier and the tests marked slow (CI runs this)",
    )


def pytest_collection_modifyitems(config, items):
    if config.getoption("--full") or config.option.markexpr:
        return
    slow = [item for item in items if item.get_closest_marker("slow")]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [item for item in items if not item.get_closest_marker("slow")]


def pytest_report_header(config):
    if config.getoption("--full") or config.option.markexpr:
        return None
    return "default tier: tests marked slow are deselected (python -m pytest --full runs them)"


@pytest.fixture(scope="session")
def derived_files():
    """{path: text} of everything ``python -m derive`` writes, rendered once a session."""
    from derive import __main__ as cli

    return cli.render_all()
