"""The batch manifest (TOML or JSON) and its expansion into jobs: scene x seed x setting.

    output = "out/batch"                  # relative paths are relative to the manifest
    scenes = ["scenes/*.blend", "@demo"]  # paths or globs; "@demo" is augment.py's built-in demo
    library = "models"                    # a folder, or a collection in each scene
    tags = "tags.json"                    # optional
    count = 20                            # or volume = 0.05 (m^3); a setting may override it
    seeds = {start = 0, stop = 8}         # or a list: [1, 5, 9]
    timeout = 900                         # seconds per attempt
    retries = 1                           # further attempts after a failed one
    threads = 1                           # threads of each Blender (one job per core by default)
    [render]                              # optional
    images = true                         # before / regions / after PNGs
    instance_pass = true                  # the instance-id PNG beside them
    resolution = [640, 400]
    engine = "workbench"
    [[settings]]                          # one job per entry; none is one job with the defaults
    phi = 10
    [[settings]]
    phi = 20
    population = [8, 20]

A setting's keys are augment.py's options without the leading dashes. Every setting is checked
with augment.py's own parser before anything runs, so a typo fails the batch at once.
"""

from __future__ import annotations

import functools
import glob
import hashlib
import json
import math
import os
import re
import sys
import tomllib
from dataclasses import asdict, dataclass
from typing import Any, Dict, List, Optional, Sequence

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEMO = "@demo"
TOP_KEYS = {"output", "scenes", "library", "tags", "count", "volume", "seeds", "settings", "render",
            "timeout", "retries", "threads", "blender", "augment"}
RENDER_KEYS = {"images", "instance_pass", "resolution", "engine", "side_by_side"}
# Options the batch sets itself (file names, threads) or takes only at the top of the manifest.
OWN_OPTIONS = {"output", "report", "annotations", "render", "instance-pass", "side-by-side", "resolution",
               "engine", "overwrite", "threads", "library", "tags", "help", "seed"}
# The most jobs one manifest expands to: more is a typo in a seed range, not a batch (and a list of
# them would fill the memory before anything ran).
MAX_JOBS = 100_000


class ManifestError(ValueError):
    """A manifest that cannot run; the message names the file and the field."""


@dataclass
class Job:
    name: str               # the job's folder: scene, seed and settings hash
    scene: Optional[str]    # absolute path, or None for the demo
    seed: int
    settings_hash: str
    options: List[str]      # augment.py options of the setting, without the batch's own
    render_images: bool
    instance_pass: bool

    def to_dict(self) -> Dict[str, Any]:
        return asdict(self)


@dataclass
class Manifest:
    path: str
    output: str
    jobs: List[Job]
    timeout: float
    retries: int
    threads: int
    blender: str
    augment: str
    collection: Optional[str] = None  # the library when it is no folder: a collection every scene must hold
    cycles: bool = False               # some job renders with Cycles (engine or instance pass)


