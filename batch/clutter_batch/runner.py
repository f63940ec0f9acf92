"""Drive a batch on Dask distributed: skip what is done, run the rest, show progress, summarise.

By default a LocalCluster on the loopback interface with one single-threaded worker process per
core (each job is one Blender, which gets ``threads`` threads); ``scheduler`` names an existing
cluster instead. Dask reruns the task of a worker that dies, and the worker module makes a rerun
safe (see worker).
"""

from __future__ import annotations

import fcntl
import logging
import os
import shutil
import sys
import tempfile
import threading
import time
from typing import Any, Dict, List, Optional, TextIO

from . import manifest as manifest_mod
from . import probe, summary, worker

POLL_SECONDS = 0.5


class BatchError(RuntimeError):
    """A batch that cannot start (its output is locked, Blender is missing, ...)."""


def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


def progress_line(done: int, failed: int, skipped: int, total: int, elapsed: float) -> str:
    """One line: how many jobs are done, failed, skipped and remaining, the rate and the ETA."""
    finished = done + failed
    remaining = total - finished - skipped
    text = f"batch: {done} done, {failed} failed, {skipped} skipped, {remaining} remaining of {total}"
    if finished and elapsed > 0:
        rate = finished / elapsed
        text += f" | {rate * 60:.1f} jobs/min"
        text += f" | ETA {_duration(remaining / rate)}" if remaining else f" | took {_duration(elapsed)}"
    elif remaining:
        text += " | ETA --"
    return text


class Progress:
    """Rewrites one line on a terminal; elsewhere (a log) prints a line when the counts change."""

    def __init__(self, stream: TextIO, total: int, skipped: int):
        self.stream, self.total, self.skipped = stream, total, skipped
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.t0 = time.monotonic()
        self.last = None

    def show(self, done: int, failed: int, final: bool = False) -> None:
        line = progress_line(done, failed, self.skipped, self.total, time.monotonic() - self.t0)
        if self.tty:
            self.stream.write("\r" + line.ljust(len(self.last or "")) + ("\n" if final else ""))
        elif (done, failed) != self.last or (final and self.last is None):
            self.stream.write(line + "\n")
        self.last = line if self.tty else (done, failed)
        self.stream.flush()


def run_settings(man: manifest_mod.Manifest) -> Dict[str, Any]:
    """What every job of the batch shares, as the worker reads it."""
    return {"output": man.output, "blender": man.blender, "augment": man.augment, "timeout": man.timeout,
            "retries": man.retries, "threads": man.threads}


def _lock(output: str):
    """Lock the output folder, once it and the folders the jobs write to take files."""
    try:
        fh = None
        for folder in (output, os.path.join(output, "jobs"), os.path.join(output, "logs")):
            os.makedirs(folder, exist_ok=True)
            tempfile.TemporaryFile(dir=folder).close()  # writable, whatever the mode bits say to root
        fh = open(os.path.join(output, ".batch.lock"), "w")
    except OSError as exc:
        raise BatchError(f"cannot write to the output folder {output}: {exc.strerror or exc}") from exc
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        raise BatchError(f"another batch is running on {output}")
    return fh


def _remove_temporaries(output: str) -> int:
    found = worker.temp_dirs(output)
    for d in found:
        shutil.rmtree(d, ignore_errors=True)
    return len(found)


def _recorded_row(job: manifest_mod.Job, record: Dict[str, Any], output: str, outcome: str) -> Dict[str, Any]:
    """The row of a job found done on disk: before the run (skipped), or when it was stopped (done)."""
    row = {k: record.get(k) for k in summary.COLUMNS}
    row.update(outcome=outcome, folder=worker.job_dir(output, job.name), error="")
    return row


_STOP = threading.Event()


def stop(*_signal) -> None:
    """Stop the running batch as Ctrl-C does; the command makes it its SIGINT handler (cli), so that
    Ctrl-C is taken at one safe point (_ctrl_c), never raised inside Dask. In-process callers that
    leave SIGINT alone get a KeyboardInterrupt, which stops the batch the same way."""
    _STOP.set()


def _ctrl_c(wait: float) -> bool:
    """Whether the batch was asked to stop, waiting up to ``wait`` seconds."""
    return _STOP.wait(wait)


