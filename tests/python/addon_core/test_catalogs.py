"""Asset catalog files and the mapping of catalog paths to class paths."""

import pytest

from clutter_panel.core import catalogs

TEXT = """# This is an Asset Catalog Definition file for Blender.
#
# Empty lines and lines starting with `#` will be ignored.

VERSION 1

313ea471-7c21-4d5b-a1c9-6e8d5d1a0b11:Clutter/stationery/books:Clutter-stationery-books
0d1b7c3e-21aa-4f8e-9a55-0a6f4b2f7c22:Clutter/kitchen:Clutter-kitchen
9f2c2d64-5c1b-4f4b-8d6e-3b1e2c4d5e33:Props:Props
"""


def test_a_catalog_file_gives_each_uuid_its_path():
    got = catalogs.parse_catalogs(TEXT)
    assert got == {"313ea471-7c21-4d5b-a1c9-6e8d5d1a0b11": "Clutter/stationery/books",
                   "0d1b7c3e-21aa-4f8e-9a55-0a6f4b2f7c22": "Clutter/kitchen",
                   "9f2c2d64-5c1b-4f4b-8d6e-3b1e2c4d5e33": "Props"}
    assert catalogs.catalog_paths(got) == ["Clutter", "Clutter/kitchen", "Clutter/stationery",
                                           "Clutter/stationery/books", "Props"]


@pytest.mark.parametrize("text, match", [
    ("VERSION 2\n", "version 2 is not supported"),
    ("VERSION 1\nnot a catalog line\n", "line 2: not a catalog line"),
    ("abc:Clutter:Clutter\n", "no VERSION line"),
])
def test_a_bad_catalog_file_is_refused_naming_it(text, match):
    with pytest.raises(ValueError, match=match):
        catalogs.parse_catalogs(text, "lib/blender_assets.cats.txt")


def test_catalog_paths_under_the_chosen_one_are_class_paths():
    assert catalogs.class_of("Clutter/stationery/books", "Clutter") == "stationery/books"
    assert catalogs.class_of("Clutter", "Clutter") == ""
    assert catalogs.class_of("Clutterish/x", "Clutter") is None
    assert catalogs.class_of("Props", "Clutter") is None
    assert catalogs.class_of("Props/a", "") == "Props/a"
    assert catalogs.class_of("Clutter/kitchen", "/Clutter/") == "kitchen"


def test_a_library_without_a_catalog_file_has_no_catalogs(tmp_path):
    assert catalogs.read_catalogs(str(tmp_path)) == {}
    (tmp_path / catalogs.CATS_FILE).write_text(TEXT)
    assert len(catalogs.read_catalogs(str(tmp_path))) == 3
