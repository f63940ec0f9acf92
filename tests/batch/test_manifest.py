"""The manifest: TOML and JSON alike, expansion to scene x seed x setting, names and hashes,
and a clear error for each kind of bad input (checked with augment.py's own parser)."""

from __future__ import annotations

import json

import pytest

from clutter_batch import manifest

TOML = """
output = "out"
scenes = ["scenes/*.blend", "@demo"]
library = "models"
count = 5
seeds = {start = 2, stop = 5}
[render]
instance_pass = true
[[settings]]
phi = 12
[[settings]]
population = [8, 20]
floor_regions = true
"""


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "scenes").mkdir()
    for name in ("office", "kitchen"):
        (tmp_path / "scenes" / f"{name}.blend").write_bytes(b"BLENDER")
    (tmp_path / "models").mkdir()
    return tmp_path


def write(folder, text, name="batch.toml"):
    path = folder / name
    path.write_text(text)
    return str(path)


def test_expands_scene_by_seed_by_setting(folder):
    man = manifest.load(write(folder, TOML))
    assert len(man.jobs) == 3 * 3 * 2  # kitchen, office, demo x seeds 2, 3, 4 x two settings
    assert man.output == str(folder / "out")
    scenes = {j.scene for j in man.jobs}
    assert scenes == {str(folder / "scenes" / "kitchen.blend"), str(folder / "scenes" / "office.blend"), None}
    assert {j.seed for j in man.jobs} == {2, 3, 4}
    hashes = {j.settings_hash for j in man.jobs}
    assert len(hashes) == 2
    job = next(j for j in man.jobs if j.scene and j.scene.endswith("office.blend") and j.seed == 3
               and "--phi" in j.options)
    assert job.name == f"office_s3_{job.settings_hash}"
    assert job.options == ["--library", str(folder / "models"), "--count", "5", "--phi", "12"]
    other = next(j for j in man.jobs if "--population" in j.options)
    assert other.options[-4:] == ["--floor-regions", "--population", "8", "20"]
    assert all(j.instance_pass and not j.render_images for j in man.jobs)
    assert len({j.name for j in man.jobs}) == len(man.jobs)


def test_json_manifest_gives_the_same_jobs(folder):
    data = {"output": "out", "scenes": ["scenes/*.blend", "@demo"], "library": "models", "count": 5,
            "seeds": {"start": 2, "stop": 5}, "render": {"instance_pass": True},
            "settings": [{"phi": 12}, {"population": [8, 20], "floor_regions": True}]}
    a = manifest.load(write(folder, TOML))
    b = manifest.load(write(folder, json.dumps(data), "batch.json"))
    assert [j.to_dict() for j in a.jobs] == [j.to_dict() for j in b.jobs]


def test_hash_follows_what_changes_the_output(folder):
    base = {"output": "out", "scenes": ["@demo"], "seeds": [1, 2], "count": 4}

    def h(**change):
        return manifest.from_dict(dict(base, **change), str(folder)).jobs[0].settings_hash

    first = h()
    assert h() == first and h(seeds=[1]) == first  # the seed is in the name, not the hash
    assert h(count=5) != first
    assert h(settings={"phi": 11}) != first
    assert h(render={"instance_pass": True}) != first
    tags = folder / "tags.json"
    tags.write_text('{"default": {"composition": {}}}')
    with_tags = h(tags="tags.json")
    tags.write_text('{"default": {"composition": {"books": 1}}}')
    assert h(tags="tags.json") != with_tags  # edited tags are new jobs


def test_setting_count_overrides_the_top_level_amount(folder):
    man = manifest.from_dict({"output": "o", "scenes": ["@demo"], "seeds": [0], "count": 4,
                              "settings": [{}, {"volume": 0.05}]}, str(folder))
    assert man.jobs[0].options == ["--count", "4"]
    assert man.jobs[1].options == ["--volume", "0.05"]


