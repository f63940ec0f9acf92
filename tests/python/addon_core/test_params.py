"""Class parameters: clutter.json and collection properties parsed, checked and inherited (core/params.py)."""

import json

import pytest

from clutter_panel.core import params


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


# ---------------------------------------------------------------- carries

@pytest.mark.parametrize(
    "value, parsed",
    [(True, True), (False, False), (1, True), (0, False), ("true", True), ("False", False),
     ("1", True), ("0", False), ("yes", True), ("no", False), (" TRUE ", True)],
)
def test_parse_params_reads_carries(value, parsed):
    assert params.parse_params({"carries": value}, "clutter.json") == {"carries": parsed}


@pytest.mark.parametrize("value", [None, "", "auto", "AUTO", " auto "])
def test_parse_params_leaves_carries_unset_for_auto(value):
    assert params.parse_params({"carries": value}, "clutter.json") == {}


@pytest.mark.parametrize("value", ["x", 2, -1, 0.5, "maybe", [True], {"a": 1}])
def test_parse_params_rejects_other_carries(value):
    with pytest.raises(ValueError, match="carries"):
        params.parse_params({"carries": value}, "clutter.json")
