"""One job, run wherever Dask puts it: ``blender -b scene -P augment.py -- ...`` in a subprocess.

Standard library only, and shipped to the workers by value (see runner), so a cluster's workers
need Blender and the repository's augment.py but not this package.

A job writes into ``jobs/.NAME.tmp-XXXX`` and, once Blender has exited 0 and every output checks
out, writes ``job.json`` there and renames the folder to ``jobs/NAME``. A folder named after its
job therefore always holds a finished job; a killed or timed-out attempt leaves only a temporary
folder, which the next attempt ignores and the runner removes.
"""

from __future__ import annotations

import ctypes
import json
import os
import shutil
import signal
import socket
import subprocess
import time
import uuid
from typing import Any, Dict, List, Optional

RECORD = "job.json"
TMP_MARK = ".tmp-"
FILES = {"blend": "scene.blend", "report": "report.json", "annotations": "annotations.json"}
RENDER = "render.png"  # augment.py adds _before, _regions and _after
INSTANCE_PASS = "instance_ids.png"
LOG_TAIL_LINES = 30
EXIT_USAGE = 2  # augment.py's bad-arguments code: trying again cannot help


def _die_with_parent():
    """A preexec function that has the child killed when the worker process dies (Linux), so no
    Blender runs on after its worker; looked up before the fork, so the child only calls it."""
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        return None
    return lambda: prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def job_dir(output: str, name: str) -> str:
    return os.path.join(output, "jobs", name)


def log_path(output: str, name: str) -> str:
    return os.path.join(output, "logs", name + ".log")


def temp_dirs(output: str, name: Optional[str] = None) -> List[str]:
    """Temporary folders of attempts that never finished (of one job, or of all)."""
    root = os.path.join(output, "jobs")
    if not os.path.isdir(root):
        return []
    prefix = f".{name}{TMP_MARK}" if name else "."
    return sorted(os.path.join(root, e) for e in os.listdir(root) if e.startswith(prefix) and TMP_MARK in e)


def expected_files(job: Dict[str, Any]) -> List[str]:
    files = list(FILES.values())
    if job["render_images"]:
        files += [RENDER[:-4] + f"_{k}.png" for k in ("before", "regions", "after")]
    if job["instance_pass"]:
        files.append(INSTANCE_PASS)
    return files


def finished(folder: str, job: Dict[str, Any]) -> Optional[Dict[str, Any]]:
    """The job's record if ``folder`` holds this job done (record valid, every file of the size
    it recorded), else None."""
    try:
        with open(os.path.join(folder, RECORD), "r", encoding="utf-8") as fh:
            record = json.load(fh)
        if (record.get("name") != job["name"] or record.get("settings_hash") != job["settings_hash"]
                or record.get("outcome") != "done"):
            return None
        files = record["files"]
        if sorted(files) != sorted(expected_files(job)):
            return None
        for rel, size in files.items():
            if os.path.getsize(os.path.join(folder, rel)) != size:
                return None
        return record
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def command(job: Dict[str, Any], run: Dict[str, Any], folder: str) -> List[str]:
    cmd = [run["blender"], "-b", "--factory-startup"]
    if job["scene"]:
        cmd.append(job["scene"])
    cmd += ["--python-exit-code", "1", "-P", run["augment"], "--", *job["options"],
            "--seed", str(job["seed"]), "--threads", str(run["threads"])]
    for opt, key in (("--output", "blend"), ("--report", "report"), ("--annotations", "annotations")):
        cmd += [opt, os.path.join(folder, FILES[key])]
    if job["render_images"]:
        cmd += ["--render", os.path.join(folder, RENDER)]
    if job["instance_pass"]:
        cmd += ["--instance-pass", os.path.join(folder, INSTANCE_PASS)]
    return cmd


def log_tail(path: str, lines: int = LOG_TAIL_LINES) -> str:
    try:
        with open(path, "rb") as fh:
            fh.seek(max(0, os.path.getsize(path) - 64 * 1024))
            text = fh.read().decode("utf-8", "replace")
    except OSError:
        return ""
    return "\n".join(text.splitlines()[-lines:])


def _check_outputs(folder: str, job: Dict[str, Any]) -> Dict[str, Any]:
    """What the report says, once every expected output is there and readable; raises otherwise."""
    for rel in expected_files(job):
        if not os.path.isfile(os.path.join(folder, rel)):
            raise RuntimeError(f"Blender exited 0 but wrote no {rel}")
    with open(os.path.join(folder, FILES["blend"]), "rb") as fh:
        if fh.read(7) != b"BLENDER":
            raise RuntimeError("scene.blend is not a .blend file")
    with open(os.path.join(folder, FILES["report"]), "r", encoding="utf-8") as fh:
        report = json.load(fh)
    with open(os.path.join(folder, FILES["annotations"]), "r", encoding="utf-8") as fh:
        annotations = json.load(fh)
    if len(annotations.get("items", ())) != len(report["placed"]):
        raise RuntimeError("annotations.json and report.json disagree on the items placed")
    return report


