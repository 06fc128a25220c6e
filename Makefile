# The two quick-start commands: `make run` and `make test` (each sets everything up first).
# `make test` is also what CI runs (.ci/run): the lint checks, then the whole test suite.
.PHONY: setup run test bench lint pytest

setup:
	@bash scripts/setup.sh

run: setup
	@bash scripts/run.sh

test: lint pytest

pytest: setup
	.venv/bin/python -m pytest

bench: setup
	.venv/bin/btstudio bench

# the same checks as .pre-commit-config.yaml; the import-layer contracts run in pytest
lint: setup
	.venv/bin/ruff check btstudio tests
	.venv/bin/ruff format --check btstudio tests
	.venv/bin/mypy btstudio
