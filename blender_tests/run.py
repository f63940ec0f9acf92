"""Run the pytest suite in blender_tests/ inside Blender.

    blender -b --factory-startup --python-exit-code 1 -P blender_tests/run.py -- [pytest args]

Blender exits with pytest's exit code (0 all passed, 1 failures, 5 nothing
collected, ...). Extra arguments after ``--`` go to pytest, e.g. ``-k desk -s``.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ADDON_DIR = os.path.join(REPO, "addon")


def main() -> int:
    if ADDON_DIR not in sys.path:
        sys.path.insert(0, ADDON_DIR)
    # Keep Python from writing __pycache__ into the repo from inside Blender.
    sys.dont_write_bytecode = True

    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []

    import pytest

    args = [
        "-p", "no:cacheprovider",  # no .pytest_cache in the repo
        "--strict-markers",
        "--strict-config",
        "-ra",
        "--rootdir", HERE,
        "-W", "error",  # warnings fail tests; add "-W ignore::..." after "--" to relax
    ]
    # Only add our folder when the caller did not name tests themselves.
    if not any(not a.startswith("-") and os.path.exists(a.split("::")[0]) for a in argv):
        args.append(HERE)
    args += argv
    return int(pytest.main(args))


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    # Blender 3.4 turns SystemExit from a -P script into its process exit code.
    sys.exit(code)
