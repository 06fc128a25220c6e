"""Where the shipped scenarios are: ``resources/scenarios`` (inside the wheel too)."""

from __future__ import annotations

from btstudio.project_files import RESOURCES_DIR

SCENARIOS_DIR = RESOURCES_DIR / "scenarios"