def test_a_missing_scene_is_a_job_but_an_empty_glob_is_an_error(folder):
    man = manifest.from_dict({"output": "o", "scenes": ["gone.blend"], "library": "models", "seeds": [0]},
                             str(folder))
    assert [j.scene for j in man.jobs] == [str(folder / "gone.blend")]  # its worker reports it failed
    with pytest.raises(manifest.ManifestError, match="no file matches 'nothing/\\*.blend'"):
        manifest.from_dict({"output": "o", "scenes": ["nothing/*.blend"], "seeds": [0]}, str(folder))


def test_same_file_name_in_two_folders_gets_distinct_jobs(folder):
    (folder / "b").mkdir()
    (folder / "b" / "office.blend").write_bytes(b"BLENDER")
    man = manifest.from_dict({"output": "o", "scenes": ["scenes/office.blend", "b/office.blend"],
                              "library": "models", "seeds": [0]}, str(folder))
    names = [j.name for j in man.jobs]
    assert len(set(names)) == 2 and all(n.startswith("office-") for n in names)


@pytest.mark.parametrize("change, message", [
    ({"sceens": ["@demo"]}, "unknown field sceens"),
    ({"seeds": []}, "seeds is empty"),
    ({"seeds": [1, 1]}, "seed twice"),
    ({"seeds": {"start": 0}}, "seeds as a range"),
    ({"seeds": ["a"]}, "seeds\\[\\] must be an integer"),
    ({"count": 3, "volume": 1.0}, "count or volume, not both"),
    ({"settings": {"phii": 3}}, "settings\\[0\\]: unrecognized arguments: --phii 3"),
    ({"settings": {"count": -2}}, "settings\\[0\\]: .*count"),
    ({"settings": {"output": "x.blend"}}, "'output' is set by the batch"),
    ({"settings": [{"phi": 3}, {"phi": 3}]}, "two settings entries are the same"),
    ({"render": {"colour": True}}, "render: unknown field colour"),
    ({"render": {"side_by_side": True}}, "side_by_side needs render.images"),
    ({"timeout": 0}, "timeout must be a finite number of seconds above 0"),
    ({"timeout": float("nan")}, "timeout must be a finite number"),
    ({"timeout": float("inf")}, "timeout must be a finite number"),
    ({"seeds": [3, -1]}, r"seed must be a whole number in \[0, 2147483647\], got -1"),
    ({"seeds": {"start": -2, "stop": 2}}, r"seed must be a whole number in \[0, 2147483647\], got -2"),
    ({"threads": 100000}, "threads must be a whole number in .*, got 100000"),
    ({"count": 2000000}, "count must be a whole number in .*, got 2000000"),
    ({"settings": [{}, {"count": 2000000}]}, "settings\\[1\\]: count must be a whole number in .*, got 2000000"),
    ({"seeds": {"start": 0, "stop": 10**12}}, "1,000,000,000,000 seeds is more than a batch runs"),
    ({"seeds": {"start": 0, "stop": 60000}, "settings": [{"phi": 10}, {"phi": 20}]},
     "1 scenes x 60,000 seeds x 2 settings is more than a batch runs"),
    ({"scenes": ["x.blend"]}, "--library is required with a scene"),
])
def test_bad_manifests_name_the_field(folder, change, message):
    data = dict({"output": "o", "scenes": ["@demo"], "seeds": [0]}, **change)
    data = {k: v for k, v in data.items() if not (k == "scenes" and "sceens" in change)}
    with pytest.raises(manifest.ManifestError, match=message):
        manifest.from_dict(data, str(folder))


def test_unreadable_manifests(folder):
    with pytest.raises(manifest.ManifestError, match="No such file"):
        manifest.load(str(folder / "none.toml"))
    with pytest.raises(manifest.ManifestError, match="a .toml or a .json"):
        manifest.load(write(folder, "x", "batch.yaml"))
    with pytest.raises(manifest.ManifestError, match="batch.toml"):
        manifest.load(write(folder, "output = [", "batch.toml"))
