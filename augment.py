"""Headless Clutter: add clutter to a scene's furniture and save the result.

    blender -b [scene.blend] -P augment.py -- --library PATH_OR_COLLECTION (--count N | --volume V)
        --seed S --output out.blend [--render out.png] [--report report.json]
        [--furniture COLL] [--tags tags.json] [...]

Run with --help for every option. With no scene and no --library it builds the
embedded demo room and its procedural clutter library; with no arguments at all
(`blender -b -P augment.py`) it also writes out/demo.blend, its renders and report.
It never overwrites the input .blend unless --overwrite is given. Exit codes: 0
done (the output, and the report when asked, written), 1 the run or a write
failed, 2 bad arguments, 130 interrupted (Ctrl-C cancels at once); only 0 leaves
new files.
"""

import errno
import json
import os
import signal
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# From a checkout the package is in addon/; from the installed add-on (the zip carries this file
# inside clutter_panel/) it is this file's own folder, so its parent goes on the path.
ADDON_DIR = os.path.join(HERE, "addon") if os.path.isdir(os.path.join(HERE, "addon")) else os.path.dirname(HERE)


def _argv():
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


EXIT_FAILED, EXIT_INTERRUPTED = 1, 130


def _fail(message, code):
    message = " ".join(str(message).split())  # one line, whatever the exception said
    print(f"augment.py: error: {message}", file=sys.stderr)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


def _reason(exc):
    if isinstance(exc, OSError) and exc.strerror:
        return f"{exc.strerror}: {exc.filename}" if exc.filename else exc.strerror
    return str(exc) if isinstance(exc, (ValueError, RuntimeError)) else f"{type(exc).__name__}: {exc}"


class _Interrupt:
    """Ctrl-C: the first cancels the running job at once (from the signal handler, so no wait for the
    next poll of the main loop) and raises KeyboardInterrupt in the main thread; later ones only
    cancel again, so that they cannot cut short the cleanup the first one started. Code that Blender
    runs for us may swallow the KeyboardInterrupt (an importer's operator, Cycles' render engine):
    check() raises it again after such a step."""

    def __init__(self):
        self.job = None
        self.requested = False

    def install(self):
        signal.signal(signal.SIGINT, self._handle)

    def _handle(self, signum, frame):
        if self.job is not None:
            self.job.cancel()
        if not self.requested:
            self.requested = True
            raise KeyboardInterrupt

    def check(self):
        if self.requested:
            raise KeyboardInterrupt

    def hold(self):
        """From now on Ctrl-C only cancels: the cleanup of a failed or interrupted run must finish."""
        self.requested = True

    def restore(self):
        # Blender's own C handler was there, which Python cannot put back; ignoring Ctrl-C for the
        # moment Blender takes to exit is the nearest (the default would kill it, exit -2, not 130).
        signal.signal(signal.SIGINT, signal.SIG_IGN)


class _Outputs:
    """Every file of the run, written under a temporary name beside it until commit() renames them all
    into place. reserve() makes each temporary file (and the folders it needs) before the run starts,
    so an output that cannot be written fails it at once; discard() removes them and those folders."""

    def __init__(self, files):
        self.files = files  # what names the file ("--report") -> its path
        self.temporary = {}  # final path -> temporary path
        self.folders = []  # made by reserve(), outermost first

    def reserve(self):
        for name, path in self.files.items():
            final = os.path.abspath(path)
            folder, base = os.path.split(final)
            stem, ext = os.path.splitext(base)
            temporary = os.path.join(folder, f".{stem}.partial-{os.getpid()}{ext}")
            try:
                self._make_folders(folder)
                open(temporary, "w").close()
            except OSError as exc:
                where = f" ({exc.filename})" if exc.filename and exc.filename != temporary else ""
                _fail(f"could not write the output {name} {path}: {exc.strerror or exc}{where}", EXIT_FAILED)
            self.temporary[final] = temporary

    def _make_folders(self, folder):
        missing = []
        while not os.path.isdir(folder):
            if os.path.lexists(folder):
                raise NotADirectoryError(errno.ENOTDIR, "Not a directory", folder)
            missing.append(folder)
            folder = os.path.dirname(folder)
        for f in reversed(missing):
            os.mkdir(f)
            self.folders.append(f)

    def __getitem__(self, path):
        """Where to write the output ``path`` for now."""
        return self.temporary[os.path.abspath(path)]

    def commit(self):
        """Renames every output into place, or none: those renamed before one that fails are removed."""
        renamed = []
        try:
            for final, temporary in self.temporary.items():
                os.replace(temporary, final)
                renamed.append(final)
        except OSError:
            for final in renamed:
                os.remove(final)
            raise
        self.temporary.clear()
        self.folders.clear()

    def discard(self):
        for temporary in self.temporary.values():
            if os.path.exists(temporary):
                os.remove(temporary)
        for folder in reversed(self.folders):
            try:
                os.rmdir(folder)
            except OSError:  # not empty: something else wrote there meanwhile
                pass