def _lost_row(job: manifest_mod.Job, output: str, exc: BaseException) -> Dict[str, Any]:
    """The row of a task Dask itself gave up on (its workers kept dying, or it was cancelled)."""
    log = worker.log_path(output, job.name)
    return {"name": job.name, "scene": job.scene, "seed": job.seed, "settings_hash": job.settings_hash,
            "outcome": "failed", "placed": None, "rejected": None, "seconds": None, "attempts": None,
            "host": None, "folder": worker.job_dir(output, job.name), "log": log,
            "error": f"{type(exc).__name__}: {exc}", "log_tail": worker.log_tail(log)}


def dry_run(man: manifest_mod.Manifest, out: TextIO) -> int:
    settings = run_settings(man)
    todo = 0
    for job in man.jobs:
        d = job.to_dict()
        state = "done" if worker.finished(worker.job_dir(man.output, job.name), d) else "todo"
        todo += state == "todo"
        scene = job.scene or manifest_mod.DEMO
        out.write(f"{state:4}  {job.name}  scene={scene} seed={job.seed}\n")
        out.write("      " + " ".join(worker.command(d, settings, worker.job_dir(man.output, job.name))) + "\n")
    out.write(f"{len(man.jobs)} jobs, {todo} to run, {len(man.jobs) - todo} done, output {man.output}\n")
    return 0


def local_cluster(workers: Optional[int] = None):
    """A LocalCluster on 127.0.0.1, one single-threaded worker process per core by default."""
    from distributed import LocalCluster

    # The scheduler's HTTP server listens whatever dashboard_address says (None is port 8787, with a
    # warning when another cluster has it): a free loopback port instead.
    return LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                        host="127.0.0.1", dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)


def run(man: manifest_mod.Manifest, scheduler: Optional[str] = None, workers: Optional[int] = None,
        client=None, out: TextIO = sys.stderr) -> Dict[str, Any]:
    """Run the batch; returns the summary (its counts and rows). ``client`` reuses a Dask client."""
    local = client is None and scheduler is None
    if local:
        if shutil.which(man.blender) is None:
            raise BatchError(f"Blender not found: {man.blender!r} (set blender in the manifest or --blender)")
        if not os.path.isfile(man.augment):
            raise BatchError(f"augment.py not found: {man.augment}")
        _refuse_what_cannot_render(man, lambda scenes: probe.look(man.blender, scenes))
    lock = _lock(man.output)
    try:
        return _run_locked(man, scheduler, workers, client, out)
    finally:
        lock.close()
        _STOP.clear()  # a stop ends this batch, not the next one run in this process


def _refuse_what_cannot_render(man: manifest_mod.Manifest, look) -> None:
    """Cycles asked of a Blender without it, or a library collection a scene lacks, would fail every
    job: one look at Blender (``look(scenes)``, where the jobs run) finds them first."""
    scenes = sorted({j.scene for j in man.jobs if j.scene})
    needs_scenes = man.collection is not None and bool(scenes)
    if not (man.cycles or needs_scenes):
        return
    try:
        found = look(scenes if needs_scenes else [])
    except probe.ProbeError as exc:
        raise BatchError(str(exc)) from exc
    if man.cycles and not found["cycles"]:
        raise BatchError(f"Blender {man.blender!r} has no Cycles, which render.engine = \"cycles\" and "
                         "render.instance_pass need")
    if needs_scenes:
        held = found["collections"]  # None: Blender cannot open it, the job's own failure
        lacking = [s for s in scenes if held.get(s) is not None and man.collection not in held[s]]
        if lacking:
            raise BatchError(f"library {man.collection!r} is neither a folder nor a collection in "
                             f"{len(lacking)} of {len(scenes)} scenes ({', '.join(lacking[:3])}"
                             f"{', ...' if len(lacking) > 3 else ''})")