def _attempt(job, run, folder, log, attempt) -> Dict[str, Any]:
    """One Blender run into ``folder``; returns the report, raises with the reason on failure."""
    os.makedirs(folder)
    cmd = command(job, run, folder)
    with open(log, "a", encoding="utf-8") as fh:
        fh.write(f"=== attempt {attempt} on {socket.gethostname()} pid {os.getpid()} at "
                 f"{time.strftime('%Y-%m-%d %H:%M:%S')}\n$ {' '.join(cmd)}\n")
        fh.flush()
        proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=fh, stderr=subprocess.STDOUT,
                                start_new_session=True, preexec_fn=_die_with_parent())
        try:
            code = proc.wait(timeout=run["timeout"])
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            fh.write(f"=== killed: over the time limit of {run['timeout']:g} s\n")
            raise TimeoutError(f"over the time limit of {run['timeout']:g} s")
        fh.write(f"=== exit code {code}\n")
    if code != 0:
        raise _ExitError(code)
    return _check_outputs(folder, job)


def _moved(value: Any, tmp: str, final: str) -> Any:
    """``value`` with every path inside the folder ``tmp`` named inside ``final`` instead."""
    if isinstance(value, str):
        return final + value[len(tmp):] if value == tmp or value.startswith(tmp + os.sep) else value
    if isinstance(value, dict):
        return {k: _moved(v, tmp, final) for k, v in value.items()}
    if isinstance(value, list):
        return [_moved(v, tmp, final) for v in value]
    return value


def _name_final_files(tmp: str, final: str) -> None:
    """augment.py records where it wrote (report: output, renders; annotations: run); it wrote into
    the attempt's folder, which the rename makes disappear, so point those paths at the job's own."""
    tmp, final = os.path.abspath(tmp), os.path.abspath(final)  # augment.py writes absolute paths
    for rel in (FILES["report"], FILES["annotations"]):
        path = os.path.join(tmp, rel)
        with open(path, "r", encoding="utf-8") as fh:
            doc = json.load(fh)
        moved = _moved(doc, tmp, final)
        if moved != doc:
            with open(path + TMP_MARK, "w", encoding="utf-8") as fh:
                json.dump(moved, fh, indent=1)
            os.replace(path + TMP_MARK, path)


class _ExitError(RuntimeError):
    def __init__(self, code: int):
        super().__init__(f"Blender exited with code {code}")
        self.code = code


def _publish(tmp: str, final: str, job: Dict[str, Any]) -> None:
    """Rename the finished temporary folder to the job's name. A folder already there that is
    not this job done (an older, broken one) is moved aside first; one that is done wins."""
    if os.path.exists(final):
        if finished(final, job) is not None:
            shutil.rmtree(tmp, ignore_errors=True)
            return
        aside = os.path.join(os.path.dirname(final), f".{job['name']}{TMP_MARK}stale-{uuid.uuid4().hex[:8]}")
        os.rename(final, aside)
        shutil.rmtree(aside, ignore_errors=True)
    try:
        os.rename(tmp, final)
    except OSError:  # another run of the same job renamed first
        if finished(final, job) is None:
            raise
        shutil.rmtree(tmp, ignore_errors=True)


def run_job(job: Dict[str, Any], run: Dict[str, Any]) -> Dict[str, Any]:
    """Run one job with its retries; never raises for the job's own failure: returns its row."""
    output = run["output"]
    final = job_dir(output, job["name"])
    log = log_path(output, job["name"])
    os.makedirs(os.path.dirname(log), exist_ok=True)
    os.makedirs(os.path.dirname(final), exist_ok=True)
    row = {"name": job["name"], "scene": job["scene"], "seed": job["seed"], "settings_hash": job["settings_hash"],
           "folder": final, "log": log, "host": socket.gethostname()}
    done = finished(final, job)
    if done is not None:  # a duplicate run of this task: the other one finished it
        return dict(row, outcome="skipped", placed=done["placed"], rejected=done["rejected"],
                    seconds=done["seconds"], attempts=done["attempts"], error="")
    t0 = time.monotonic()
    error = ""
    attempts = 0
    while attempts <= run["retries"]:
        attempts += 1
        if job["scene"] and not os.path.isfile(job["scene"]):
            error = f"scene not found on {socket.gethostname()}: {job['scene']}"
            with open(log, "a", encoding="utf-8") as fh:
                fh.write(f"=== attempt {attempts}: {error}\n")
            break  # no retry can find it
        tmp = os.path.join(os.path.dirname(final), f".{job['name']}{TMP_MARK}{uuid.uuid4().hex[:8]}")
        try:
            report = _attempt(job, run, tmp, log, attempts)
            _name_final_files(tmp, final)
            seconds = time.monotonic() - t0
            files = {rel: os.path.getsize(os.path.join(tmp, rel)) for rel in expected_files(job)}
            record = dict(row, outcome="done", placed=len(report["placed"]), rejected=len(report["rejected"]),
                          seconds=seconds, attempts=attempts, error="", files=files, options=job["options"],
                          summary=report.get("summary", ""))
            with open(os.path.join(tmp, RECORD), "w", encoding="utf-8") as fh:
                json.dump(record, fh, indent=1)
            _publish(tmp, final, job)
            record.pop("files")
            record.pop("options")
            return record
        except (OSError, ValueError, RuntimeError, KeyError) as exc:  # TimeoutError is an OSError
            error = str(exc) or type(exc).__name__
            shutil.rmtree(tmp, ignore_errors=True)
            with open(log, "a", encoding="utf-8") as fh:
                fh.write(f"=== attempt {attempts} failed: {error}\n")
            if isinstance(exc, _ExitError) and exc.code == EXIT_USAGE:
                break
    return dict(row, outcome="failed", placed=None, rejected=None, seconds=time.monotonic() - t0,
                attempts=attempts, error=error, log_tail=log_tail(log))
