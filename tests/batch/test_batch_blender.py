"""The batch on a Dask LocalCluster of 2 workers with real Blender, over the demo x 4 seeds: every
job completes, a second run skips them all, a worker killed mid-job loses nothing, a missing scene
fails while the others finish, and a batch job's annotations equal a straight augment.py run's."""

from __future__ import annotations

import io
import json
import os
import re
import signal
import subprocess
import threading
import time

import pytest
from conftest import FAKE_BLENDER, HERE, REPO

from clutter_batch import manifest, probe, runner, worker
from clutter_panel.core import annotations as core

AUGMENT = os.path.join(REPO, "augment.py")
SEEDS = [0, 1, 2, 3]
ENV = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")


def demo_manifest(tmp_path, blender, **extra):
    data = {"output": str(tmp_path / "out"), "scenes": ["@demo"], "seeds": SEEDS, "count": 3, "blender": blender,
            "render": {"instance_pass": True, "resolution": [160, 100]}}
    data.update(extra)
    return manifest.from_dict(data, str(tmp_path))


def failures(result):
    return [(r["name"], r["error"], r.get("log_tail")) for r in result["rows"] if r["outcome"] == "failed"]


def assert_all_finished(man):
    for job in man.jobs:
        folder = worker.job_dir(man.output, job.name)
        assert worker.finished(folder, job.to_dict()) is not None, job.name
        with open(os.path.join(folder, "scene.blend"), "rb") as fh:
            assert fh.read(7) == b"BLENDER"
        with open(os.path.join(folder, "annotations.json")) as fh:
            assert core.check(json.load(fh)) == []
    assert worker.temp_dirs(man.output) == []  # no half-written attempt left anywhere
    assert sorted(os.listdir(os.path.join(man.output, "jobs"))) == sorted(j.name for j in man.jobs)


def _png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_demo_batch_completes_skips_on_rerun_and_matches_augment(tmp_path, blender, cluster_client):
    man = demo_manifest(tmp_path, blender, render={"images": True, "instance_pass": True, "resolution": [160, 100]})
    result = runner.run(man, client=cluster_client, out=io.StringIO())
    assert result["counts"]["done"] == 4, failures(result)
    assert_all_finished(man)
    with open(result["paths"]["csv"]) as fh:
        assert len(fh.read().splitlines()) == 5
    for job in man.jobs:  # the id pass beside the RGB renders, pixel for pixel
        folder = worker.job_dir(man.output, job.name)
        assert _png_size(os.path.join(folder, "instance_ids.png")) == _png_size(
            os.path.join(folder, "render_after.png")) == (160, 100)

    # A second run finds every job done and runs nothing: no log grows.
    logs = {p: os.path.getsize(p) for p in (os.path.join(man.output, "logs", f"{j.name}.log") for j in man.jobs)}
    progress = io.StringIO()
    again = runner.run(man, client=cluster_client, out=progress)
    assert again["counts"] == {"done": 0, "skipped": 4, "failed": 0, "interrupted": 0}
    assert {p: os.path.getsize(p) for p in logs} == logs
    assert "0 done, 0 failed, 4 skipped, 0 remaining of 4" in progress.getvalue()

    # The same job straight through augment.py (default threads, no id pass) gives the same labels.
    job = next(j for j in man.jobs if j.seed == 2)
    direct = tmp_path / "direct.json"
    cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "-P", AUGMENT, "--", *job.options,
           "--seed", "2", "--output", str(tmp_path / "direct.blend"), "--annotations", str(direct)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=ENV)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(os.path.join(worker.job_dir(man.output, job.name), "annotations.json")) as fh:
        batch_doc = json.load(fh)
    direct_doc = json.loads(direct.read_text())
    assert batch_doc["items"] and core.comparable(batch_doc) == core.comparable(direct_doc)
    assert batch_doc["run"]["output"] != direct_doc["run"]["output"]
    # Its paths name the job's folder, not the attempt's, which is gone.
    folder = worker.job_dir(man.output, job.name)
    assert batch_doc["run"]["output"] == os.path.join(folder, "scene.blend")
    assert batch_doc["run"]["instance_pass"] == os.path.join(folder, "instance_ids.png")
    with open(os.path.join(folder, "report.json")) as fh:
        report = json.load(fh)
    assert report["output"] == os.path.join(folder, "scene.blend")
    renders = [os.path.join(folder, f"render_{k}.png") for k in ("after", "before", "regions")]
    assert sorted(report["renders"].values()) == renders

    # The saved .blend carries the ids and the id pass labels each object's own pixels.
    p = subprocess.run([blender, "-b", "--factory-startup", os.path.join(folder, "scene.blend"), "-P",
                        os.path.join(HERE, "instance_pass_check.py"), "--", os.path.join(folder, "instance_ids.png")],
                       capture_output=True, text=True, timeout=120, env=ENV)
    found = json.loads(re.search(r"^RESULT (.*)$", p.stdout, re.M).group(1))
    expected = {e["instance_id"]: e["object"] for e in batch_doc["furniture"] + batch_doc["items"]}
    assert {int(i): o["name"] for i, o in found["objects"].items()} == expected  # pass_index in the .blend
    assert all(o["prop"] == int(i) for i, o in found["objects"].items())  # and the custom property
    assert found["size"] == [160, 100] and found["max_rounding_error"] < 0.01
    seen = {int(i) for i in found["ids"]}
    assert seen <= set(expected)
    assert len(seen & {e["instance_id"] for e in batch_doc["furniture"]}) >= 5
    assert seen & {e["instance_id"] for e in batch_doc["items"]}
    for i, entry in found["ids"].items():
        x0, y0, x1, y1 = entry["bounds"]
        px0, py0, px1, py1 = entry["projected"]
        assert px0 - 1.5 <= x0 and x1 <= px1 + 1.5 and py0 - 1.5 <= y0 and y1 <= py1 + 1.5, (expected[int(i)], entry)