def _run_locked(man, scheduler, workers, client, out) -> Dict[str, Any]:
    settings = run_settings(man)
    t0 = time.monotonic()
    removed = _remove_temporaries(man.output)
    if removed:
        out.write(f"batch: removed {removed} unfinished attempt folder(s) of an earlier run\n")
    rows: List[Dict[str, Any]] = []
    todo = []
    for job in man.jobs:
        record = worker.finished(worker.job_dir(man.output, job.name), job.to_dict())
        if record is not None:
            rows.append(_recorded_row(job, record, man.output, "skipped"))
        else:
            todo.append(job)
    progress = Progress(out, len(man.jobs), len(rows))
    interrupted = False
    futures: Dict[Any, manifest_mod.Job] = {}
    address = scheduler or (client.scheduler.address if client is not None else "local")
    if todo:
        own_cluster = own_client = None
        try:
            if _ctrl_c(0):  # pressed during the checks
                raise KeyboardInterrupt
            if client is None:
                from distributed import Client

                own_cluster = local_cluster(workers) if scheduler is None else None
                try:
                    own_client = client = Client(own_cluster if own_cluster is not None else scheduler)
                except OSError as exc:  # a scheduler that does not answer: distributed's TimeoutError is one
                    raise BatchError(f"cannot reach the Dask scheduler {scheduler}: {exc}") from exc
            if _ctrl_c(0):  # pressed while the cluster started
                raise KeyboardInterrupt
            _ship_worker_module()
            if own_cluster is None:  # a cluster's Blender is its workers': look there
                _refuse_what_cannot_render(man, lambda scenes: _look_on(client, man.blender, scenes))
            futures = {client.submit(worker.run_job, job.to_dict(), settings, pure=False,
                                     key=f"clutter-{job.name}-{os.urandom(4).hex()}"): job for job in todo}
            progress.show(0, 0)
            while futures:
                if _ctrl_c(POLL_SECONDS):
                    raise KeyboardInterrupt
                for fut in [f for f in futures if f.done()]:
                    rows.append(_collect(fut, futures.pop(fut), man.output))
                progress.show(*_finished(rows, progress.skipped))
        except KeyboardInterrupt:
            interrupted = True
            for fut, job in futures.items():
                if fut.done():  # finished since the last look
                    rows.append(_collect(fut, job, man.output))
                else:
                    fut.cancel()
        finally:
            if own_client is not None:
                own_client.close()
            if own_cluster is not None:
                own_cluster.close()
        if interrupted:  # with the cluster closed, what is on disk now is final
            reported = {r["name"] for r in rows}
            for job in (j for j in todo if j.name not in reported):
                record = worker.finished(worker.job_dir(man.output, job.name), job.to_dict())
                if record is not None:  # done, though its result had not come back yet
                    rows.append(_recorded_row(job, record, man.output, "done"))
                else:
                    row = _lost_row(job, man.output, KeyboardInterrupt("stopped by Ctrl-C before it finished"))
                    rows.append(dict(row, outcome="interrupted"))
        else:
            _remove_temporaries(man.output)  # attempts cut short by a dead worker: their job ran again
    progress.show(*_finished(rows, progress.skipped), final=True)
    meta = {"manifest": man.path, "output": man.output, "seconds": time.monotonic() - t0,
            "scheduler": address}
    for r in rows:
        r["scene"] = r["scene"] or manifest_mod.DEMO
    paths = summary.write(man.output, rows, meta)
    for r in rows:
        if r["outcome"] == "failed":
            out.write(f"batch: FAILED {r['name']}: {r['error']} (log {r['log']})\n")
    stopped = summary.counts(rows)["interrupted"]
    if stopped:
        out.write(f"batch: interrupted: {stopped} job(s) not finished; run the batch again to go on\n")
    out.write(f"batch: summary {paths['csv']} and {paths['json']}\n")
    return {"counts": summary.counts(rows), "rows": rows, "paths": paths, "interrupted": interrupted}


def _look_on(client, blender: str, scenes: List[str]) -> Dict[str, Any]:
    try:
        return client.submit(probe.look, blender, scenes, pure=False).result()
    except Exception as exc:  # noqa: BLE001 - ProbeError comes back as a class rebuilt from its code
        raise BatchError(f"on the cluster: {exc}") from exc


def _collect(fut, job: manifest_mod.Job, output: str) -> Dict[str, Any]:
    try:
        return fut.result()
    except Exception as exc:  # noqa: BLE001 - Dask gave up on the task: record it, go on
        return _lost_row(job, output, exc)


def _finished(rows: List[Dict[str, Any]], skipped: int) -> tuple:
    """(done, failed) of the jobs run now, the first ``skipped`` rows being those done before: the
    progress line's counts (a task Dask ran twice comes back skipped, and is done)."""
    counts = summary.counts(rows)
    return len(rows) - skipped - counts["failed"] - counts["interrupted"], counts["failed"]


def _ship_worker_module() -> None:
    """Send the worker's and the probe's code with each task, so a cluster needs no copy of this
    package."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(worker)
    cloudpickle.register_pickle_by_value(probe)
