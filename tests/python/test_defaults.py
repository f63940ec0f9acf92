"""One owner for each default: the core's structs, as clutter_native.defaults() exposes them.

The module's defaults are what it uses when a keyword is left out (giving them changes nothing);
the add-on's Settings, the CLI and the hand-written stubs (clutter_native.pyi) agree with them;
and the names of the patterns and choices are the module's everywhere they are read.
"""

from __future__ import annotations

import ast
import dataclasses
import math
import os
import re

import pytest

import clutter_native as cn
from clutter_meshes import box
from clutter_panel.core import cli, params, settings

HERE = os.path.dirname(os.path.abspath(__file__))
STUBS = os.path.join(HERE, "..", "..", "python_bindings", "clutter_native.pyi")

# The paper's eight patterns (3.4), in its order: the one spelling outside the module, to check it.
PAPER_PATTERNS = ("containment", "positional", "default_orientation", "orientation_conformity",
                  "boundary_alignment", "disruption", "attractor", "facing")
# place_clutter's own keywords; the rest of "settings" are analyse_scene's, which it also takes.
PLACEMENT_ONLY = {"population", "generations", "collision_shape"}


def scene():
    """A desk, a small box on it (under min_area) and a shelf above, so that the analysis
    settings decide what is kept."""
    return [box((0, 0, 0), (1.2, 0.6, 0.75), name="desk"),
            box((0.1, 0.1, 0.75), (0.15, 0.15, 0.8), name="dice"),
            box((0, 0.5, 1.2), (1.2, 0.6, 1.22), name="shelf")]


LIBRARY = [dict(path="books"),
           dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03), centre_offset=(0, 0, 0.015)),
           dict(path="mugs"),
           dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1), centre_offset=(0, 0, 0.05))]


def summary(analysis):
    kept = [(r.id, r.area, r.visibility, r.clearance, r.weight) for r in analysis.regions]
    return kept, [(r.id, r.drop_reason) for r in analysis.dropped]


def placements(result):
    return [(p.item_path, p.matrix.tobytes(), p.terms) for p in result.placed], list(result.rejected)


def analysis_defaults():
    return {k: v for k, v in cn.defaults()["settings"].items() if k not in PLACEMENT_ONLY}


def test_defaults_is_a_fresh_dict_of_four_parts():
    d = cn.defaults()
    assert set(d) == {"settings", "class", "tag", "region_override"}
    d["settings"]["phi_degrees"] = 45.0
    assert cn.defaults()["settings"]["phi_degrees"] != 45.0


def test_pattern_names_are_the_papers_and_name_each_placed_items_terms():
    assert cn.PATTERN_NAMES == PAPER_PATTERNS
    assert tuple(cn.defaults()["class"]["patterns"]) == PAPER_PATTERNS
    result = cn.place_clutter([scene()[0]], LIBRARY, count=2, seed=1, population=(4, 4), generations=(3, 3))
    assert result.placed and all(tuple(p.terms) == PAPER_PATTERNS for p in result.placed)


def test_analysis_defaults_are_what_analyse_scene_uses_when_left_out():
    implicit = cn.analyse_scene(scene())
    explicit = cn.analyse_scene(scene(), **analysis_defaults())
    assert summary(explicit) == summary(implicit)
    assert implicit.regions and implicit.dropped  # the settings had something to decide
    # Every default is a keyword analyse_scene takes (it refuses unknown ones).
    with pytest.raises(ValueError, match="unknown setting 'phi'"):
        cn.analyse_scene(scene(), phi=10)


def test_placement_defaults_are_what_place_clutter_uses_when_left_out():
    implicit = cn.place_clutter(scene(), LIBRARY, count=3)
    explicit = cn.place_clutter(scene(), LIBRARY, count=3, **cn.defaults()["settings"])
    assert implicit.placed and placements(explicit) == placements(implicit)


def test_class_tag_and_override_defaults_are_what_the_core_uses_when_unset():
    d = cn.defaults()
    root = {k: v for k, v in d["class"].items() if v is not None}
    library = [dict(LIBRARY[0], **root)] + LIBRARY[1:]  # set on a class: inherited by its items
    desk = scene()[0]
    tags = {"default": dict(d["tag"]),
            "regions": [dict(object="desk", polygon=1, **d["region_override"])]}
    common = dict(count=3, seed=4, population=(4, 6), generations=(3, 4))
    implicit = cn.place_clutter([desk], LIBRARY, **common)
    explicit = cn.place_clutter([desk], library, tags, **common)
    assert implicit.placed and placements(explicit) == placements(implicit)
    assert d["class"]["edge_weight"] is None and d["class"]["carries"] is None  # "count the items", "the mesh says"


