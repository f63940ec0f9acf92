"""scripts/batch.sh without Blender running: --dry-run lists the jobs and runs none, and bad
arguments or manifests exit 2 with a message."""

from __future__ import annotations

import glob
import json
import os
import re
import signal
import subprocess
import time

import pytest
from conftest import FAKE_BLENDER, REPO

from clutter_batch import summary

BATCH = os.path.join(REPO, "scripts", "batch.sh")


def run(*args, cwd):
    return subprocess.run([BATCH, *args], cwd=cwd, capture_output=True, text=True, timeout=60)


def test_dry_run_lists_jobs_and_runs_nothing(tmp_path):
    (tmp_path / "b.toml").write_text('output = "out"\nscenes = ["@demo"]\nseeds = [3, 4]\ncount = 2\n')
    p = run("b.toml", "--dry-run", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("todo  demo_s3_") and "scene=@demo seed=3" in lines[0]
    assert "-P " in lines[1] and "--seed 3" in lines[1] and "--count 2" in lines[1] and "/out/jobs/demo_s3_" in lines[1]
    assert lines[-1] == f"2 jobs, 2 to run, 0 done, output {tmp_path / 'out'}"
    assert not (tmp_path / "out").exists()


def test_bad_input_exits_2(tmp_path):
    (tmp_path / "b.toml").write_text('output = "out"\nscenes = ["@demo"]\nseeds = [1]\n[settings]\nphi = "steep"\n')
    p = run("b.toml", cwd=tmp_path)
    assert p.returncode == 2 and "settings[0]: argument --phi-degrees: invalid float value: 'steep'" in p.stderr
    p = run("none.toml", cwd=tmp_path)
    assert p.returncode == 2 and "none.toml" in p.stderr
    p = run("b.toml", "--workers", "0", cwd=tmp_path)
    assert p.returncode == 2 and "--workers must be at least 1" in p.stderr
    (tmp_path / "c.toml").write_text('output = "out"\nscenes = ["@demo"]\nseeds = [1]\nblender = "no-such-blender"\n')
    p = run("c.toml", cwd=tmp_path)
    assert p.returncode == 2 and "Blender not found: 'no-such-blender'" in p.stderr


def test_a_scheduler_that_does_not_answer_exits_2(tmp_path):
    (tmp_path / "b.toml").write_text('output = "out"\nscenes = ["@demo"]\nseeds = [1]\n')
    env = dict(os.environ, DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT="2s")
    p = subprocess.run([BATCH, "b.toml", "--scheduler", "tcp://127.0.0.1:1"], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "cannot reach the Dask scheduler tcp://127.0.0.1:1" in p.stderr


@pytest.fixture
def read_only(tmp_path):
    """A folder nothing can be written to, even by root (who ignores the mode bits)."""
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    immutable = os.geteuid() == 0
    if immutable and subprocess.run(["chattr", "+i", str(folder)], capture_output=True).returncode:
        pytest.skip("root, and no chattr +i here to make a folder read-only")
    yield folder
    if immutable:
        subprocess.run(["chattr", "-i", str(folder)], check=True)
    folder.chmod(0o755)


FAKE = f'blender = "{FAKE_BLENDER}"\n'
DEMO = 'scenes = ["@demo"]\nseeds = [1]\n' + FAKE


@pytest.mark.parametrize("toml, env, message", [
    (f'scenes = ["@demo"]\nseeds = [2, -1]\n{FAKE}', {}, "seed must be a whole number in [0, 2147483647], got -1"),
    (f"{DEMO}threads = 100000\n", {}, "threads must be a whole number in "),
    (f"{DEMO}count = 2000000\n", {}, "count must be a whole number in "),
    (f'scenes = ["@demo"]\nseeds = {{start = 0, stop = 1000000000000}}\n{FAKE}', {}, "seeds is more than a batch runs"),
    (f"{DEMO}timeout = nan\n", {}, "timeout must be a finite number"),
    (f"{DEMO}timeout = inf\n", {}, "timeout must be a finite number"),
    (f'{DEMO}library = "no-such-models"\n', {}, "library: no folder 'no-such-models'"),
    (f'scenes = ["room.blend"]\nseeds = [1]\nlibrary = "Clutter Library"\n{FAKE}',
     {"FAKE_BLENDER_COLLECTIONS": "Furniture"},
     "library 'Clutter Library' is neither a folder nor a collection in 1 of 1"),
    (f'{DEMO}[render]\nengine = "cycles"\nimages = true\n', {"FAKE_BLENDER_CYCLES": "0"}, "has no Cycles"),
    (f"{DEMO}[render]\ninstance_pass = true\n", {"FAKE_BLENDER_CYCLES": "0"}, "has no Cycles"),
    (f'{DEMO}output = "ro"\n', {}, "cannot write to the output folder"),
], ids=["negative-seed", "threads", "count", "huge-seed-range", "timeout-nan", "timeout-inf", "demo-no-library",
        "scene-lacks-collection", "no-cycles-engine", "no-cycles-instance-pass", "read-only-output"])
def test_what_would_fail_every_job_is_refused_first(tmp_path, read_only, toml, env, message):
    """Exit 2, one line, nothing run and nothing written."""
    (tmp_path / "room.blend").write_bytes(b"BLENDER")
    if "output" not in toml:
        toml = 'output = "out"\n' + toml
    (tmp_path / "b.toml").write_text(toml)
    p = subprocess.run([BATCH, "b.toml"], cwd=tmp_path, env=dict(os.environ, **env), capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and p.stdout == "", p.stdout + p.stderr
    assert p.stderr.startswith("batch: error: ") and message in p.stderr, p.stderr
    assert not (tmp_path / "out").exists() and os.listdir(read_only) == []


def test_ctrl_c_stops_cleanly_and_keeps_what_finished(tmp_path):
    """Ctrl-C as a terminal sends it, to the whole foreground process group, just after one job
    finished while the other runs: exit 130, no traceback, the finished job done."""
    (tmp_path / "b.toml").write_text(f'output = "out"\nscenes = ["@demo"]\nseeds = [0, 1]\nretries = 0\n{FAKE}')

    def as_a_terminal_starts_it():  # a shell's background job would ignore SIGINT
        signal.signal(signal.SIGINT, signal.SIG_DFL)

    p = subprocess.Popen([BATCH, "b.toml", "--workers", "2"], cwd=tmp_path, start_new_session=True,
                         env=dict(os.environ, FAKE_BLENDER_MODE="hang-odd"), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, preexec_fn=as_a_terminal_starts_it)
    deadline = time.monotonic() + 60
    while not glob.glob(str(tmp_path / "out" / "jobs" / "demo_s0_*")) and time.monotonic() < deadline:
        time.sleep(0.01)
    finished = bool(glob.glob(str(tmp_path / "out" / "jobs" / "demo_s0_*")))
    os.killpg(p.pid, signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert finished, "job 0 did not finish within 60 s"
    assert p.returncode == 130 and "Traceback" not in err, err
    assert all(line.startswith("batch: ") for line in err.splitlines()), err
    doc = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert {r["seed"]: r["outcome"] for r in doc["jobs"]} == {0: "done", 1: "interrupted"}
    assert doc["counts"]["done"] == 1 and doc["counts"]["interrupted"] == 1


def test_the_readme_lists_the_outcomes_the_summary_records():
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as fh:
        text = fh.read()
    listed = re.search(r"list every job: outcome \(([^)]*)\)", text).group(1)
    assert tuple(re.findall(r"`(\w+)`", listed)) == summary.OUTCOMES
