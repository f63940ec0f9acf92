#!/usr/bin/env bash
# The README's demo command: set up, build, then run the embedded demo headless in Blender. It
# builds a procedural room and clutter library, places 40 items and renders with Eevee (a few
# minutes on the CPU; pass --engine workbench for a quick look), and writes out/demo.blend,
# out/demo_before.png, out/demo_regions.png, out/demo_after.png and out/demo_report.json.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
mkdir -p out
blender -b --factory-startup --python-exit-code 1 -P augment.py -- \
  --output out/demo.blend --render out/demo.png --report out/demo_report.json --overwrite \
  --engine eevee --count 40 "$@"
echo "demo: wrote out/demo.blend, out/demo_before.png, out/demo_regions.png, out/demo_after.png, out/demo_report.json"
