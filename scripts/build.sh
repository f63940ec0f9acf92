#!/usr/bin/env bash
# Configures (once) and builds the whole project into build/, against Debian's Python, which is
# also the Python that Debian's Blender runs.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=/usr/bin/python3 > build.log.tmp 2>&1 ||
  { cat build.log.tmp; rm -f build.log.tmp; exit 1; }
rm -f build.log.tmp
cmake --build build -j"${CLUTTER_JOBS:-2}"
