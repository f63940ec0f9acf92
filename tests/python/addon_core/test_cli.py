"""augment.py's argument parsing: good and bad arguments, help (core/cli.py)."""

import pytest

from clutter_panel.core import cli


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
