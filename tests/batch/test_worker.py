"""One job on a worker, with a fake Blender (fake_blender.py) so each case takes a fraction of a
second: a finished job is one renamed folder, a failed attempt leaves nothing in its place, retries,
the time limit, the log and its tail, and what counts as a finished job."""

from __future__ import annotations

import json
import os

import pytest
from conftest import FAKE_BLENDER

from clutter_batch import worker


def make_job(name="room_s1_abc", scene=None, images=False, ids=True):
    return {"name": name, "scene": scene, "seed": 1, "settings_hash": "abc", "options": ["--count", "3"],
            "render_images": images, "instance_pass": ids}


def make_run(tmp_path, retries=1, timeout=30.0):
    return {"output": str(tmp_path / "out"), "blender": FAKE_BLENDER, "augment": "augment.py",
            "timeout": timeout, "retries": retries, "threads": 1}


@pytest.fixture
def mode(monkeypatch, tmp_path):
    def set_mode(m):
        monkeypatch.setenv("FAKE_BLENDER_MODE", m)
        state = tmp_path / "state"
        state.mkdir(exist_ok=True)
        monkeypatch.setenv("FAKE_BLENDER_STATE", str(state))
    return set_mode


def test_a_finished_job_is_its_named_folder(tmp_path, mode):
    mode("ok")
    job, run = make_job(images=True), make_run(tmp_path)
    row = worker.run_job(job, run)
    assert row["outcome"] == "done" and row["attempts"] == 1 and row["placed"] == 2 and row["rejected"] == 1
    folder = tmp_path / "out" / "jobs" / job["name"]
    assert sorted(os.listdir(folder)) == sorted(worker.expected_files(job) + [worker.RECORD])
    assert worker.finished(str(folder), job)["placed"] == 2
    assert worker.temp_dirs(run["output"]) == []
    log = (tmp_path / "out" / "logs" / f"{job['name']}.log").read_text()
    assert "=== attempt 1" in log and "fake blender" in log and "--seed 1" in log and "=== exit code 0" in log
    # Run again (Dask may run a task twice): it is found done and left alone.
    stamp = os.stat(folder / "scene.blend").st_mtime_ns
    assert worker.run_job(job, run)["outcome"] == "skipped"
    assert os.stat(folder / "scene.blend").st_mtime_ns == stamp


def _strings(value):
    if isinstance(value, dict):
        return [s for v in value.values() for s in _strings(v)]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    return [value] if isinstance(value, str) else []


def test_the_labels_name_the_final_files(tmp_path, mode):
    """augment.py wrote into the attempt's folder; once renamed, the JSON names the job's own."""
    mode("ok")
    job = make_job(images=True)
    worker.run_job(job, make_run(tmp_path))
    folder = tmp_path / "out" / "jobs" / job["name"]
    report = json.loads((folder / "report.json").read_text())
    labels = json.loads((folder / "annotations.json").read_text())
    assert labels["run"] == {"output": str(folder / "scene.blend"), "instance_pass": str(folder / "instance_ids.png")}
    assert report["output"] == str(folder / "scene.blend")
    assert report["renders"]["after"] == str(folder / "render_after.png")
    paths = [s for s in _strings(report) + _strings(labels) if s.startswith("/")]
    assert len(paths) == 6 and all(os.path.isfile(p) for p in paths)
    assert worker.finished(str(folder), job) is not None  # the sizes recorded are the rewritten files'


def test_a_failing_attempt_is_retried(tmp_path, mode):
    mode("fail-once")
    row = worker.run_job(make_job(), make_run(tmp_path, retries=1))
    assert row["outcome"] == "done" and row["attempts"] == 2
    log = (tmp_path / "out" / "logs" / "room_s1_abc.log").read_text()
    assert "attempt 1 failed: Blender exited with code 1" in log and "=== attempt 2" in log


def test_a_job_that_keeps_failing_is_recorded_with_its_log_tail(tmp_path, mode):
    mode("fail")
    row = worker.run_job(make_job(), make_run(tmp_path, retries=2))
    assert row["outcome"] == "failed" and row["attempts"] == 3
    assert row["error"] == "Blender exited with code 1"
    assert "this job always fails" in row["log_tail"] and "attempt 3 failed" in row["log_tail"]
    assert not (tmp_path / "out" / "jobs" / "room_s1_abc").exists()
    assert worker.temp_dirs(str(tmp_path / "out")) == []


def test_bad_arguments_are_not_retried(tmp_path, mode):
    mode("usage")
    row = worker.run_job(make_job(), make_run(tmp_path, retries=3))
    assert row["outcome"] == "failed" and row["attempts"] == 1 and "code 2" in row["error"]


def test_the_time_limit_kills_blender(tmp_path, mode):
    mode("hang")
    row = worker.run_job(make_job(), make_run(tmp_path, retries=0, timeout=1.0))
    assert row["outcome"] == "failed" and "time limit of 1 s" in row["error"]
    assert row["seconds"] < 20
    assert "killed: over the time limit" in row["log_tail"]


def test_exit_0_without_every_output_is_a_failure(tmp_path, mode):
    mode("partial")
    row = worker.run_job(make_job(), make_run(tmp_path, retries=0))
    assert row["outcome"] == "failed" and "wrote no annotations.json" in row["error"]
    assert not (tmp_path / "out" / "jobs" / "room_s1_abc").exists()


def test_a_missing_scene_fails_at_once(tmp_path, mode):
    mode("ok")
    row = worker.run_job(make_job(scene=str(tmp_path / "gone.blend")), make_run(tmp_path, retries=3))
    assert row["outcome"] == "failed" and row["attempts"] == 1
    assert row["error"].startswith("scene not found on ") and "gone.blend" in row["error"]


def test_what_counts_as_finished(tmp_path, mode):
    mode("ok")
    job, run = make_job(), make_run(tmp_path)
    worker.run_job(job, run)
    folder = tmp_path / "out" / "jobs" / job["name"]
    assert worker.finished(str(folder), job) is not None
    assert worker.finished(str(folder), dict(job, settings_hash="other")) is None
    assert worker.finished(str(folder), dict(job, render_images=True)) is None  # renders asked, none there
    with open(folder / "scene.blend", "ab") as fh:  # a file that changed after the job finished
        fh.write(b"x")
    assert worker.finished(str(folder), job) is None
    # A broken folder of that name is replaced by the next run.
    row = worker.run_job(job, run)
    assert row["outcome"] == "done" and worker.finished(str(folder), job) is not None
    (folder / worker.RECORD).write_text("{not json")
    assert worker.finished(str(folder), job) is None
    record = json.loads(json.dumps({"name": job["name"]}))
    (folder / worker.RECORD).write_text(json.dumps(record))
    assert worker.finished(str(folder), job) is None


def test_command_line(tmp_path):
    job = make_job(scene="/scenes/room.blend", images=True)
    cmd = worker.command(job, make_run(tmp_path), "/o/jobs/.x.tmp-1")
    assert cmd[:4] == [FAKE_BLENDER, "-b", "--factory-startup", "/scenes/room.blend"]
    assert cmd[cmd.index("-P") + 1] == "augment.py" and cmd[cmd.index("-P") + 2] == "--"
    for opt, value in (("--seed", "1"), ("--threads", "1"), ("--output", "/o/jobs/.x.tmp-1/scene.blend"),
                       ("--annotations", "/o/jobs/.x.tmp-1/annotations.json"),
                       ("--instance-pass", "/o/jobs/.x.tmp-1/instance_ids.png"),
                       ("--render", "/o/jobs/.x.tmp-1/render.png")):
        assert cmd[cmd.index(opt) + 1] == value
