"""The settings of the panel and the CLI: defaults, checks, native keywords (core/settings.py)."""

import pytest

from clutter_panel.core import settings


def test_settings_defaults_valid_and_kwargs():
    s = settings.Settings()
    assert s.validate() == []
    kw = s.placement_kwargs()
    assert kw["count"] == 30 and "volume" not in kw  # the rest are the core's: tests/python/test_defaults.py
    assert isinstance(kw["population"], tuple) and isinstance(kw["floor_regions"], bool)
    v = settings.Settings(amount_mode="volume", volume=0.5).placement_kwargs()
    assert v["volume"] == 0.5 and "count" not in v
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
