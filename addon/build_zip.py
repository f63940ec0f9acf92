"""Build an installable add-on zip that contains the compiled module.

    /usr/bin/python3 addon/build_zip.py [--output dist/clutter_panel.zip]

It writes two zips of the same files (Python sources, blender_manifest.toml,
the clutter_native*.so that CMake built into the package, and augment.py, so
``blender -b -P <add-on folder>/augment.py`` runs from the installed add-on):

* dist/clutter_panel.zip holds the folder clutter_panel/, the layout of a
  legacy add-on ("Install..." in Blender 3.4 to 4.1's add-on preferences);
* dist/clutter_panel_extension.zip holds the files at its root with the
  manifest, the layout of a Blender 4.2+ extension ("Install from Disk").

It fails when the module is missing, since the add-on is useless without.
"""

import argparse
import os
import sys
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "clutter_panel")
SKIP_DIRS = {"__pycache__"}
SKIP_SUFFIXES = (".pyc", ".pyo")
# The headless entry goes in too, so the CLI runs from the installed add-on without a checkout.
AUGMENT = os.path.join(os.path.dirname(HERE), "augment.py")


def files():
    for root, dirs, names in os.walk(PACKAGE):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS)
        for name in sorted(names):
            if not name.endswith(SKIP_SUFFIXES):
                yield os.path.join(root, name)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=os.path.join(os.path.dirname(HERE), "dist", "clutter_panel.zip"))
    args = parser.parse_args(argv)
    modules = [f for f in os.listdir(PACKAGE) if f.startswith("clutter_native.") and f.endswith(".so")]
    if not modules:
        print(f"build_zip: no compiled clutter_native*.so in {PACKAGE}; build the project first", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    extension = os.path.splitext(args.output)[0] + "_extension.zip"
    for out, prefix in ((args.output, "clutter_panel"), (extension, "")):
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zf:
            for path in files():
                zf.write(path, os.path.join(prefix, os.path.relpath(path, PACKAGE)))
            zf.write(AUGMENT, os.path.join(prefix, "augment.py"))
        print(f"build_zip: wrote {out} with {', '.join(modules)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
