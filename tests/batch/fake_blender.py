#!/usr/bin/python3
"""A stand-in for ``blender -b [scene] -P augment.py -- ...`` that writes what augment.py writes,
in a fraction of a second, so the worker's retries, time limit and publishing are tested fast.

FAKE_BLENDER_MODE picks a behaviour: "ok"; "fail-once" (exit 1 on the first attempt of a job,
counted in FAKE_BLENDER_STATE); "fail" (always exit 1); "usage" (exit 2); "hang" (sleep); "hang-odd"
(sleep for odd seeds); "partial" (exit 0 having written no annotations). The batch's probe is
answered from FAKE_BLENDER_CYCLES ("0": no Cycles) and FAKE_BLENDER_COLLECTIONS (the collections
every scene holds, comma-separated).
"""

import json
import os
import sys
import time

if "--python-expr" in sys.argv:  # the batch's first look (clutter_batch.probe): answer as told
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                    "batch"))
    from clutter_batch import probe

    held = os.environ.get("FAKE_BLENDER_COLLECTIONS", "").split(",")
    scenes = json.loads(sys.argv[-1])
    print(probe.MARK + json.dumps({"cycles": os.environ.get("FAKE_BLENDER_CYCLES", "1") == "1",
                                   "collections": {s: held for s in scenes}}))
    sys.exit(0)
args = sys.argv[sys.argv.index("--") + 1:]
opts = {}
for i, a in enumerate(args):
    if a.startswith("--") and i + 1 < len(args) and not args[i + 1].startswith("--"):
        opts[a] = args[i + 1]
mode = os.environ.get("FAKE_BLENDER_MODE", "ok")
print("fake blender", " ".join(sys.argv[1:]), flush=True)
if mode == "hang" or mode == "hang-odd" and int(opts["--seed"]) % 2:
    time.sleep(60)
if mode == "fail-once":
    job = os.path.basename(os.path.dirname(opts["--output"])).split(".tmp-")[0]
    state = os.path.join(os.environ["FAKE_BLENDER_STATE"], job)
    if not os.path.exists(state):
        open(state, "w").close()
        print("Traceback: a first attempt that fails", flush=True)
        sys.exit(1)
if mode == "fail":
    print("error: this job always fails", flush=True)
    sys.exit(1)
if mode == "usage":
    print("augment.py: error: bad arguments", flush=True)
    sys.exit(2)
with open(opts["--output"], "wb") as fh:
    fh.write(b"BLENDER-v304" + os.urandom(64))
placed = [{"item": "books/novel"}] * 2
renders = {k: os.path.abspath(opts["--render"][:-4] + f"_{k}.png") for k in ("before", "regions", "after")
           if "--render" in opts}
ids = os.path.abspath(opts["--instance-pass"]) if "--instance-pass" in opts else None
with open(opts["--report"], "w") as fh:  # the paths as augment.py writes them: absolute
    json.dump({"placed": placed, "rejected": [{"reason": "full"}], "summary": "placed 2, rejected 1",
               "output": os.path.abspath(opts["--output"]), "renders": renders}, fh)
if mode != "partial":
    with open(opts["--annotations"], "w") as fh:
        json.dump({"items": placed, "seed": int(opts["--seed"]),
                   "run": {"output": os.path.abspath(opts["--output"]), "instance_pass": ids}}, fh)
for path in renders.values():
    open(path, "wb").write(b"png")
if "--instance-pass" in opts:
    open(opts["--instance-pass"], "wb").write(b"png")