def _running_attempt(man):
    """(job name, its attempt's temporary folder) of a Blender running now, or None."""
    logs = os.path.join(man.output, "logs")
    for name in sorted(os.listdir(logs)) if os.path.isdir(logs) else []:
        with open(os.path.join(logs, name)) as fh:
            text = fh.read()
        m = re.search(r"--output (\S+)/scene\.blend", text)
        if m and "=== exit code" not in text:
            return name[:-4], m.group(1)
    return None


def _processes_with(text):
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                if text.encode() in fh.read():
                    found.append(int(pid))
        except OSError:
            pass
    return found


def test_a_worker_killed_mid_job_loses_nothing(tmp_path, blender, cluster_client):
    man = demo_manifest(tmp_path, blender)
    result = {}
    thread = threading.Thread(target=lambda: result.update(runner.run(man, client=cluster_client, out=io.StringIO())))
    thread.start()
    victim = None
    deadline = time.monotonic() + 120
    while victim is None and time.monotonic() < deadline:
        running = _running_attempt(man)
        if running:
            for address, keys in cluster_client.processing().items():
                if any(k.startswith(f"clutter-{running[0]}-") for k in keys):
                    victim = running, address
        time.sleep(0.1)
    assert victim is not None, "no Blender started"
    (name, attempt_dir), address = victim
    os.kill(cluster_client.run(os.getpid)[address], signal.SIGKILL)
    deadline = time.monotonic() + 10  # its Blender dies with it (PR_SET_PDEATHSIG)
    while _processes_with(attempt_dir) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _processes_with(attempt_dir) == []
    thread.join(timeout=300)
    assert not thread.is_alive()
    assert result["counts"]["done"] == 4, failures(result)
    assert_all_finished(man)
    with open(worker.log_path(man.output, name)) as fh:
        assert fh.read().count("=== attempt") == 2  # the killed attempt, then Dask's rerun elsewhere
    cluster_client.wait_for_workers(2, timeout=60)  # the nanny restarted it


@pytest.fixture(scope="module")
def room_scene(tmp_path_factory, blender):
    """The demo room and its library saved as a plain .blend, as a user's scene would be."""
    path = tmp_path_factory.mktemp("scene") / "room.blend"
    script = ("import sys, bpy; sys.path.insert(0, %r); bpy.ops.wm.read_homefile(use_empty=True); "
              "import clutter_panel; clutter_panel.register(); from clutter_panel import demo; "
              "demo.build(bpy.context.scene); bpy.ops.wm.save_as_mainfile(filepath=%r)") % (
                  os.path.join(REPO, "addon"), str(path))
    p = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr", script],
                       capture_output=True, text=True, timeout=120, env=ENV)
    assert p.returncode == 0 and path.is_file(), p.stdout + p.stderr
    return path


