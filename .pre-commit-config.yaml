# The checks of `make lint` (and the test suite before a push), with the tools of the
# project's .venv (`bash scripts/setup.sh` makes it). Install: `pip install pre-commit`,
# then `pre-commit install --hook-type pre-commit --hook-type pre-push`.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check btstudio tests
        language: system
        types: [python]
        pass_filenames: false
      - id: ruff-format
        name: ruff format --check
        entry: .venv/bin/ruff format --check btstudio tests
        language: system
        types: [python]
        pass_filenames: false
      - id: mypy
        name: mypy
        entry: .venv/bin/mypy btstudio
        language: system
        types: [python]
        pass_filenames: false
      - id: pytest
        name: pytest (the whole suite, with the import-layer contracts)
        entry: .venv/bin/python -m pytest -q -x -p no:cacheprovider
        language: system
        pass_filenames: false
        always_run: true
        stages: [pre-push]