def _apply_tags(tags):
    """Write a --tags file's collection, object and region tags onto those blocks (so the saved file
    keeps them); its default composition goes into the run instead (see _configure)."""
    import bpy

    from clutter_panel.properties import find_override, set_tag

    for kind, table in (("collections", bpy.data.collections), ("objects", bpy.data.objects)):
        for name, tag in tags[kind].items():
            block = table.get(name)
            if block is None:
                raise ValueError(f"--tags: {kind[:-1]} {name!r} is not in the scene")
            set_tag(block.clutter_tag, tag["composition"], tag["attraction"], tag["neatness"])
    for r in tags["regions"]:
        obj = bpy.data.objects.get(r["object"])
        if obj is None:
            raise ValueError(f"--tags: region object {r['object']!r} is not in the scene")
        o = find_override(obj, r["polygon"], create=True)
        o.enabled, o.weight_scale = r["enabled"], r["weight_scale"]
        o.composition.clear()
        o.use_composition = bool(r.get("composition"))
        for path, w in (r.get("composition") or {}).items():
            row = o.composition.add()
            row.class_path, row.weight = path, w


def main(argv):
    if ADDON_DIR not in sys.path:
        sys.path.insert(0, ADDON_DIR)
    import bpy

    from clutter_panel.core import cli

    input_path = bpy.data.filepath
    try:
        args = cli.parse(argv, input_path)
    except cli.UsageError as exc:
        cli.build_parser().print_usage(sys.stderr)
        _fail(str(exc), cli.EXIT_USAGE)
    except ImportError as exc:  # the options' defaults and choices are the compiled module's
        _fail(str(exc), EXIT_FAILED)
    interrupt = _Interrupt()
    outputs = _Outputs(cli.outputs(args))
    try:
        interrupt.install()
        outputs.reserve()
        return _run(args, input_path, interrupt, outputs)
    except KeyboardInterrupt:
        interrupt.hold()
        if interrupt.job is not None:
            interrupt.job.cancel()
            interrupt.job.wait()
            interrupt.job.discard()
        _fail("interrupted: nothing was written", EXIT_INTERRUPTED)
    except SystemExit:
        interrupt.hold()
        raise
    except BaseException as exc:  # noqa: BLE001 (Blender's -P would print it and exit 0)
        interrupt.hold()
        _fail(_reason(exc), EXIT_FAILED)
    finally:
        interrupt.hold()
        outputs.discard()
        interrupt.restore()


def _run(args, input_path, interrupt, outputs):
    scene, run, built = _configure(args, input_path)
    t0 = time.perf_counter()
    picture = _pictures(args, scene, run, outputs, interrupt)
    job = _augment(args, scene, run, interrupt, picture)
    return _write_results(args, input_path, scene, job, built, t0, outputs, interrupt, picture)


