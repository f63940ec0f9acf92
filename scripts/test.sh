#!/usr/bin/env bash
# The README's test command: set up, build, then run every suite (C++ through ctest, the module
# under pytest, and the Blender tests), all registered with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
cd build
ctest --output-on-failure "$@"
