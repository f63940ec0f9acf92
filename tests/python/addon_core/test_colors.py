"""Region weights as preview colours, green to red (core/colors.py)."""

from clutter_panel.core import colors


def test_colours_green_to_red():
    assert colors.weight_color(1.0) == (0.0, 1.0, 0.05, 1.0)   # most attractive: green
    assert colors.weight_color(0.0) == (1.0, 0.0, 0.05, 1.0)   # least: red
    assert colors.weight_color(5, 0) == colors.weight_color(0)
    assert colors.bucket(1.0) == colors.BUCKETS - 1 and colors.bucket(0.0) == 0
