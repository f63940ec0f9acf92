#!/usr/bin/env bash
# Builds the module and packs the add-on, module included, into dist/clutter_panel.zip (Blender
# 3.4 to 4.1) and dist/clutter_panel_extension.zip (Blender 4.2 and later).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
/usr/bin/python3 addon/build_zip.py
