"""The progress line (done, failed, remaining, rate, ETA) and the summary files."""

from __future__ import annotations

import csv
import io
import json

import pytest

from clutter_batch import manifest, runner, summary


def test_progress_line_counts_and_eta():
    assert runner.progress_line(0, 0, 2, 10, 0.0) == "batch: 0 done, 0 failed, 2 skipped, 8 remaining of 10 | ETA --"
    # 4 finished in 60 s: 4 jobs/min, so the 4 remaining need a minute.
    assert runner.progress_line(3, 1, 2, 10, 60.0) == (
        "batch: 3 done, 1 failed, 2 skipped, 4 remaining of 10 | 4.0 jobs/min | ETA 1m00s")
    assert runner.progress_line(8, 0, 2, 10, 7300.0).endswith("| took 2h01m")
    assert runner.progress_line(0, 0, 5, 5, 0.0) == "batch: 0 done, 0 failed, 5 skipped, 0 remaining of 5"


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_rewrites_one_line_on_a_terminal_and_prints_changes_elsewhere():
    tty = Tty()
    p = runner.Progress(tty, 3, 0)
    p.show(0, 0)
    p.show(1, 0)
    p.show(2, 1, final=True)
    text = tty.getvalue()
    assert text.count("\n") == 1 and text.count("\r") == 3 and text.endswith("\n")
    log = io.StringIO()
    p = runner.Progress(log, 3, 0)
    for done in (0, 0, 1, 1, 3):
        p.show(done, 0)
    p.show(3, 0, final=True)
    shown = [line.split(",")[0] for line in log.getvalue().splitlines()]
    assert shown == ["batch: 0 done", "batch: 1 done", "batch: 3 done"]


def test_summary_lists_every_job(tmp_path):
    rows = [
        {"name": "b", "outcome": "failed", "scene": "/s/b.blend", "seed": 1, "settings_hash": "h", "placed": None,
         "rejected": None, "seconds": 2.0, "attempts": 2, "host": "n1", "folder": "f", "log": "l",
         "error": "Blender exited with code 1", "log_tail": "Traceback"},
        {"name": "a", "outcome": "done", "scene": "@demo", "seed": 0, "settings_hash": "h", "placed": 5,
         "rejected": 1, "seconds": 3.5, "attempts": 1, "host": "n2", "folder": "f", "log": "l", "error": ""},
        {"name": "c", "outcome": "skipped", "scene": "@demo", "seed": 2, "settings_hash": "h", "placed": 4,
         "rejected": 0, "seconds": 3.0, "attempts": 1, "host": "n2", "folder": "f", "log": "l", "error": ""},
    ]
    paths = summary.write(str(tmp_path), rows, {"manifest": "m.toml"})
    with open(paths["json"]) as fh:
        doc = json.load(fh)
    assert doc["counts"] == {"done": 1, "skipped": 1, "failed": 1, "interrupted": 0}
    assert [r["name"] for r in doc["jobs"]] == ["a", "b", "c"] and doc["jobs"][1]["log_tail"] == "Traceback"
    with open(paths["csv"], newline="") as fh:
        table = list(csv.DictReader(fh))
    assert [(r["name"], r["outcome"], r["placed"], r["rejected"]) for r in table] == [
        ("a", "done", "5", "1"), ("b", "failed", "", ""), ("c", "skipped", "4", "0")]
    assert table[1]["error"] == "Blender exited with code 1" and list(table[0]) == summary.COLUMNS


def test_one_batch_at_a_time_on_an_output_folder(tmp_path):
    lock = runner._lock(str(tmp_path))
    with pytest.raises(runner.BatchError, match="another batch is running on"):
        runner._lock(str(tmp_path))
    lock.close()
    runner._lock(str(tmp_path)).close()


def test_a_stop_ends_only_the_batch_it_stopped(tmp_path, monkeypatch):
    man = manifest.from_dict({"output": "o", "scenes": ["@demo"], "seeds": [0], "count": 4}, str(tmp_path))
    monkeypatch.setattr(runner, "_run_locked", lambda *args: runner._ctrl_c(0))  # whether it was stopped
    runner.stop()
    assert runner.run(man, client=object()) is True
    assert runner.run(man, client=object()) is False