def test_the_first_look_finds_cycles_and_each_scenes_collections(tmp_path, blender, room_scene):
    """This Blender renders with Cycles, so a Cycles batch is not refused here."""
    missing = str(tmp_path / "missing.blend")
    found = probe.look(blender, [str(room_scene), missing])
    assert found["cycles"] is True
    assert "Clutter Library" in found["collections"][str(room_scene)] and found["collections"][missing] is None


def test_on_a_cluster_the_first_look_is_taken_by_a_worker(tmp_path, cluster_client):
    """The workers' Blender is the one that renders: a cluster whose Blender lacks Cycles is refused
    before any job, though the submitting machine's has it (the stand-in, without Cycles only when
    a Dask worker process runs it)."""
    no_cycles = tmp_path / "blender"
    no_cycles.write_text("#!/bin/sh\ngrep -q spawn_main /proc/$PPID/cmdline && export FAKE_BLENDER_CYCLES=0\n"
                         f"exec {FAKE_BLENDER} \"$@\"\n")
    no_cycles.chmod(0o755)
    man = demo_manifest(tmp_path, str(no_cycles))
    with pytest.raises(runner.BatchError, match="blender.* has no Cycles"):
        runner.run(man, client=cluster_client, out=io.StringIO())
    assert os.listdir(os.path.join(man.output, "jobs")) == []


def test_a_missing_scene_fails_while_the_others_finish(tmp_path, blender, room_scene):
    """Through scripts/batch.sh with its own LocalCluster of 2 workers; exit code 1 for the failures."""
    (tmp_path / "batch.toml").write_text(f"""
output = "out"
scenes = [{json.dumps(str(room_scene))}, "missing.blend"]
library = "Clutter Library"
count = 3
seeds = [0, 1]
blender = {json.dumps(blender)}
[settings]
furniture = "Furniture"
""")
    p = subprocess.run([os.path.join(REPO, "scripts", "batch.sh"), "batch.toml", "--workers", "2"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=600, env=ENV)
    assert p.returncode == 1, p.stdout + p.stderr
    doc = json.loads((tmp_path / "out" / "summary.json").read_text())
    outcomes = {(os.path.basename(r["scene"]), r["seed"]): r["outcome"] for r in doc["jobs"]}
    assert outcomes == {("room.blend", 0): "done", ("room.blend", 1): "done",
                        ("missing.blend", 0): "failed", ("missing.blend", 1): "failed"}
    for r in doc["jobs"]:
        if r["outcome"] == "failed":
            assert "scene not found" in r["error"] and "missing.blend" in r["log_tail"]
            assert f"FAILED {r['name']}: scene not found" in p.stderr
    assert "2 done, 2 failed, 0 skipped, 0 remaining of 4" in p.stderr
    ann = json.loads((tmp_path / "out" / "jobs" / doc["jobs"][-1]["name"] / "annotations.json").read_text())
    assert ann["scene"] == "room.blend" and {f["object"] for f in ann["furniture"]} >= {"desk", "sofa", "bookcase"}
    assert all(i["source"]["object"] and i["class_path"] for i in ann["items"])


def test_an_existing_cluster_named_by_scheduler(tmp_path, blender):
    """dask-scheduler and a dask-worker on loopback, as on a cluster; the worker has no copy of the
    batch package on its path, so the tasks must bring their code."""
    import importlib.util

    from distributed import Client

    env = {k: v for k, v in ENV.items() if k != "PYTHONPATH"}
    info = tmp_path / "scheduler.json"
    procs = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(info)], cwd=tmp_path, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not info.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        procs.append(subprocess.Popen(["dask-worker", "--scheduler-file", str(info), "--nthreads", "1",
                                       "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                      cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        address = json.loads(info.read_text())["address"]
        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=60)
            assert list(client.run(importlib.util.find_spec, "clutter_batch").values()) == [None]
        (tmp_path / "batch.json").write_text(json.dumps({
            "output": "out", "scenes": ["@demo"], "seeds": [5, 6], "count": 3, "blender": blender}))
        p = subprocess.run([os.path.join(REPO, "scripts", "batch.sh"), "batch.json", "--scheduler", address],
                           cwd=tmp_path, capture_output=True, text=True, timeout=300, env=ENV)
        assert p.returncode == 0, p.stdout + p.stderr
        doc = json.loads((tmp_path / "out" / "summary.json").read_text())
        assert doc["counts"]["done"] == 2 and doc["scheduler"] == address
        assert "2 done, 0 failed, 0 skipped, 0 remaining of 2" in p.stderr
    finally:
        for proc in reversed(procs):
            proc.terminate()
            proc.wait(timeout=30)