def _pictures(args, scene, run, outputs, interrupt):
    """picture(kind, show_clutter, show_regions) renders --render's picture of that kind."""
    import bpy

    from clutter_panel import gathering, render

    from clutter_panel.core import cli

    paths = cli.render_paths(args.render)
    engine = {"cycles": "CYCLES", "eevee": "BLENDER_EEVEE"}.get(args.engine, "BLENDER_WORKBENCH")

    def picture(kind, show_clutter, show_regions):
        furniture, _ = gathering.gather_furniture(scene, bpy.context.view_layer, run)
        render.render_still(scene, outputs[paths[kind]], furniture, run.output_collection, args.resolution, engine,
                            show_clutter, show_regions)
        interrupt.check()

    return picture


def _configure(args, input_path):
    """The scene to augment and the run the options describe: returns (scene, run, the demo built or
    None). What the options leave out is the scene's own choice (its panel's, read, never written)."""
    import dataclasses

    import bpy

    from clutter_panel.core import cli

    if not input_path:
        # No scene given: start from an empty one, not the startup file's cube, camera and light.
        bpy.ops.wm.read_homefile(use_empty=True)
    import clutter_panel
    if not hasattr(bpy.types.Scene, "clutter"):
        clutter_panel.register()
    from clutter_panel import demo, native
    from clutter_panel.core import tags as core_tags
    from clutter_panel.run import CompositionRow, Run

    try:
        native.load()
    except ImportError as exc:
        _fail(str(exc), 1)

    scene = bpy.context.scene
    built = None
    if not input_path:
        built = demo.build(scene, with_library=not args.library)
    chosen = {"settings": args.settings}  # the demo's own settings too are the options'
    # Library: a folder on disk, else a collection of that name.
    if args.library:
        if os.path.isdir(args.library):
            chosen.update(library_source="FOLDER", library_folder=os.path.abspath(args.library))
        elif args.library in bpy.data.collections:
            chosen.update(library_source="COLLECTION", library_collection=bpy.data.collections[args.library])
        else:
            _fail(f"--library {args.library!r} is neither a folder nor a collection in the scene", cli.EXIT_USAGE)
    if args.furniture:
        coll = bpy.data.collections.get(args.furniture)
        if coll is None:
            _fail(f"--furniture: no collection named {args.furniture!r}", cli.EXIT_USAGE)
        chosen["furniture_collection"] = coll
    elif built is None:
        chosen["furniture_collection"] = None
    out_coll = bpy.data.collections.get(args.output_collection)
    if out_coll is None:
        out_coll = bpy.data.collections.new(args.output_collection)
        scene.collection.children.link(out_coll)
    chosen["output_collection"] = out_coll
    if args.tags:
        try:
            with open(args.tags, "r", encoding="utf-8") as fh:
                data = json.load(fh)
            tags = core_tags.tags_from_json(data)
            _apply_tags(tags)
        except (ValueError, OSError) as exc:  # json.JSONDecodeError is a ValueError
            _fail(f"--tags {args.tags}: {exc}", cli.EXIT_USAGE)
        chosen["default_composition"] = tuple(CompositionRow(path, w)
                                              for path, w in tags["default"]["composition"].items())
    return scene, dataclasses.replace(Run.from_props(scene.clutter), **chosen), built


