"""One look at the batch's Blender before any job runs (under a second): whether it can render
with Cycles, and which collections each scene holds, so a batch whose every job would fail on
either is refused at once instead of failing job after job, with retries."""

from __future__ import annotations

import json
import subprocess
from typing import Any, Dict, List

MARK = "CLUTTER_PROBE "
SECONDS = 120  # a Blender that cannot list a few files in this long cannot run the jobs either
# Run by Blender; the scenes come as JSON after "--". A file it cannot open maps to None: a
# missing scene is its jobs' own failure, reported with the rest.
SCRIPT = """
import json, sys
import bpy
found = {}
for path in json.loads(sys.argv[sys.argv.index("--") + 1]):
    try:
        with bpy.data.libraries.load(path) as (names, _):
            found[path] = list(names.collections)
    except OSError:
        found[path] = None
engines = {e.bl_idname for e in bpy.types.RenderEngine.__subclasses__()}
cycles = bool(bpy.app.build_options.cycles) and "CYCLES" in engines
print(%r + json.dumps({"cycles": cycles, "collections": found}), flush=True)
""" % MARK


class ProbeError(RuntimeError):
    """Blender did not answer the probe; the message is one line."""


def look(blender: str, scenes: List[str]) -> Dict[str, Any]:
    """{"cycles": bool, "collections": {scene: [names] or None}} from one Blender run."""
    cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr", SCRIPT, "--",
           json.dumps(scenes)]
    try:
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, errors="replace",
                           timeout=SECONDS)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ProbeError(f"Blender {blender!r} did not answer a first look at the batch: {exc}") from exc
    for line in p.stdout.splitlines():
        if line.startswith(MARK):
            return json.loads(line[len(MARK):])
    last = (p.stderr.strip() or p.stdout.strip() or "no output").splitlines()[-1]
    raise ProbeError(f"Blender {blender!r} did not answer a first look at the batch "
                     f"(exit code {p.returncode}: {last})")
