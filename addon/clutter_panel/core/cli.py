"""Argument parsing for the headless entry point augment.py (no bpy).

``parse(argv)`` returns the options, or raises :class:`UsageError` (exit
code 2) with a clear message; ``--help`` raises SystemExit(0) after
printing the usage, as argparse does.
"""

from __future__ import annotations

import argparse
import os
from typing import Sequence

from .settings import COLLISION_SHAPES, HEMISPHERES, VISIBILITY_USES, Settings

PROG = "blender -b [scene.blend] -P augment.py --"
EXIT_USAGE = 2

DESCRIPTION = """\
Add clutter to the furniture of a Blender scene, headless. With no scene and no
--library it builds the embedded demo room and its procedural library."""

EPILOG = """\
examples:
  blender -b -P augment.py -- --output out/demo.blend --render out/demo.png --report out/demo_report.json
  blender -b room.blend -P augment.py -- --library ~/clutter_models --count 40 --seed 3 --output room_clutter.blend
exit codes: 0 done, 1 the run failed, 2 bad arguments (nothing written)."""


class UsageError(Exception):
    """Bad command-line arguments; the CLI exits with code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would sys.exit(2) itself; we raise so callers decide
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    d = Settings()
    h = Settings.HELP
    p = _Parser(prog=PROG, description=DESCRIPTION, epilog=EPILOG,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--library", metavar="PATH_OR_COLLECTION",
                   help="a folder of models (sub-folders are classes) or the name of a collection in the scene")
    amount = p.add_mutually_exclusive_group()
    amount.add_argument("--count", type=int, metavar="N", help=f"number of items (default {d.count})")
    amount.add_argument("--volume", type=float, metavar="V", help="total bounding-box volume of the items, in m^3")
    p.add_argument("--seed", type=int, default=d.seed, metavar="S", help=f"{h['seed']} (default {d.seed})")
    p.add_argument("--output", metavar="OUT.blend", required=True, help="where to save the augmented scene")
    p.add_argument("--overwrite", action="store_true", help="allow --output to be the input .blend")
    p.add_argument("--render", metavar="OUT.png",
                   help="render OUT_before.png, OUT_after.png and OUT_regions.png (and OUT.png side by side "
                        "with --side-by-side)")
    p.add_argument("--side-by-side", action="store_true", help="also write before|after as one image at --render")
    p.add_argument("--engine", choices=("workbench", "cycles"), default="workbench", help="render engine")
    p.add_argument("--resolution", type=int, nargs=2, metavar=("W", "H"), default=(960, 600))
    p.add_argument("--report", metavar="REPORT.json", help="write the full result as JSON")
    p.add_argument("--annotations", metavar="ANNOTATIONS.json",
                   help="write every placed item's labels and the furniture's (schema in the README)")
    p.add_argument("--instance-pass", metavar="IDS.png",
                   help="render the instance ids (Cycles object index) from the camera as a 16-bit grey PNG")
    p.add_argument("--furniture", metavar="COLL",
                   help="furniture collection (default: every visible mesh outside the library and the output)")
    p.add_argument("--output-collection", metavar="COLL", default="Clutter",
                   help="collection for the generated clutter; a re-run replaces its previous result")
    p.add_argument("--tags", metavar="TAGS.json", help="tags: default, objects, collections, regions (see README)")
    g = p.add_argument_group("regions")
    g.add_argument("--phi", type=float, default=d.phi_degrees, help=f"{h['phi_degrees']} (default {d.phi_degrees})")
    g.add_argument("--min-area", type=float, default=d.min_area, help=f"(default {d.min_area})")
    g.add_argument("--scene-scale", type=float, default=d.scene_scale, help=f"(default {d.scene_scale})")
    g.add_argument("--visibility-rays", type=int, default=d.visibility_rays, help=f"(default {d.visibility_rays})")
    g.add_argument("--visibility-threshold", type=float, default=d.visibility_threshold,
                   help=f"(default {d.visibility_threshold})")
    g.add_argument("--visibility-mode", choices=VISIBILITY_USES, default=d.visibility_use,
                   help=f"{h['visibility_use']} (default {d.visibility_use})")
    g.add_argument("--hemisphere", choices=HEMISPHERES, default=d.hemisphere, help=f"(default {d.hemisphere})")
    g.add_argument("--clearance-rays", type=int, default=d.clearance_rays, help=f"(default {d.clearance_rays})")
    g.add_argument("--floor-regions", action=argparse.BooleanOptionalAction, default=d.floor_regions,
                   help=f"{h['floor_regions']} (default {'on' if d.floor_regions else 'off'})")
    g.add_argument("--min-height-above-floor", type=float, default=d.min_height_above_floor, metavar="H",
                   help=f"{h['min_height_above_floor']} (default {d.min_height_above_floor})")
    g = p.add_argument_group("placement")
    g.add_argument("--population", type=int, nargs=2, metavar=("MIN", "MAX"),
                   default=(d.population_min, d.population_max), help="GA population bounds")
    g.add_argument("--generations", type=int, nargs=2, metavar=("MIN", "MAX"),
                   default=(d.generations_min, d.generations_max), help="GA generation bounds")
    g.add_argument("--collision-shape", choices=COLLISION_SHAPES, default=d.collision_shape,
                   help=h["collision_shape"])
    g.add_argument("--threads", type=int, default=d.threads, metavar="N", help=f"{h['threads']} (default {d.threads})")
    return p


def settings_from(args) -> Settings:
    s = Settings(
        amount_mode="volume" if args.volume is not None else "count",
        count=args.count if args.count is not None else Settings().count,
        volume=args.volume if args.volume is not None else Settings().volume,
        seed=args.seed,
        phi_degrees=args.phi,
        min_area=args.min_area,
        scene_scale=args.scene_scale,
        visibility_rays=args.visibility_rays,
        visibility_threshold=args.visibility_threshold,
        visibility_use=args.visibility_mode,
        hemisphere=args.hemisphere,
        clearance_rays=args.clearance_rays,
        floor_regions=args.floor_regions,
        min_height_above_floor=args.min_height_above_floor,
        population_min=args.population[0],
        population_max=args.population[1],
        generations_min=args.generations[0],
        generations_max=args.generations[1],
        collision_shape=args.collision_shape,
        threads=args.threads,
    )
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


def parse(argv: Sequence[str], input_path: str = "") -> argparse.Namespace:
    """Options from the arguments after ``--``; ``input_path`` is the loaded .blend ("" for none)."""
    args = build_parser().parse_args(list(argv))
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
    if args.tags and not os.path.isfile(args.tags):
        raise UsageError(f"--tags file not found: {args.tags}")
    if input_path and not args.library:
        raise UsageError("--library is required with a scene (only the demo has a built-in library)")
    if args.resolution[0] < 16 or args.resolution[1] < 16:
        raise UsageError(f"--resolution must be at least 16 x 16, not {args.resolution}")
    return args


def render_paths(render: str) -> dict:
    stem = render[:-4] if render.lower().endswith(".png") else render
    return {"before": stem + "_before.png", "after": stem + "_after.png", "regions": stem + "_regions.png",
            "side_by_side": render}
