"""Where the shipped scenarios are: ``resources/scenarios`` of the project."""

from __future__ import annotations

from btstudio.engine.loading import PROJECT_ROOT

SCENARIOS_DIR = PROJECT_ROOT / "resources" / "scenarios"
