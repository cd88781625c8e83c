# pre-commit install, then every commit is checked; pre-commit run --all-files checks all.
# The revisions agree with the test extra of pyproject.toml (ruff==0.17.8, mypy==2.5.0).
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.8
    hooks:
      # the hooks pass --force-exclude: generated/ (extend-exclude) stays untouched
      - id: ruff-check
      - id: ruff-format
  # mypy from the environment (pip install -e ".[test]"): it needs numpy, numba, xarray, ...
  # and derive/ and generated/ to read their types, which an isolated hook would not have;
  # `mypy` with no arguments checks what [tool.mypy] names (files = swimcore)
  - repo: local
    hooks:
      - id: mypy
        name: mypy
        entry: mypy
        language: system
        types_or: [python, pyi, toml]
        pass_filenames: false
        require_serial: true
