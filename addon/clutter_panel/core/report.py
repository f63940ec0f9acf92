"""Results as JSON-ready dicts and as one-line summaries (no bpy)."""

from __future__ import annotations

import math
from collections import Counter
from typing import Any, Dict, Iterable, List, Optional


def _num(x: Any) -> Any:
    """A float for JSON: NaN and infinities become None (JSON has neither)."""
    try:
        f = float(x)
    except (TypeError, ValueError):
        return x
    return f if math.isfinite(f) else None


def _vec(v: Any) -> List[Any]:
    return [_num(x) for x in list(v)]


def region_to_dict(r: Any) -> Dict[str, Any]:
    return {
        "id": [r.object_name, int(r.first_polygon)],
        "object": r.object_name,
        "first_polygon": int(r.first_polygon),
        "polygons": int(len(r.polygons)),
        "area": _num(r.area),
        "visibility": _num(r.visibility),
        "clearance": _num(r.clearance),
        "weight": _num(r.weight),
        "centroid": _vec(r.centroid),
        "bounds_min": _vec(r.bounds_min),
        "bounds_max": _vec(r.bounds_max),
        "drop_reason": r.drop_reason,
    }


def analysis_to_dict(analysis: Any) -> Dict[str, Any]:
    return {
        "regions": [region_to_dict(r) for r in analysis.regions],
        "dropped": [region_to_dict(r) for r in analysis.dropped],
        "warnings": list(analysis.warnings),
        "seed": int(analysis.seed),
    }


def placed_to_dict(p: Any, object_name: Optional[str] = None) -> Dict[str, Any]:
    out = {
        "item": p.item_path,
        "matrix": [_vec(row) for row in list(p.matrix)],
        "position": _vec(p.position),
        "rotation": _vec(p.rotation),
        "region": [p.region[0], int(p.region[1])],
        "batch": int(p.batch),
        "fitness": _num(p.fitness),
        "terms": {k: _num(v) for k, v in dict(p.terms).items()},
        "settle_steps": int(p.settle_steps),
    }
    if object_name is not None:
        out["object"] = object_name
    return out


def rejection_counts(rejected: Iterable[Any]) -> Dict[str, int]:
    return dict(Counter(r.reason for r in rejected))


def result_to_dict(
    result: Any,
    settings: Optional[Dict[str, Any]] = None,
    object_names: Optional[List[str]] = None,
    seconds: Optional[float] = None,
    extra: Optional[Dict[str, Any]] = None,
) -> Dict[str, Any]:
    """The full result of place_clutter as a JSON-ready dict."""
    names = object_names or [None] * len(result.placed)
    out: Dict[str, Any] = {
        "placed": [placed_to_dict(p, n) for p, n in zip(result.placed, names)],
        "rejected": [
            {"item": r.item_path, "region": [r.region[0], int(r.region[1])], "reason": r.reason}
            for r in result.rejected
        ],
        "rejected_by_reason": rejection_counts(result.rejected),
        "unsettled": [int(i) for i in result.unsettled],
        "warnings": list(result.warnings),
        "timings": {k: _num(v) for k, v in dict(result.timings).items()},
        "seed": int(result.seed),
        "analysis": analysis_to_dict(result.analysis),
        "summary": summary(result, seconds),
    }
    if settings is not None:
        out["settings"] = dict(settings)
    if seconds is not None:
        out["seconds"] = _num(seconds)
    if extra:
        out.update(extra)
    return out


def summary(result: Any, seconds: Optional[float] = None) -> str:
    """One line: placed, rejected with reasons, seconds."""
    reasons = rejection_counts(result.rejected)
    text = f"placed {len(result.placed)}, rejected {len(result.rejected)}"
    if reasons:
        text += " (" + ", ".join(f"{n} {why}" for why, n in sorted(reasons.items(), key=lambda kv: -kv[1])) + ")"
    if seconds is None:
        seconds = sum(float(v) for v in dict(result.timings).values() if _num(v) is not None)
    text += f", {seconds:.1f} s"
    return text
