#!/usr/bin/env bash
# `make run`: the demo - in the studio when there is a display, else headless.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  exec .venv/bin/btstudio demo "$@"
fi
echo "No display found: playing the demo headless instead of in the studio window."
exec .venv/bin/btstudio demo --out out/demo "$@"
