"""Argument parsing for the headless entry point augment.py (no bpy).

``parse(argv)`` returns the options, or raises :class:`UsageError` (exit
code 2) with a clear message; ``--help`` raises SystemExit(0) after
printing the usage, as argparse does.
"""

from __future__ import annotations

import argparse
import os
from typing import Dict, Sequence

from . import settings as core_settings

PROG = "blender -b [scene.blend] -P augment.py --"
# What no arguments at all mean: the demo, written into out/.
DEMO_ARGV = ("--output", "out/demo.blend", "--render", "out/demo.png", "--report", "out/demo_report.json")
EXIT_USAGE = 2

DESCRIPTION = """\
Add clutter to the furniture of a Blender scene, headless. With no scene and no
--library it builds the embedded demo room and its procedural library; with no
arguments at all it does that and writes out/demo.blend, its renders and report."""

EPILOG = """\
examples:
  blender -b -P augment.py
  blender -b -P augment.py -- --output out/demo.blend --render out/demo.png --report out/demo_report.json
  blender -b room.blend -P augment.py -- --library ~/clutter_models --count 40 --seed 3 --output room_clutter.blend
exit codes: 0 done (output and report written), 1 the run or a write failed, 2 bad arguments,
  130 interrupted by Ctrl-C (nothing written)."""


