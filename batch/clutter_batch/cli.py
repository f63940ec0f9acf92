"""The batch command: ``python3 -m clutter_batch MANIFEST [--scheduler tcp://HOST:PORT] [--dry-run]``."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import traceback
from typing import Optional, Sequence

from . import manifest, runner

EXIT_FAILED = 1  # some job failed (the others finished); see the summary
EXIT_USAGE = 2   # bad arguments or manifest: nothing ran
EXIT_INTERRUPTED = 130

EPILOG = """\
examples:
  scripts/batch.sh batch.toml                       # a LocalCluster, one worker per core
  scripts/batch.sh batch.toml --dry-run             # list the jobs and whether each is done
  scripts/batch.sh batch.toml --scheduler tcp://10.0.0.5:8786
exit codes: 0 every job done (now or before), 1 some job failed, 2 bad arguments or manifest or a batch
  refused (nothing ran), 130 stopped by Ctrl-C (the summary says which jobs were done)."""


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="scripts/batch.sh", epilog=EPILOG,
                                description="Run augment.py over every scene x seed x setting of a manifest "
                                            "(TOML or JSON) on Dask; a re-run skips the jobs already done.",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("manifest", help="the batch manifest, .toml or .json")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this existing Dask cluster (its workers need Blender, this repository at the "
                        "same path and the output folder shared) instead of a local one")
    p.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: one per core)")
    p.add_argument("--blender", metavar="PATH", help="the Blender executable (default: the manifest's, else blender)")
    p.add_argument("--dry-run", action="store_true", help="list the jobs, their state and commands; run nothing")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    try:
        return _main(argv)
    except KeyboardInterrupt:  # before the batch started (see _in_own_session): nothing ran
        return EXIT_INTERRUPTED


def _main(argv: Optional[Sequence[str]]) -> int:
    args = build_parser().parse_args(argv)
    if args.workers is not None and args.workers < 1:
        print("batch: error: --workers must be at least 1", file=sys.stderr)
        return EXIT_USAGE
    if args.workers is not None and args.scheduler:
        print("batch: error: --workers is for the local cluster, not with --scheduler", file=sys.stderr)
        return EXIT_USAGE
    try:
        man = manifest.load(args.manifest)
    except manifest.ManifestError as exc:
        print(f"batch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ImportError as exc:  # the settings are checked by the core's module: it is not built
        print(f"batch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if args.blender:
        man.blender = args.blender
    if args.dry_run:
        return runner.dry_run(man, sys.stdout)
    return _in_own_session(lambda: _run(man, args))


def _run(man: manifest.Manifest, args) -> int:
    try:
        result = runner.run(man, scheduler=args.scheduler, workers=args.workers)
    except runner.BatchError as exc:
        print(f"batch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if result["interrupted"]:
        return EXIT_INTERRUPTED
    return EXIT_FAILED if result["counts"]["failed"] else 0


def _in_own_session(run) -> int:
    """``run()`` in a child process in a session of its own, and its exit code. A terminal's Ctrl-C
    goes to its whole foreground process group: the local Dask workers, in it, would die mid-job
    with tracebacks. In their own session they never see it; this process passes Ctrl-C (and
    SIGTERM, SIGHUP) on to the child alone, whose runner stops the batch cleanly."""
    sys.stdout.flush()
    sys.stderr.flush()
    forwarded = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
    signal.pthread_sigmask(signal.SIG_BLOCK, forwarded)  # held until each side has its handlers
    pid = os.fork()  # one thread so far (the manifest check starts none)
    if pid == 0:
        code = 1
        try:
            os.setsid()
            signal.signal(signal.SIGINT, runner.stop)
            signal.pthread_sigmask(signal.SIG_UNBLOCK, forwarded)
            code = run()
        except BaseException:  # noqa: BLE001 - the child must end in os._exit, having said why
            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    for sig in forwarded:
        signal.signal(sig, lambda *_: os.kill(pid, signal.SIGINT))
    signal.pthread_sigmask(signal.SIG_UNBLOCK, forwarded)
    _, status = os.waitpid(pid, 0)  # resumed after each handler (PEP 475)
    code = os.waitstatus_to_exitcode(status)
    return code if code >= 0 else 128 - code
