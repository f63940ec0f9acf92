"""Clutter's batch runner: a manifest of scenes x seeds x settings, run on Dask distributed.

``manifest`` reads and expands the manifest into jobs, ``worker`` runs one job (a Blender
subprocess) wherever Dask puts it, ``runner`` drives the cluster and reports progress, and
``summary`` writes the CSV and JSON of every job. ``python3 -m clutter_batch --help`` (or
scripts/batch.sh) is the command.
"""