def test_settings_take_the_cores_defaults():
    s = settings.Settings()
    core = cn.defaults()["settings"]
    kwargs = s.placement_kwargs()
    kwargs.pop("count")
    assert kwargs == {k: v for k, v in core.items() if k in kwargs}
    # Every core setting the panel and the CLI offer; weld_tolerance is the module's alone.
    assert set(core) - set(kwargs) == {"weld_tolerance"}
    for name in ("visibility_use", "hemisphere", "collision_shape"):
        assert settings.choices(name) == cn.CHOICES[name]
        assert tuple(settings.Settings.CHOICE_TEXT[name]) == cn.CHOICES[name]  # a label for each, in order
    with pytest.raises(AttributeError):
        settings.NO_SUCH_CONSTANT


def test_the_schema_names_every_default_in_its_order():
    schema = cn.settings_schema()
    core = cn.defaults()["settings"]
    assert [s["name"] for s in schema] == list(core)
    for s in schema:
        assert same(s["default"], core[s["name"]]), s["name"]
        assert s["label"] and len(s["help"]) > 30, s["name"]
        assert s["scope"] == ("placement" if s["name"] in PLACEMENT_ONLY else "analysis"), s["name"]
        assert (s["choices"] is not None) == (s["type"] == "choice")
        if s["choices"]:
            assert tuple(c["name"] for c in s["choices"]) == cn.CHOICES[s["name"]]


def outside(spec):
    """A value just outside each bound of ``spec``."""
    def beyond(bound, is_open, direction):
        if spec["type"] in ("whole", "range"):
            return bound + direction
        return bound if is_open else math.nextafter(bound, direction * math.inf)
    values = [beyond(spec["min"], spec["min_open"], -1)] if spec["min"] is not None else []
    values += [beyond(spec["max"], spec["max_open"], 1)] if spec["max"] is not None else []
    return [(v, v) if spec["type"] == "range" else v for v in values]


def test_the_core_checks_each_bound_of_the_schema():
    assert cn.check_settings(cn.defaults()["settings"]) == []
    checked = 0
    for spec in cn.settings_schema():
        for value in outside(spec):
            problems = cn.check_settings({spec["name"]: value})
            assert len(problems) == 1 and problems[0].startswith(spec["name"] + " must"), (spec["name"], problems)
            with pytest.raises(ValueError, match=spec["name"]):
                cn.place_clutter([box()], LIBRARY, count=1, **{spec["name"]: value})
            checked += 1
        if spec["type"] in ("flag", "choice"):
            assert cn.check_settings({spec["name"]: 2})[0].startswith(spec["name"] + " must")
    assert checked >= 20
    assert cn.check_settings({"no_such": 1}) == ["unknown setting 'no_such'"]
    assert cn.check_settings({"population": (9, 5)}) == ["population must have minimum <= maximum, got (9, 5)"]
    # The seed's range is what the panel's IntProperty, a C int, holds.
    assert [s["max"] for s in cn.settings_schema() if s["name"] == "seed"] == [2**31 - 1]


def test_settings_are_the_schemas_fields_and_the_cores_check():
    names = [f.name for f in dataclasses.fields(settings.Settings)]
    offered = [s for s in cn.settings_schema() if s["section"]]
    assert names == list(settings.AMOUNT) + [f for s in offered for f in settings.fields_of(s)]
    assert {s["name"] for s in cn.settings_schema()} - {s["name"] for s in offered} == {"weld_tolerance"}
    s = settings.Settings(phi_degrees=90, population_min=40)
    assert s.validate() == cn.check_settings({"phi_degrees": 90, "population": (40, 35)})
    assert len(s.validate()) == 2


def test_cli_options_default_to_the_cores_and_say_so():
    assert cli.parse(["--output", "o.blend"]).settings == settings.Settings()
    text = " ".join(cli.build_parser().format_help().split())
    core = cn.defaults()["settings"]
    assert f"(default {core['phi_degrees']})" in text and f"(default {core['hemisphere']})" in text
    population = " ".join(map(str, core["population"]))
    assert f"(default {population})" in text
    for name in ("visibility_use", "hemisphere", "collision_shape"):
        assert "{" + ",".join(cn.CHOICES[name]) + "}" in text


def test_class_parameters_read_the_cores_names():
    assert params.pattern_names() == cn.PATTERN_NAMES
    assert params.facing_axes() == cn.CHOICES["facing_axis"]
    assert params.parse_params({"pattern_facing": 2, "facing_axis": "-Y"}, "x") == {
        "patterns": {"facing": 2.0}, "facing_axis": "-y"}
    with pytest.raises(ValueError, match="known: " + ", ".join(PAPER_PATTERNS)):
        params.parse_params({"patterns": {"tidiness": 1}}, "x")


