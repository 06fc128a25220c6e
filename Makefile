# The two quick-start commands: `make run` and `make test` (each sets everything up first).
# `make test` is also what CI runs (.ci/run): the lint checks, then the whole test suite.
.PHONY: setup run test bench lint pytest soak

setup:
	@bash scripts/setup.sh

run: setup
	@bash scripts/run.sh

test: lint pytest

pytest: setup
	.venv/bin/python -m pytest

bench: setup
	.venv/bin/btstudio bench

# long runs that must stay physical (1 h at 50 fish, 10 min at 500; btstudio/engine/soak.py)
soak: setup
	.venv/bin/python -m btstudio.engine.soak

# the same checks as .pre-commit-config.yaml; the import-layer contracts run in pytest
lint: setup
	.venv/bin/ruff check btstudio tests
	.venv/bin/ruff format --check btstudio tests
	.venv/bin/mypy btstudio
