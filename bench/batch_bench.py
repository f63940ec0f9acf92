"""Batch throughput on Dask against a plain loop of the same Blender jobs (issue 9).

    /usr/bin/python3 bench/batch_bench.py [--jobs 8] [--count 3] [--workers 1 2] [--repeats 3] [--id-pass]

The jobs are the demo at ``--count`` items, one per seed, written as the batch writes them. It runs:

* a plain loop: each job's Blender command (the batch's own command line) one after the other, with
  no Dask, no checks, no renames: the floor the batch is measured against;
* the batch (clutter_batch.runner) on a LocalCluster of each ``--workers`` count, from empty output
  folders; the cluster's start is timed apart from the jobs.

The variants take turns, ``--repeats`` times, and the medians are printed.

It prints seconds, jobs per minute, and the engine's overhead per job: (batch on 1 worker - plain
loop) / jobs, which is what Dask, the subprocess bookkeeping, the output checks and the renames cost.
It is a benchmark, not a test: nothing in the test suite runs it. The machine's other load changes
the figures; keep it free when the figures matter.
"""

from __future__ import annotations

import argparse
import io
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "batch"))

from clutter_batch import manifest, runner, worker  # noqa: E402


def make_manifest(output: str, jobs: int, count: int, id_pass: bool) -> manifest.Manifest:
    return manifest.from_dict({"output": output, "scenes": ["@demo"], "seeds": {"start": 0, "stop": jobs},
                               "count": count, "render": {"instance_pass": id_pass, "resolution": [320, 200]}},
                              output)


def plain_loop(man: manifest.Manifest) -> float:
    settings = runner.run_settings(man)
    t0 = time.perf_counter()
    for job in man.jobs:
        folder = worker.job_dir(man.output, job.name)
        os.makedirs(folder)
        with open(os.path.join(folder, "blender.log"), "w") as log:
            code = subprocess.call(worker.command(job.to_dict(), settings, folder), stdout=log,
                                   stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        if code != 0:
            raise SystemExit(f"plain loop: {job.name} failed with code {code}; see {folder}/blender.log")
    return time.perf_counter() - t0


def batch(man: manifest.Manifest, workers: int):
    from distributed import Client

    t0 = time.perf_counter()
    cluster = runner.local_cluster(workers)
    client = Client(cluster)
    started = time.perf_counter() - t0
    try:
        t1 = time.perf_counter()
        result = runner.run(man, client=client, out=io.StringIO())
        seconds = time.perf_counter() - t1
    finally:
        client.close()
        cluster.close()
    if result["counts"]["done"] != len(man.jobs):
        raise SystemExit(f"batch on {workers} worker(s): {result['counts']}")
    return started, seconds


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=8)
    ap.add_argument("--count", type=int, default=3, help="items per job")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--id-pass", action="store_true", help="render the instance-id pass in every job")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    root = tempfile.mkdtemp(prefix="clutter_batch_bench_")
    try:
        print(f"{args.jobs} demo jobs of {args.count} items, {os.cpu_count()} cores, "
              f"load average {os.getloadavg()[0]:.1f} at the start")
        loops, runs = [], {n: [] for n in args.workers}
        for r in range(args.repeats):  # interleaved, so a change in the machine's load hits every variant
            loops.append(plain_loop(make_manifest(os.path.join(root, f"loop{r}"), args.jobs, args.count, args.id_pass)))
            for n in args.workers:
                runs[n].append(batch(make_manifest(os.path.join(root, f"w{n}_{r}"), args.jobs, args.count,
                                                   args.id_pass), n))
        loop = statistics.median(loops)
        rows = [("plain loop", None, loop)]
        for n in args.workers:
            rows.append((f"batch, {n} worker{'s' if n > 1 else ''}", statistics.median(s for s, _ in runs[n]),
                         statistics.median(t for _, t in runs[n])))
        print(f"medians of {args.repeats} interleaved repeats")
        print(f"{'':20} {'cluster start s':>15} {'jobs s':>8} {'jobs/min':>9} {'s/job':>7}")
        for label, started, seconds in rows:
            start = f"{started:.1f}" if started is not None else "-"
            print(f"{label:20} {start:>15} {seconds:8.1f} {args.jobs / seconds * 60:9.1f} {seconds / args.jobs:7.2f}")
        one = next((s for label, _, s in rows if label == "batch, 1 worker"), None)
        if one is not None:
            print(f"engine overhead per job (batch on 1 worker - plain loop) / jobs: {(one - loop) / args.jobs:+.2f} s "
                  f"({(one - loop) / loop:+.1%})")
        print(f"load average {os.getloadavg()[0]:.1f} at the end")
    finally:
        shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
