"""The JSON report and the one-line summary of a result (core/report.py)."""

import json
import types

from clutter_panel.core import report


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
