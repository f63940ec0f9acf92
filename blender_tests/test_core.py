"""The bpy-free core of the add-on (clutter_panel.core). Runs inside Blender or under plain pytest."""

import json
import types

import pytest

from clutter_panel.core import cli, colors, params, report, settings, tags
from clutter_panel.core import library as lib


# ---------------------------------------------------------------- params / clutter.json

def test_parse_params_validates_and_flattens_patterns():
    p = params.parse_params({"neatness": 0.5, "pattern_containment": 2, "facing_axis": "-Y", "other": 1},
                            "coll", strict=False)
    assert p == {"neatness": 0.5, "patterns": {"containment": 2.0}, "facing_axis": "-y"}
    for bad, match in (({"neatness": 2}, "neatness"), ({"edge_weight": -1}, "edge_weight"),
                       ({"notional_scale": 0}, "notional_scale"), ({"facing_axis": "up"}, "facing_axis"),
                       ({"patterns": {"nope": 1}}, "unknown pattern"), ({"neatness": "x"}, "number"),
                       ({"neatness": float("nan")}, "finite"), ({"bogus": 1}, "unknown parameter")):
        with pytest.raises(ValueError, match=match):
            params.parse_params(bad, "clutter.json")


def test_read_clutter_json(tmp_path):
    assert params.read_clutter_json(str(tmp_path)) == {}
    (tmp_path / "clutter.json").write_text(json.dumps(
        {"neatness": 0.9, "patterns": {"facing": 1.5}, "items": {"novel": {"edge_weight": 3}}}))
    p = params.read_clutter_json(str(tmp_path))
    assert p == {"neatness": 0.9, "patterns": {"facing": 1.5}, "items": {"novel": {"edge_weight": 3.0}}}
    (tmp_path / "clutter.json").write_text("{nope")
    with pytest.raises(ValueError, match="clutter.json: not valid JSON"):
        params.read_clutter_json(str(tmp_path))
    (tmp_path / "clutter.json").write_text("[1]")
    with pytest.raises(ValueError, match="JSON object"):
        params.read_clutter_json(str(tmp_path))


def test_resolve_inherits_except_edge_weight():
    chain = [{"neatness": 0.2, "patterns": {"containment": 2.0}, "edge_weight": 5.0},
             {"batch_likelihood": 0.9, "patterns": {"facing": 1.0}},
             {"neatness": 0.7}]
    r = params.resolve(chain)
    assert r["neatness"] == 0.7 and r["batch_likelihood"] == 0.9 and r["notional_scale"] == 1.0
    assert r["patterns"] == {"containment": 2.0, "facing": 1.0}
    assert r["edge_weight"] is None


# ---------------------------------------------------------------- library marshalling

def small_tree():
    books = lib.ClassNode("books", {"batch_likelihood": 0.7},
                          items=[lib.ItemNode("novel", (0.1, 0.2, 0.03), (0, 0, 0.015),
                                              [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])])
    mugs = lib.ClassNode("mugs", items=[lib.ItemNode("mug", (0.08, 0.08, 0.1), (0, 0, 0.05))])
    return lib.ClassNode("root", {"neatness": 0.3, "edge_weight": 9},
                         classes=[lib.ClassNode("stationery", classes=[books]), mugs])


def test_library_to_native_parents_first_and_root_params_pushed_down():
    nodes = lib.to_native(small_tree())
    paths = [n["path"] for n in nodes]
    assert paths == ["stationery", "stationery/books", "stationery/books/novel", "mugs", "mugs/mug"]
    for i, n in enumerate(nodes):
        parent = n["path"].rpartition("/")[0]
        assert not parent or parent in paths[:i]
    by = {n["path"]: n for n in nodes}
    assert by["stationery"]["neatness"] == 0.3 and by["mugs"]["neatness"] == 0.3
    assert "edge_weight" not in by["stationery"]  # the root's edge weight means nothing
    assert by["stationery/books"]["batch_likelihood"] == 0.7
    assert by["stationery/books/novel"]["item"] and len(by["stationery/books/novel"]["hull"]) == 4
    assert "hull" not in by["mugs/mug"]
    assert small_tree().class_paths() == ["stationery", "stationery/books", "mugs"]


