#!/usr/bin/env bash
# The batch runner: augment.py over a manifest's scenes x seeds x settings, on Dask distributed.
#   scripts/batch.sh MANIFEST [--scheduler tcp://HOST:PORT] [--workers N] [--dry-run]
# Needs the built module (scripts/build.sh) and Debian's python3-distributed (scripts/setup.sh).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
export PYTHONPATH="$repo/batch${PYTHONPATH:+:$PYTHONPATH}"
exec /usr/bin/python3 -m clutter_batch "$@"