def _augment(args, scene, run, interrupt, picture):
    """Runs Augment (and the before and regions renders); returns the finished job."""
    import bpy

    from clutter_panel import augment_job, regions

    try:
        job = augment_job.AugmentJob(bpy.context, run)
        interrupt.job = job
        steps = job.prepare_steps()
        try:
            for _ in steps:  # a step is a file of a folder library, whose importer may swallow Ctrl-C
                interrupt.check()
                print(f"Clutter: {job.stage}", flush=True)  # a line a file: a long import is not silent
        except Exception:
            job.discard()
            raise
        finally:
            steps.close()  # an interrupt: the import removes what it made
        print(f"Clutter: placing clutter on {len(job.furniture_names)} furniture objects", flush=True)
        job.start()
        last = -1.0
        while not job.done:
            job.wait(0.5)
            p = job.progress
            if p - last >= 0.1 or job.done:
                print(f"Clutter: {p:.0%}", flush=True)
                last = p
        if job.cancelled or job.error is not None:
            job.discard()
            raise job.error or RuntimeError("cancelled")
        interrupt.job = None  # the core has finished: nothing left to cancel
        print("Clutter: writing the result", flush=True)
        job.finish()
        # The regions are the result's own analysis: the list the saved file's panel shows, and the
        # picture's colours (taken now with the clutter hidden, so it is what the scene was before).
        analysis = job.result.analysis
        print(f"Clutter: {len(analysis.regions)} regions kept, {len(analysis.dropped)} dismissed")
        regions.show_regions(bpy.context, scene.clutter, job.record.settings, analysis, job.objects,
                             build_preview=bool(args.render))
        if args.render:
            picture("before", show_clutter=False, show_regions=False)
            picture("regions", show_clutter=False, show_regions=True)
            from clutter_panel import preview
            preview.remove()
    except Exception as exc:  # any failure of the run exits 1, never 0 with a traceback
        _fail(_reason(exc), EXIT_FAILED)
    return job


def _write_results(args, input_path, scene, job, built, t0, outputs, interrupt, picture):
    """The after render, the annotations, the report and the output file, all under their temporary
    names, then renamed into place together; returns 0."""
    import bpy

    from clutter_panel import gathering

    from clutter_panel.core import cli

    print("Clutter: " + job.summary)
    for w in job.warnings:
        print("warning: " + w)
    paths = cli.render_paths(args.render)
    if args.render:
        picture("after", show_clutter=True, show_regions=False)
        if args.side_by_side:
            from clutter_panel import render
            render.side_by_side(outputs[paths["before"]], outputs[paths["after"]], outputs[args.render])
    if args.annotations or args.instance_pass:  # ids go into the saved .blend: label before saving
        from clutter_panel import annotations
        try:
            annotations.label(bpy.context, job, input_path, args.annotations and outputs[args.annotations],
                              args.instance_pass and outputs[args.instance_pass],
                              {"output": os.path.abspath(args.output), "seconds": job.seconds,
                               "instance_pass": args.instance_pass and os.path.abspath(args.instance_pass)},
                              args.resolution)
        except (OSError, RuntimeError) as exc:
            _fail(f"could not write the annotations: {_reason(exc)}", EXIT_FAILED)
        interrupt.check()  # Cycles' engine swallows a Ctrl-C during the instance pass
    if args.pack_textures:
        from clutter_panel import library_io
        library, _ = gathering.library_collection(job.record, create=False)
        if library is not None:
            library_io.pack_images(library)
    try:
        if args.report:
            report = job.report_dict()
            report.update({
                "input": input_path or None,
                "output": os.path.abspath(args.output),
                "renders": {k: os.path.abspath(v) for k, v in paths.items()
                            if k != "side_by_side" or args.side_by_side},
                "demo": built is not None,
                "total_seconds": time.perf_counter() - t0,
            })
            with open(outputs[args.report], "w", encoding="utf-8") as fh:
                json.dump(report, fh, indent=1)
        job.record.write_to(scene.clutter)  # the saved file's Redo and Clear take this run's choices
        os.remove(outputs[args.output])  # else Blender keeps the reserved empty file as a .blend1
        result = bpy.ops.wm.save_as_mainfile(filepath=outputs[args.output], copy=True)
        if "FINISHED" not in result:
            raise OSError(f"Blender could not save {args.output}")
        interrupt.check()
        interrupt.restore()  # the run now ends 0: a Ctrl-C would exit 130 with the outputs in place
        outputs.commit()
    except (OSError, RuntimeError) as exc:  # Blender's save raises RuntimeError
        _fail(f"could not write the output: {_reason(exc)}", EXIT_FAILED)
    print(f"Clutter: saved {args.output}")
    if args.report:
        print(f"Clutter: report {args.report}")
    return 0


if __name__ == "__main__":
    code = main(_argv())
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)  # Blender turns a -P script's SystemExit into its exit code