def test_library_to_native_rejects_bad_items():
    tree = lib.ClassNode("r", items=[lib.ItemNode("flat", (0.1, 0.0, 0.1), (0, 0, 0))])
    with pytest.raises(ValueError, match="'flat': size"):
        lib.to_native(tree)
    with pytest.raises(ValueError, match="no items"):
        lib.to_native(lib.ClassNode("r", classes=[lib.ClassNode("empty")]))
    assert lib.clean_name("a/b ") == "a_b" and lib.clean_name("") == "unnamed"


# ---------------------------------------------------------------- tags

def test_compositions_normalise_with_warning_and_check_classes():
    w = []
    c = tags.normalise_composition([("books/", 2), ("/mugs", 2), ("books", 0)], "desk", ["books", "mugs"], w)
    assert c == {"books": 0.5, "mugs": 0.5} and len(w) == 1 and "desk" in w[0]
    w = []
    assert tags.normalise_composition([("books", 0.3), ("mugs", 0.7000000149)], "t", None, w)
    assert w == []  # single-precision noise is no warning
    with pytest.raises(ValueError, match="not in the library"):
        tags.normalise_composition([("pens", 1)], "desk", ["books"])
    with pytest.raises(ValueError, match=">= 0"):
        tags.normalise_composition([("books", -1)], "desk")
    with pytest.raises(ValueError, match="sum to 0"):
        tags.normalise_composition([("books", 0)], "desk")
    assert tags.normalise_composition([], "x") == {}


def test_region_keys_and_tag_files():
    assert tags.region_key("desk.001", 17) == "desk.001:17"
    assert tags.parse_region_key("a:b:3") == ("a:b", 3)
    with pytest.raises(ValueError):
        tags.parse_region_key("desk")
    t = tags.tags_from_json({
        "default": {"composition": {"books": 1}},
        "collections": {"Desk": {"composition": {"books": 1, "mugs": 1}, "attraction": 2, "neatness": 0.5}},
        "regions": [{"object": "desk", "polygon": 5, "enabled": False}],
    }, ["books", "mugs"], [])
    assert t["collections"]["Desk"] == {"composition": {"books": 0.5, "mugs": 0.5}, "attraction": 2.0,
                                        "neatness": 0.5}
    assert t["regions"] == [{"object": "desk", "polygon": 5, "enabled": False, "weight_scale": 1.0}]
    for bad in ({"nope": {}}, {"default": {"composition": {"books": 1}, "x": 1}}, {"regions": [{"object": "a"}]},
                {"objects": {"a": {"neatness": 3}}}):
        with pytest.raises(ValueError):
            tags.tags_from_json(bad)


# ---------------------------------------------------------------- settings

def test_settings_defaults_valid_and_kwargs():
    s = settings.Settings()
    assert s.validate() == []
    kw = s.placement_kwargs()
    assert kw["count"] == 30 and "volume" not in kw and kw["population"] == (8, 35)
    assert kw["generations"] == (8, 30) and kw["collision_shape"] == "auto" and kw["phi_degrees"] == 10.0
    assert kw["threads"] == 0
    assert kw["floor_regions"] is False and kw["min_height_above_floor"] == 0.1
    v = settings.Settings(amount_mode="volume", volume=0.5).placement_kwargs()
    assert v["volume"] == 0.5 and "count" not in v
    assert {n for n, _, _ in settings.defaults_table()} == set(s.to_dict())
    assert settings.Settings.from_dict(s.to_dict()) == s


def test_settings_report_every_problem():
    s = settings.Settings(count=-1, phi_degrees=90, population_min=40, hemisphere="moon", collision_shape="ball",
                          scene_scale=0, visibility_threshold=2, threads=-1, floor_regions=1,
                          min_height_above_floor=-1)
    errors = s.validate()
    text = " ".join(errors)
    for word in ("count", "phi_degrees", "population", "hemisphere", "collision_shape", "scene_scale",
                 "visibility_threshold", "threads", "floor_regions", "min_height_above_floor"):
        assert word in text
    with pytest.raises(ValueError):
        s.check()


# ---------------------------------------------------------------- CLI parsing