class UsageError(Exception):
    """Bad command-line arguments; the CLI exits with code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would sys.exit(2) itself; we raise so callers decide
        raise UsageError(message)


def _on_off(flag: bool) -> str:
    return "on" if flag else "off"


# An option's metavar by its setting's unit.
_METAVARS = {"degrees": "DEG", "area": "M2", "length": "M", "count": "N"}


def _add_setting(group, spec) -> None:
    """--NAME for the core's setting NAME (settings_schema): its type, default and help, which says
    the default; a range takes MIN MAX."""
    default, kind = spec["default"], spec["type"]
    shown = _on_off(default) if kind == "flag" else " ".join(map(str, default)) if kind == "range" else default
    kw = dict(default=default, help=f"{spec['help']} (default {shown})")
    if kind == "choice":
        kw["choices"] = tuple(c["name"] for c in spec["choices"])
    elif kind == "flag":
        kw["action"] = argparse.BooleanOptionalAction
    elif kind == "range":
        kw.update(type=int, nargs=2, metavar=("MIN", "MAX"), help=f"{spec['help']}, for the untidiest and the neatest "
                  f"batches (default {shown})")
    else:
        kw.update(type=float if kind == "real" else int,
                  metavar=_METAVARS.get(spec["unit"], "X" if kind == "real" else "N"))
    group.add_argument("--" + spec["name"].replace("_", "-"), **kw)


def _add_settings(group, section: str) -> None:
    for spec in core_settings.schema():
        if spec["section"] == section:
            _add_setting(group, spec)


def _add_run_options(p, d) -> None:
    """What to place, how much, and where the scene goes."""
    h = d.HELP
    p.add_argument("--library", metavar="PATH_OR_COLLECTION",
                   help="a folder of models (sub-folders are classes) or the name of a collection in the scene "
                        "(default: none; required with a scene, the demo has its own)")
    amount = p.add_mutually_exclusive_group()
    amount.add_argument("--count", type=int, metavar="N", help=f"{h['count']} (default {d.count})")
    amount.add_argument("--volume", type=float, metavar="V",
                        help=f"{h['volume']}; instead of --count (default: --count {d.count})")
    _add_settings(p, "run")
    p.add_argument("--output", metavar="OUT.blend",
                   help="where to save the augmented scene (no default: required, except with no arguments at "
                        f"all, which mean {' '.join(DEMO_ARGV)})")
    p.add_argument("--overwrite", action="store_true",
                   help="allow --output to be the input .blend (default off: the input is never overwritten)")
    p.add_argument("--pack-textures", action="store_true",
                   help="pack the library's image textures into --output (default off: the output links them by "
                        "a path relative to itself, so it stays small and needs the library where it was)")


def _add_picture_options(p) -> None:
    """The renders, the report and the labels written beside the output."""
    p.add_argument("--render", metavar="OUT.png",
                   help="render OUT_before.png, OUT_after.png and OUT_regions.png from the scene's camera (one is "
                        "placed when there is none) (default: no renders)")
    p.add_argument("--side-by-side", action="store_true",
                   help="also write before|after as one image at --render (default off)")
    p.add_argument("--engine", choices=("workbench", "eevee", "cycles"), default="workbench",
                   help="render engine of --render: workbench (about a second), eevee (32 samples, soft "
                        "shadows; the README's demo pictures) or cycles (32 samples, CPU, "
                        "denoised where Blender has OpenImageDenoise) (default workbench)")
    p.add_argument("--resolution", type=int, nargs=2, metavar=("W", "H"), default=(960, 600),
                   help="size of the --render pictures and the --instance-pass, in pixels; the saved scene keeps "
                        "its own (default 960 600)")
    p.add_argument("--report", metavar="REPORT.json",
                   help="write the full result as JSON: settings, regions, each item's pose, rejections and timings "
                        "(default: none)")
    p.add_argument("--annotations", metavar="ANNOTATIONS.json",
                   help="write every placed item's labels and the furniture's, schema in the README (default: none)")
    p.add_argument("--instance-pass", metavar="IDS.png",
                   help="render the instance ids (Cycles object index) from the camera as a 16-bit grey PNG "
                        "(default: none)")


def _add_scene_options(p) -> None:
    """Which collections are furniture, output and tags."""
    p.add_argument("--furniture", metavar="COLL",
                   help="the collection whose meshes get clutter (default: every visible mesh outside the "
                        "library and the output)")
    p.add_argument("--output-collection", metavar="COLL", default="Clutter",
                   help="collection for the generated clutter; a re-run replaces its previous result "
                        "(default Clutter)")
    p.add_argument("--tags", metavar="TAGS.json",
                   help="tags: default, objects, collections, regions, as the README shows (default: none, the "
                        "scene's own tags)")


def build_parser() -> argparse.ArgumentParser:
    """The options. Each setting of core.settings is --NAME (its name with dashes, as in the panel,
    the module and the README), and its help says what it does, its default (the core's, through
    Settings) and its unit. Needs the compiled module, which owns the defaults and the choices."""
    d = core_settings.Settings()
    p = _Parser(prog=PROG, description=DESCRIPTION, epilog=EPILOG,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_run_options(p, d)
    _add_picture_options(p)
    _add_scene_options(p)
    _add_settings(p.add_argument_group("regions"), "surfaces")
    _add_settings(p.add_argument_group("placement"), "placement")
    return p


def settings_from(args):
    """The Settings of the options: each of the schema's by its name, a range's as NAME_min, NAME_max."""
    d = core_settings.Settings()
    values = dict(amount_mode="volume" if args.volume is not None else "count",
                  count=args.count if args.count is not None else d.count,
                  volume=args.volume if args.volume is not None else d.volume)
    for spec in core_settings.schema():
        value = getattr(args, spec["name"])
        values.update(zip(core_settings.fields_of(spec), value) if spec["type"] == "range" else
                      [(spec["name"], value)])
    s = core_settings.Settings(**values)
    errors = s.validate()
    if errors:
        raise UsageError("; ".join(errors))
    return s


def _same_file(a: str, b: str) -> bool:
    """The same file by any path: the same real path, or a hard link to it."""
    if not a or not b:
        return False
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # either does not exist yet
        return False


def outputs(args) -> Dict[str, str]:
    """Every file the run will write, by what names it: "--report", "--render's after picture"..."""
    files = {"--output": args.output, "--report": args.report, "--annotations": args.annotations}
    if args.render:
        for kind, path in render_paths(args.render).items():
            if kind != "side_by_side":
                files[f"--render's {kind} picture"] = path
        if args.side_by_side:
            files["--render"] = args.render
    files["--instance-pass"] = args.instance_pass
    return {name: path for name, path in files.items() if path}


def _check_outputs(args) -> None:
    """No output is a folder, and no two name the same file (by any path), which would leave the
    last one written in place of the other."""
    files = list(outputs(args).items())
    for i, (name, path) in enumerate(files):
        if os.path.isdir(path):
            raise UsageError(f"{name} {path} is a folder; it must name a file")
        for other, other_path in files[:i]:
            if _same_file(path, other_path):
                raise UsageError(f"{name} and {other} name the same file: {path}")


def parse(argv: Sequence[str], input_path: str = "") -> argparse.Namespace:
    """Options from the arguments after ``--``; ``input_path`` is the loaded .blend ("" for none)."""
    argv = list(argv) if argv or input_path else list(DEMO_ARGV)
    args = build_parser().parse_args(argv)
    for name in ("report", "annotations", "instance_pass", "render"):
        if getattr(args, name) is not None and not getattr(args, name).strip():
            raise UsageError(f"--{name.replace('_', '-')} must name a file, not {getattr(args, name)!r}")
    if not args.output:
        raise UsageError("--output is required (it may be left out only with no arguments at all, which "
                         "runs the demo into out/)")
    args.settings = settings_from(args)
    if not args.output.lower().endswith(".blend"):
        raise UsageError(f"--output must name a .blend file, not {args.output!r}")
    if _same_file(args.output, input_path) and not args.overwrite:
        raise UsageError(f"--output {args.output} is the input scene; refusing to overwrite it (add --overwrite)")
    for name in ("report", "render", "annotations", "instance_pass"):
        path = getattr(args, name)
        if path and _same_file(path, input_path):
            raise UsageError(f"--{name.replace('_', '-')} {path} is the input scene")
    for name in ("render", "instance_pass"):
        path = getattr(args, name)
        if path and not path.lower().endswith(".png"):
            raise UsageError(f"--{name.replace('_', '-')} must name a .png file, not {path!r}")
    if args.side_by_side and not args.render:
        raise UsageError("--side-by-side needs --render")
    _check_outputs(args)
    if args.tags and not os.path.isfile(args.tags):
        raise UsageError(f"--tags file not found: {args.tags}")
    if input_path and not args.library:
        raise UsageError("--library is required with a scene (only the demo has a built-in library)")
    if args.resolution[0] < 16 or args.resolution[1] < 16:
        raise UsageError(f"--resolution must be at least 16 x 16, not {args.resolution}")
    return args


def render_paths(render) -> dict:
    """The pictures --render asks for, by kind (none without it)."""
    if not render:
        return {}
    stem = render[:-4] if render.lower().endswith(".png") else render
    return {"before": stem + "_before.png", "after": stem + "_after.png", "regions": stem + "_regions.png",
            "side_by_side": render}
