#!/usr/bin/env bash
# Runs the studio on the default aquarium and tree; with no display, a headless demonstration.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  exec .venv/bin/btstudio "$@"
fi
echo "No display found: running the headless demonstration instead of the studio window."
mkdir -p out
echo "1/2 simulating the default aquarium for 30 s (btstudio sim):"
.venv/bin/btstudio sim --seconds 30 --json out/demo-sim.json
echo "2/2 rendering the aquarium and the studio window offscreen (btstudio shot):"
.venv/bin/btstudio shot out/demo-aquarium.png --seconds 10 --overlays all
.venv/bin/btstudio shot --window out/demo-studio.png
echo "Wrote out/demo-sim.json, out/demo-aquarium.png and out/demo-studio.png."