def test_cli_parse_good_and_bad(tmp_path):
    a = cli.parse(["--output", "o.blend", "--count", "12", "--seed", "4", "--population", "5", "9"])
    assert a.settings.count == 12 and a.settings.seed == 4 and a.settings.population_max == 9
    v = cli.parse(["--output", "o.blend", "--volume", "0.2", "--threads", "1"])
    f = cli.parse(["--output", "o.blend", "--floor-regions", "--min-height-above-floor", "0"])
    assert f.settings.floor_regions is True and f.settings.min_height_above_floor == 0.0
    assert cli.parse(["--output", "o.blend", "--no-floor-regions"]).settings.floor_regions is False
    assert v.settings.amount_mode == "volume" and v.settings.placement_kwargs()["threads"] == 1
    scene = tmp_path / "in.blend"
    scene.write_bytes(b"")
    bad = [
        ["--count", "3"],                                     # --output missing (only no arguments run the demo)
        ["--output", "o.blend", "--count", "3", "--volume", "1"],
        ["--output", "o.blend", "--count", "-3"],
        ["--output", "o.blend", "--count", "three"],
        ["--output", "o.txt"],
        ["--output", "o.blend", "--phi", "95"],
        ["--output", "o.blend", "--population", "9", "5"],
        ["--output", "o.blend", "--hemisphere", "moon"],
        ["--output", "o.blend", "--threads", "-1"],
        ["--output", "o.blend", "--min-height-above-floor", "-0.1"],
        ["--output", "o.blend", "--render", "x.jpg"],
        ["--output", "o.blend", "--side-by-side"],
        ["--output", "o.blend", "--tags", str(tmp_path / "missing.json")],
        ["--output", "o.blend", "--bogus"],
    ]
    for argv in bad:
        with pytest.raises(cli.UsageError):
            cli.parse(argv)
    with pytest.raises(cli.UsageError, match="refusing to overwrite"):
        cli.parse(["--output", str(scene), "--library", "L"], str(scene))
    assert cli.parse(["--output", str(scene), "--library", "L", "--overwrite"], str(scene)).overwrite
    with pytest.raises(cli.UsageError, match="--library is required"):
        cli.parse(["--output", "o.blend"], str(scene))
    assert cli.render_paths("out/demo.png")["regions"] == "out/demo_regions.png"


def test_cli_help_lists_every_option(capsys):
    with pytest.raises(SystemExit) as info:
        cli.build_parser().parse_args(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    for opt in ("--library", "--count", "--volume", "--seed", "--output", "--render", "--report", "--furniture",
                "--tags", "--overwrite", "--phi-degrees", "--visibility-use", "--population", "--collision-shape",
                "--threads", "--floor-regions", "--min-height-above-floor"):
        assert opt in out


# ---------------------------------------------------------------- report and colours

def fake_result():
    region = types.SimpleNamespace(object_name="desk", first_polygon=5, polygons=[5, 6], area=1.0,
                                   visibility=float("nan"), clearance=float("inf"), weight=1.0,
                                   centroid=[0, 0, 1], bounds_min=[0, 0, 1], bounds_max=[1, 1, 1],
                                   drop_reason=None)
    analysis = types.SimpleNamespace(regions=[region], dropped=[], warnings=["w"], seed=3)
    placed = types.SimpleNamespace(item_path="books/novel", matrix=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1],
                                                                    [0, 0, 0, 1]],
                                   position=[0, 0, 1], rotation=[1, 0, 0, 0], region=("desk", 5), batch=0,
                                   fitness=0.8, terms={"containment": 1.0}, settle_steps=40)
    rejected = [types.SimpleNamespace(item_path="mugs/mug", region=("desk", 5), reason="no fit")] * 2
    return types.SimpleNamespace(placed=[placed], rejected=rejected, warnings=[], unsettled=[],
                                 timings={"placement": 1.25}, seed=3, analysis=analysis)


def test_report_is_json_and_summary_names_reasons():
    r = fake_result()
    d = report.result_to_dict(r, {"count": 3}, ["novel.clutter"], 2.0)
    text = json.dumps(d, allow_nan=False)  # NaN/inf became null
    back = json.loads(text)
    assert back["placed"][0]["object"] == "novel.clutter" and back["placed"][0]["region"] == ["desk", 5]
    assert back["rejected_by_reason"] == {"no fit": 2}
    assert back["analysis"]["regions"][0]["visibility"] is None
    assert report.summary(r, 2.0) == "placed 1, rejected 2 (2 no fit), 2.0 s"
    assert report.summary(r) .endswith("1.2 s")


def test_colours_green_to_red():
    assert colors.weight_color(1.0) == (0.0, 1.0, 0.05, 1.0)   # most attractive: green
    assert colors.weight_color(0.0) == (1.0, 0.0, 0.05, 1.0)   # least: red
    assert colors.weight_color(5, 0) == colors.weight_color(0)
    assert colors.bucket(1.0) == colors.BUCKETS - 1 and colors.bucket(0.0) == 0
