# The two quick-start commands: `make run` and `make test` (each sets everything up first).
.PHONY: setup run test bench lint

setup:
	@bash scripts/setup.sh

run: setup
	@bash scripts/run.sh

test: setup
	.venv/bin/python -m pytest

bench: setup
	.venv/bin/btstudio bench

lint: setup
	.venv/bin/ruff check btstudio tests
	.venv/bin/mypy btstudio
