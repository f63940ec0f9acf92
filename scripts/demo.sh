#!/usr/bin/env bash
# The README's demo command: set up, build, then find and weigh the regions of a procedural
# example scene and print them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
/usr/bin/python3 examples/region_demo.py "$@"