# ---------------------------------------------------------------- the stubs

def stub_functions():
    with open(STUBS, encoding="utf-8") as fh:
        tree = ast.parse(fh.read())
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}, tree


def keyword_defaults(fn):
    args = fn.args
    positional = args.posonlyargs + args.args
    pairs = list(zip(positional[len(positional) - len(args.defaults):], args.defaults))
    pairs += [(a, d) for a, d in zip(args.kwonlyargs, args.kw_defaults) if d is not None]
    return {a.arg: ast.literal_eval(d) for a, d in pairs}


def same(a, b):
    return type(a) is type(b) and a == b


def test_stub_defaults_are_the_cores():
    functions, _ = stub_functions()
    core = cn.defaults()["settings"]
    analyse = keyword_defaults(functions["analyse_scene"])
    for name in ("tags", "library", "context"):
        assert analyse.pop(name) is None
    assert set(analyse) == set(analysis_defaults()), "the stubs list every analysis setting, no other"
    wrong = {k: (v, core[k]) for k, v in analyse.items() if not same(v, core[k])}
    assert not wrong, f"clutter_native.pyi's analyse_scene defaults differ from the core's: {wrong}"
    place = keyword_defaults(functions["place_clutter"])
    for name in ("tags", "count", "volume", "context"):
        assert place.pop(name) is None
    assert place.pop("attractors") == ()
    assert place.pop("fixed") == ()
    assert set(place) == PLACEMENT_ONLY | {"seed"}
    wrong = {k: (v, core[k]) for k, v in place.items() if not same(v, core[k])}
    assert not wrong, f"clutter_native.pyi's place_clutter defaults differ from the core's: {wrong}"
    assert "defaults" in functions


def test_stub_names_of_patterns_and_choices_are_the_modules():
    _, tree = stub_functions()
    docs = {}
    for node, following in zip(tree.body, tree.body[1:]):
        if isinstance(node, ast.AnnAssign) and isinstance(following, ast.Expr):
            docs[node.target.id] = following.value.value
    listed = re.findall(r"\w+", docs["PATTERN_NAMES"].split(":")[1].split(".")[0])
    assert tuple(listed) == cn.PATTERN_NAMES
    for name, values in cn.CHOICES.items():
        found = re.search(re.escape(name) + r" \(([^)]*)\)", " ".join(docs["CHOICES"].split()))
        assert found, f"the stubs' CHOICES do not list {name}"
        assert tuple(re.findall(r'"([^"]+)"', found.group(1))) == values


# ---------------------------------------------------------------- the README

README = os.path.join(HERE, "..", "..", "README.md")


def readme_value(text):
    """A default as the README writes it: 10, 0.01, "auto", auto, (8, 35), 8 35, False, off, none."""
    t = text.strip().strip("`")
    words = {"False": False, "off": False, "True": True, "on": True, "None": None, "none": None}
    if t in words:
        return words[t]
    if re.fullmatch(r"\d+ \d+", t):
        return tuple(int(w) for w in t.split())
    try:
        return ast.literal_eval(t)
    except (ValueError, SyntaxError):
        return t


def test_readme_says_the_cores_defaults():
    with open(README, encoding="utf-8") as fh:
        text = fh.read()
    core = cn.defaults()
    said = {}  # (table, name) -> default, from the tables of analyse_scene, place_clutter and Settings
    for row in re.findall(r"^\| `?([a-z_, ]+?)`? \| (?:[^|]+ \| `--[^|]+ \| )?([^|]+) \|", text, re.M):
        said.setdefault(row[0].strip(), []).append(readme_value(row[1]))
    checked = 0
    for name, value in core["settings"].items():
        for found in said.get(name, []) + said.get(f"{name}_min, {name}_max", []):
            assert found == value, f"the README gives {name} the default {found!r}, the core {value!r}"
            checked += 1
    assert checked >= 2 * len(core["settings"]) - 1  # the module's tables and the Settings table (no weld_tolerance)
    classes = dict(re.findall(r"`(\w+)`(?: C_N)? \(([\d.]+|none)\)", " ".join(text.split())))
    expected = {k: v for k, v in core["class"].items() if k != "patterns"}
    expected.update(core["class"]["patterns"])
    for name, value in expected.items():
        if name in classes:
            assert readme_value(classes[name]) == value, f"the README gives class parameter {name} {classes[name]}"
    assert set(PAPER_PATTERNS) | {"neatness", "batch_likelihood", "notional_scale", "facing_axis"} <= set(classes)