def load(path: str) -> Manifest:
    """Read, check and expand a manifest; raises ManifestError naming what is wrong."""
    path = os.path.abspath(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise ManifestError(f"{path}: {exc.strerror}") from exc
    try:
        if path.lower().endswith(".json"):
            data = json.loads(raw.decode("utf-8"))
        elif path.lower().endswith(".toml"):
            data = tomllib.loads(raw.decode("utf-8"))
        else:
            raise ManifestError(f"{path}: a manifest is a .toml or a .json file")
    except (ValueError, UnicodeDecodeError) as exc:  # tomllib's and json's errors are ValueErrors
        if isinstance(exc, ManifestError):
            raise
        raise ManifestError(f"{path}: {exc}") from exc
    if not isinstance(data, dict):
        raise ManifestError(f"{path}: the manifest must be a table of fields")
    return from_dict(data, os.path.dirname(path), path)


def _field(path, name, value, kind, what):
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise ManifestError(f"{path}: {name} must be {what}, not {value!r}")
    return value


def _resolve(base: str, p: str) -> str:
    return os.path.normpath(os.path.join(base, os.path.expanduser(p)))


def _scenes(path, base, entries) -> List[Optional[str]]:
    if isinstance(entries, str):
        entries = [entries]
    _field(path, "scenes", entries, list, "a list of paths or globs")
    if not entries:
        raise ManifestError(f"{path}: scenes is empty")
    out: List[Optional[str]] = []
    for e in entries:
        _field(path, "scenes[]", e, str, "a path or a glob")
        if e == DEMO:
            found = [None]
        elif glob.has_magic(e):
            found = sorted(glob.glob(_resolve(base, e), recursive=True))
            if not found:
                raise ManifestError(f"{path}: scenes: no file matches {e!r}")
        else:
            found = [_resolve(base, e)]  # a missing file is the job's failure, reported with the rest
        out += [f for f in found if f not in out]
    return out


def _seeds(path, value) -> List[int]:
    if isinstance(value, int) and not isinstance(value, bool):
        return [value]
    if isinstance(value, dict):
        unknown = set(value) - {"start", "stop", "step"}
        if unknown or "stop" not in value:
            raise ManifestError(f"{path}: seeds as a range is {{start = A, stop = B}} (B excluded), not {value!r}")
        args = [_field(path, f"seeds.{k}", value.get(k, d), int, "an integer")
                for k, d in (("start", 0), ("stop", None), ("step", 1))]
        span = range(*args) if args[2] else range(0)
        if len(span) > MAX_JOBS:  # measured before it is listed
            raise ManifestError(f"{path}: seeds: {len(span):,} seeds is more than a batch runs "
                                f"({MAX_JOBS:,} jobs at most); split it into several manifests")
        seeds = list(span)
    else:
        seeds = _field(path, "seeds", value, list, "a list of integers or {start, stop}")
        for s in seeds:
            _field(path, "seeds[]", s, int, "an integer")
    if not seeds:
        raise ManifestError(f"{path}: seeds is empty")
    if len(set(seeds)) != len(seeds):
        raise ManifestError(f"{path}: seeds lists a seed twice")
    return seeds


def option_args(setting: Dict[str, Any], where: str) -> List[str]:
    """augment.py arguments for a setting: true is the flag, false its --no- form, lists give values."""
    args: List[str] = []
    for key in sorted(setting):
        value = setting[key]
        opt = key.replace("_", "-")
        if opt in OWN_OPTIONS:
            raise ManifestError(f"{where}: {key!r} is set by the batch or at the top of the manifest")
        if value is True:
            args.append(f"--{opt}")
        elif value is False:
            args.append(f"--no-{opt}")
        elif isinstance(value, list):
            args += [f"--{opt}"] + [str(v) for v in value]
        elif isinstance(value, (int, float, str)):
            args += [f"--{opt}", str(value)]
        else:
            raise ManifestError(f"{where}: {key} = {value!r} is not a number, string, boolean or list")
    return args


def _addon():
    addon = os.path.join(REPO, "addon")
    if addon not in sys.path:
        sys.path.insert(0, addon)


def _check_with_augment(args: List[str], scene: Optional[str], where: str) -> None:
    """Parse the arguments with augment.py's own parser (no Blender needed), then let the core judge
    the amount, so errors come now."""
    _addon()
    from clutter_panel.core import cli  # the add-on's parser: one owner for what an option accepts

    try:
        settings = cli.parse(args + ["--output", "check.blend"], scene or "").settings
    except cli.UsageError as exc:
        raise ManifestError(f"{where}: {exc}") from exc
    kw = settings.placement_kwargs()
    refused = _core_error(tuple((k, kw[k]) for k in ("count", "volume") if k in kw))
    if refused != _core_error((("count", 0),)):
        raise ManifestError(f"{where}: {refused}")


@functools.lru_cache(maxsize=None)
def _core_error(amount) -> Optional[str]:
    """What the core's place_clutter says to no scene and this amount. It checks the amount before
    the scene, so the answer differs from a count of 0's only where the amount is refused: the core
    keeps the largest count (kMaxItemCount) to itself."""
    _addon()
    from clutter_panel import native

    try:
        native.load().place_clutter(None, None, None, **dict(amount))
    except (ValueError, TypeError) as exc:
        return str(exc)
    return None


def _label(scene: Optional[str]) -> str:
    if scene is None:
        return "demo"
    return re.sub(r"[^A-Za-z0-9._-]+", "_", os.path.splitext(os.path.basename(scene))[0]) or "scene"


def settings_hash(options: Sequence[str], render: Dict[str, Any], inputs: Dict[str, Any]) -> str:
    """A short hash of everything but the scene and the seed that decides a job's output."""
    text = json.dumps({"options": list(options), "render": render, "inputs": inputs}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:10]


def _file_digest(p: str) -> Optional[str]:
    try:
        with open(p, "rb") as fh:
            return hashlib.sha256(fh.read()).hexdigest()
    except OSError:
        return None


def from_dict(data: Dict[str, Any], base: str, path: str = "manifest") -> Manifest:
    unknown = sorted(set(data) - TOP_KEYS)
    if unknown:
        raise ManifestError(f"{path}: unknown field {', '.join(unknown)} (known: {', '.join(sorted(TOP_KEYS))})")
    for need in ("output", "scenes", "seeds"):
        if need not in data:
            raise ManifestError(f"{path}: {need} is required")
    output = _resolve(base, _field(path, "output", data["output"], str, "a folder"))
    scenes = _scenes(path, base, data["scenes"])
    seeds = _seeds(path, data["seeds"])
    timeout = _field(path, "timeout", data.get("timeout", 1800), (int, float), "seconds")
    retries = _field(path, "retries", data.get("retries", 1), int, "a count")
    threads = _field(path, "threads", data.get("threads", 1), int, "a count")
    if not (math.isfinite(timeout) and timeout > 0) or retries < 0:
        raise ManifestError(f"{path}: timeout must be a finite number of seconds above 0, retries not negative")
    for seed in {min(seeds), max(seeds)}:  # augment.py's parser owns the seed's and the threads' range
        _check_with_augment(["--seed", str(seed), "--threads", str(threads)], None, path)
    if "count" in data and "volume" in data:
        raise ManifestError(f"{path}: give count or volume, not both")
    common: Dict[str, Any] = {}
    for key in ("count", "volume"):
        if key in data:
            common[key] = data[key]
    top: List[str] = []
    inputs: Dict[str, Any] = {}
    collection = None
    if "library" in data:
        lib = _field(path, "library", data["library"], str, "a folder or a collection name")
        if os.path.isdir(_resolve(base, lib)):
            lib = _resolve(base, lib)
        elif None in scenes:
            raise ManifestError(f"{path}: library: no folder {lib!r}; the demo takes a folder (a collection "
                                "name is for scenes that hold one)")
        else:
            collection = lib  # the runner looks for it in each scene
        top += ["--library", lib]
        inputs["library"] = lib
    if "tags" in data:
        tags = _resolve(base, _field(path, "tags", data["tags"], str, "a .json file"))
        top += ["--tags", tags]
        inputs["tags"] = [tags, _file_digest(tags)]  # edited tags make new jobs
    render = dict(_field(path, "render", data.get("render", {}), dict, "a table"))
    unknown = sorted(set(render) - RENDER_KEYS)
    if unknown:
        raise ManifestError(f"{path}: render: unknown field {', '.join(unknown)} "
                            f"(known: {', '.join(sorted(RENDER_KEYS))})")
    images = bool(_field(path, "render.images", render.get("images", False), bool, "true or false"))
    ids = bool(_field(path, "render.instance_pass", render.get("instance_pass", False), bool, "true or false"))
    if "resolution" in render:
        top += ["--resolution"] + [str(v) for v in render["resolution"]]
    if "engine" in render:
        top += ["--engine", str(render["engine"])]
    if render.get("side_by_side"):
        if not images:
            raise ManifestError(f"{path}: render.side_by_side needs render.images")
        top.append("--side-by-side")
    settings = data.get("settings", [{}])
    if isinstance(settings, dict):
        settings = [settings]
    _field(path, "settings", settings, list, "a table or a list of tables")
    if len(scenes) * len(seeds) * len(settings) > MAX_JOBS:
        raise ManifestError(f"{path}: {len(scenes):,} scenes x {len(seeds):,} seeds x {len(settings):,} settings "
                            f"is more than a batch runs ({MAX_JOBS:,} jobs at most); split it into several manifests")
    jobs: List[Job] = []
    for i, setting in enumerate(settings):
        where = f"{path}: settings[{i}]"
        _field(where, "setting", setting, dict, "a table")
        merged = dict(common)
        if "count" in setting or "volume" in setting:
            merged.pop("count", None)
            merged.pop("volume", None)
        merged.update(setting)
        options = top + option_args(merged, where)
        for demo in {s is None for s in scenes}:  # a scene needs a library, the demo does not
            _check_with_augment(options, None if demo else "scene.blend", where)
        digest = settings_hash(options, {"images": images, "instance_pass": ids}, inputs)
        for scene in scenes:
            for seed in seeds:
                jobs.append(Job("", scene, seed, digest, options, images, ids))
    _name_jobs(jobs)
    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ManifestError(f"{path}: two settings entries are the same")
    return Manifest(
        path=path, output=output, jobs=jobs, timeout=float(timeout), retries=retries, threads=threads,
        blender=str(_field(path, "blender", data.get("blender", "blender"), str, "a program")),
        augment=_resolve(base, data["augment"]) if "augment" in data else os.path.join(REPO, "augment.py"),
        collection=collection, cycles=ids or render.get("engine") == "cycles",
    )


def _name_jobs(jobs: List[Job]) -> None:
    """Folder names from scene, seed and settings hash; scenes of one file name in two folders
    get a hash of their path as well."""
    paths_by_label: Dict[str, set] = {}
    for j in jobs:
        paths_by_label.setdefault(_label(j.scene), set()).add(j.scene)
    for j in jobs:
        label = _label(j.scene)
        if len(paths_by_label[label]) > 1:
            label += "-" + hashlib.sha256(str(j.scene).encode()).hexdigest()[:6]
        j.name = f"{label}_s{j.seed}_{j.settings_hash}"
