"""scripts/batch.sh without Blender running: --dry-run lists the jobs and runs none, and bad
arguments or manifests exit 2 with a message."""

from __future__ import annotations

import os
import subprocess

from conftest import REPO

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
