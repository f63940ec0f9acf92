#!/usr/bin/env bash
# Takes the README's pictures of the panel (docs/panel_*.png) from a real Blender window under
# Xvfb, at Blender's default sidebar width; see scripts/screenshot_panel.py.
set -euo pipefail
cd "$(dirname "$0")/.."
display=":$((90 + RANDOM % 100))"
Xvfb "$display" -screen 0 1280x1500x24 -nolisten tcp &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null || true' EXIT
sleep 1
DISPLAY="$display" blender --factory-startup -p 0 0 1280 1500 -P scripts/screenshot_panel.py
ls -l docs/panel_*.png out/screenshots/*.png
