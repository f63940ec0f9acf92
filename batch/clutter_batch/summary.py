"""summary.json and summary.csv: one row per job of the manifest, whatever its outcome."""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, List

COLUMNS = ["name", "outcome", "scene", "seed", "settings_hash", "placed", "rejected", "seconds", "attempts",
           "host", "folder", "log", "error"]
OUTCOMES = ("done", "skipped", "failed", "interrupted")


def counts(rows: List[Dict[str, Any]]) -> Dict[str, int]:
    return {o: sum(1 for r in rows if r["outcome"] == o) for o in OUTCOMES}


def _replace(path: str, write) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8", newline="") as fh:
        write(fh)
    os.replace(tmp, path)


def write(output: str, rows: List[Dict[str, Any]], meta: Dict[str, Any]) -> Dict[str, str]:
    """Write both files (each through a temporary name); returns their paths."""
    rows = sorted(rows, key=lambda r: r["name"])
    paths = {"json": os.path.join(output, "summary.json"), "csv": os.path.join(output, "summary.csv")}
    doc = dict(meta, counts=counts(rows), jobs=rows)
    _replace(paths["json"], lambda fh: json.dump(doc, fh, indent=1))

    def write_csv(fh):
        w = csv.DictWriter(fh, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in COLUMNS})

    _replace(paths["csv"], write_csv)
    return paths
