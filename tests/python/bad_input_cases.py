"""The bad-input matrix: every case is one call of the module on a small desk scene, with the
outcome it must have. test_bad_input_matrix.py runs each case in its own process, so a crash
fails that case and not the run.

A case is (id, code, expected). `code` is a Python expression evaluated with the names of
`namespace()` in scope. `expected` is one of:
  "ValueError: REGEX"  the call raises that type, its message matching REGEX (which names the field)
  "warning: REGEX"     the call returns, and one of its warnings matches REGEX
  "ok: EXPR"           the call returns, and EXPR (with the result as `r`) is true

Run one case by hand: /usr/bin/python3 tests/python/bad_input_cases.py CASE_ID
Run them all, each in its own forked process: /usr/bin/python3 tests/python/bad_input_cases.py --all 60
"""

from __future__ import annotations

import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MODULE_DIR = os.path.join(os.path.dirname(os.path.dirname(HERE)), "addon", "clutter_panel")

FAST = "population=(4, 6), generations=(3, 4), visibility_rays=8, clearance_rays=4"


def namespace():
    """What a case's code sees: the module, numpy and a small scene with its helpers."""
    for path in (MODULE_DIR, HERE):
        if path not in sys.path:
            sys.path.insert(0, path)
    import numpy as np

    import clutter_native as cn
    from clutter_meshes import box, box_triangles, polygons

    def desk(**changes):
        obj = box((0.0, 0.0, 0.7), (1.2, 0.6, 0.75), name="desk")
        obj.update(changes)
        return obj

    def lib(**item_changes):
        novel = {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03), "centre_offset": (0, 0, 0.015)}
        novel.update(item_changes)
        return [{"path": "books"}, novel]

    def lib_with(**class_changes):
        books = {"path": "books"}
        books.update(class_changes)
        return [books, {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03)}]

    def place(objects=None, library=None, tags=None, **kw):
        kw.setdefault("seed", 1)
        if "volume" not in kw:
            kw.setdefault("count", 2)
        for key, value in dict(population=(4, 6), generations=(3, 4), visibility_rays=8, clearance_rays=4).items():
            kw.setdefault(key, value)
        return cn.place_clutter([desk()] if objects is None else objects, lib() if library is None else library,
                                tags, **kw)

    def analyse(objects=None, **kw):
        return cn.analyse_scene([desk()] if objects is None else objects, **kw)

    def sample(region=0, count=3, seed=0):
        return analyse().sample_points(region, count, seed)

    def tag(**changes):
        t = {"composition": {"books": 1.0}, "attraction": 1.0, "neatness": 0.5}
        t.update(changes)
        return {"default": t}

    def override(**changes):
        o = {"object": "desk", "polygon": 1}
        o.update(changes)
        return {"regions": [o]}

    def verts(value, row=1, col=2):
        v = desk()["vertices"].copy()
        v[row, col] = value
        return v

    def loose_vertices():
        """More vertices than three times its triangles: ODE asserted on these."""
        d = desk()
        inside = np.column_stack([np.linspace(0.1, 1.1, 40), np.full(40, 0.3), np.full(40, 0.72)])
        d["vertices"] = np.concatenate([d["vertices"], inside])
        d["triangles"] = box_triangles()
        return d

    def partial_triangles():
        """Triangles that cover only the top of the desk."""
        d = desk()
        d["triangles"] = np.array([[4, 5, 6], [4, 6, 7]])
        return d

    def attractors(**changes):
        a = {"centre": (0.6, 0.3, 0.75), "radius": 0.1, "falloff": 0.2}
        a.update(changes)
        return [a]

    def moved(x):
        """A fixed item's matrix: the novel lying flat at x along the desk's length, above it."""
        m = np.eye(4)
        m[:3, 3] = (x, 0.3, 0.8)
        return m

    return dict(cn=cn, np=np, moved=moved, math=math, box=box, polygons=polygons, desk=desk, lib=lib, lib_with=lib_with,
                place=place, analyse=analyse, sample=sample, tag=tag, override=override, verts=verts,
                loose_vertices=loose_vertices, partial_triangles=partial_triangles, attractors=attractors)


NUMBER = "must be a number"
WHOLE = "must be a whole number"

CASES = [
    # --- the audit's named findings --------------------------------------------------------------
    ("seed -1", "analyse(seed=-1)", r"ValueError: seed must be a whole number in \[0, 2147483647\], got -1"),
    ("seed 2**31", "analyse(seed=2**31)", r"ValueError: seed must be a whole number in \[0, 2147483647\]"),
    ("seed 1.5", "analyse(seed=1.5)", r"ValueError: seed must be a whole number.*got 1\.5"),
    ("seed 'x'", "analyse(seed='x')", r"ValueError: seed must be a whole number.*got 'x'"),
    ("seed True", "analyse(seed=True)", r"ValueError: seed must be a whole number"),
    ("seed None", "analyse(seed=None)", r"ValueError: seed must be a whole number"),
    ("place seed -1", "place(seed=-1)", r"ValueError: seed must be a whole number"),
    ("place seed 2**31", "place(seed=2**31)", r"ValueError: seed must be a whole number"),
    ("place seed 1.5", "place(seed=1.5)", r"ValueError: seed must be a whole number"),
    ("place seed 'x'", "place(seed='x')", r"ValueError: seed must be a whole number"),
    ("seed 2**31-1", "analyse(seed=2**31 - 1).seed == 2**31 - 1", "ok: r"),
    ("seed numpy int", "analyse(seed=np.uint64(7)).seed", "ok: r == 7"),
    ("seed 3.0", "analyse(seed=3.0).seed", "ok: r == 3"),
    ("context 5", "analyse(context=5)", r"ValueError: context must be a clutter_native.Context or None, got 5"),
    ("context str", "analyse(context='c')", r"ValueError: context must be a clutter_native.Context or None"),
    ("place context 5", "place(context=5)", r"ValueError: context must be a clutter_native.Context or None"),
    ("count 1.5", "place(count=1.5)", r"ValueError: count must be a whole number in \[0, 1000000\], got 1\.5"),
    ("count 2**60", "place(count=2**60)", r"ValueError: count must be a whole number in \[0, 1000000\]"),
    ("count 2**40", "place(count=2**40)", r"ValueError: count must be a whole number in \[0, 1000000\]"),
    ("count 10**8", "place(count=10**8)", r"ValueError: count must be a whole number in \[0, 1000000\]"),
    ("count -1", "place(count=-1)", r"ValueError: count must be a whole number in \[0, 1000000\], got -1"),
    ("count 'x'", "place(count='x')", r"ValueError: count must be a whole number"),
    ("count True", "place(count=True)", r"ValueError: count must be a whole number"),
    ("count beyond capacity", "place(count=100000, library=lib_with(carries=False))",
     r"warning: count 100000 is more than the regions can hold"),
    ("count 0", "len(place(count=0).placed)", "ok: r == 0"),
    ("enabled 'false'", "place(tags=override(enabled='false'))",
     r"ValueError: the override of region desk:1 enabled must be True or False, got 'false'"),
    ("enabled 0", "place(tags=override(enabled=0))", r"ValueError: .*enabled must be True or False, got 0"),
    ("enabled numpy bool", "place(tags=override(enabled=np.bool_(False))).analysis.dropped[0].drop_reason",
     r"ok: 'turned off' in r"),
    ("item 'false'", "place(library=lib(item='false'))",
     r"ValueError: library entry 'books/novel' item must be True or False, got 'false'"),
    ("item 1", "place(library=lib(item=1))", r"ValueError: library entry 'books/novel' item must be True or False"),
    ("tag for a missing object", "place(tags={'objects': {'ghost': {'attraction': 1}}})",
     r"warning: the tag of 'ghost' matches no object of the scene"),
    ("override for a missing object", "place(tags={'regions': [{'object': 'ghost', 'polygon': 1}]})",
     r"warning: region override ghost:1 matches no object of the scene"),
    ("override for a missing region", "place(tags=override(polygon=4))",
     r"warning: region override desk:4 matches no region: no region of 'desk' has polygon 4"),
    ("analysis: tag for a missing object", "analyse(tags={'objects': {'ghost': {'attraction': 1}}})",
     r"warning: the tag of 'ghost' matches no object of the scene"),
    ("analysis: override for a missing region", "analyse(tags=override(polygon=3))",
     r"warning: region override desk:3 matches no region"),
    ("override for a dropped region is no mismatch",
     "[w for w in analyse(min_area=100, tags=override()).warnings if 'matches no' in w]", "ok: r == []"),
    ("class with no items",
     "place(library=lib() + [{'path': 'empty'}], tags={'default': {'composition': {'empty': 1}}})",
     r"ValueError: tag 'default': no class of its composition has an item it can draw"),
    ("class with no items among others",
     "place(library=lib() + [{'path': 'empty'}], tags={'default': {'composition': {'empty': 1, 'books': 1}}})",
     r"warning: tag 'default': class 'empty' holds no items, so it draws nothing"),
    ("every edge weight 0", "place(library=[{'path': 'books'}, {'path': 'books/novel', 'item': True, "
     "'size': (0.15, 0.22, 0.03), 'edge_weight': 0}], tags=tag())",
     r"ValueError: tag 'default': no class of its composition has an item it can draw"),
    ("every edge weight 0, no composition", "place(library=[{'path': 'books', 'edge_weight': 0}, "
     "{'path': 'books/novel', 'item': True, 'size': (0.15, 0.22, 0.03)}])",
     r"ValueError: tag 'default': every edge weight of the library is 0"),
    ("composition weights 1e308", "len(place(library=lib() + [{'path': 'mugs'}, {'path': 'mugs/mug', 'item': True, "
     "'size': (0.09, 0.09, 0.1)}], tags={'default': {'composition': {'books': 1e308, 'mugs': 1e308}}}).placed)",
     "ok: r == 2"),
    ("composition weight inf", "place(tags={'default': {'composition': {'books': math.inf}}})",
     r"ValueError: the default tag composition weight of 'books' must be finite"),
    ("loose vertices", "len(place(objects=[loose_vertices()]).placed)", "ok: r == 2"),
    ("triangles for part of the polygons", "len(place(objects=[partial_triangles()]).placed)", "ok: r == 2"),
    ("vertex beyond 1e12", "analyse(objects=[desk(vertices=verts(1e13))])",
     r"ValueError: object 'desk': vertex 1 has a coordinate beyond 1e12"),
    ("flat hull with hull shapes", "place(library=lib(hull=[(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0.1, 0.1, 0)]), "
     "collision_shape='hull')", "ok: len(r.placed) == 2"),
]

# --- every numeric analysis setting, given a wrong type or value --------------------------------
for key in ["phi_degrees", "min_area", "scene_scale", "visibility_threshold", "min_height_above_floor",
            "weld_tolerance"]:
    CASES += [
        (f"{key} 'x'", f"analyse({key}='x')", rf"ValueError: {key} {NUMBER}"),
        (f"{key} None", f"analyse({key}=None)", rf"ValueError: {key} {NUMBER}"),
        (f"{key} True", f"analyse({key}=True)", rf"ValueError: {key} {NUMBER}"),
        (f"{key} list", f"analyse({key}=[1])", rf"ValueError: {key} {NUMBER}"),
        (f"{key} nan", f"analyse({key}=math.nan)", rf"ValueError: .*{key.split('_')[0]}"),
        (f"{key} inf", f"analyse({key}=math.inf)", rf"ValueError: .*{key.split('_')[0]}"),
        (f"{key} -1", f"analyse({key}=-1)", rf"ValueError: .*{key.split('_')[0]}"),
    ]
for key in ["visibility_rays", "clearance_rays", "threads"]:
    CASES += [
        (f"{key} 1.5", f"analyse({key}=1.5)", rf"ValueError: {key} {WHOLE}"),
        (f"{key} 'x'", f"analyse({key}='x')", rf"ValueError: {key} {WHOLE}"),
        (f"{key} -1", f"analyse({key}=-1)", rf"ValueError: {key} {WHOLE}"),
        (f"{key} 2**40", f"analyse({key}=2**40)", rf"ValueError: {key} {WHOLE}"),
        (f"{key} None", f"analyse({key}=None)", rf"ValueError: {key} {WHOLE}"),
    ]
CASES += [
    ("phi 0", "analyse(phi_degrees=0)", r"ValueError: .*phi"),
    ("phi 90", "analyse(phi_degrees=90)", r"ValueError: .*phi"),
    ("scene_scale 0", "analyse(scene_scale=0)", r"ValueError: .*scale"),
    ("visibility_threshold 2", "analyse(visibility_threshold=2)",
     r"ValueError: .*visibility threshold|visibility_threshold"),
    ("visibility_use 'x'", "analyse(visibility_use='x')",
     r"ValueError: visibility_use must be 'auto', 'dismiss' or 'weight'"),
    ("visibility_use 3", "analyse(visibility_use=3)", r"ValueError: visibility_use must be a string"),
    ("hemisphere 'x'", "analyse(hemisphere='x')", r"ValueError: hemisphere must be 'local', 'furniture' or 'scene'"),
    ("hemisphere None", "analyse(hemisphere=None)", r"ValueError: hemisphere must be a string"),
    ("floor_regions 'false'", "analyse(floor_regions='false')", r"ValueError: floor_regions must be True or False"),
    ("floor_regions 1", "analyse(floor_regions=1)", r"ValueError: floor_regions must be True or False"),
    ("unknown setting", "analyse(no_such=1)", r"ValueError: unknown setting 'no_such'"),
]

# --- objects --------------------------------------------------------------------------------------
CASES += [
    ("objects a dict", "cn.analyse_scene({'name': 'desk'})", r"ValueError: objects must be a sequence of mappings"),
    ("objects a string", "cn.analyse_scene('desk')", r"ValueError: objects must be a sequence of mappings"),
    ("objects None", "cn.analyse_scene(None)", r"ValueError: objects must be a sequence of mappings"),
    ("object not a mapping", "cn.analyse_scene([5])", r"ValueError: objects\[0\] must be a mapping"),
    ("object without name", "cn.analyse_scene([{'vertices': desk()['vertices']}])",
     r"ValueError: objects\[0\] needs a 'name' string"),
    ("object name not str", "analyse(objects=[desk(name=5)])", r"ValueError: objects\[0\] needs a 'name' string"),
    ("duplicate names", "analyse(objects=[desk(), desk()])", r"ValueError: object name 'desk' is used twice"),
    ("unknown object key", "analyse(objects=[desk(colour=1)])", r"ValueError: object 'desk': unknown key 'colour'"),
    ("no objects", "analyse(objects=[])", r"ValueError: the scene has no objects"),
    ("vertices missing", "analyse(objects=[{k: v for k, v in desk().items() if k != 'vertices'}])",
     r"ValueError: object 'desk': missing 'vertices'"),
    ("loops missing", "analyse(objects=[{k: v for k, v in desk().items() if k != 'loops'}])",
     r"ValueError: object 'desk': missing 'loops'"),
    ("vertices 2 columns", "analyse(objects=[desk(vertices=np.zeros((8, 2)))])",
     r"ValueError: object 'desk': vertices must have shape \(n, 3\), got \(8, 2\)"),
    ("vertices 1-D", "analyse(objects=[desk(vertices=np.zeros(24))])",
     r"ValueError: object 'desk': vertices must have shape \(n, 3\)"),
    ("vertices ints", "analyse(objects=[desk(vertices=np.zeros((8, 3), dtype=np.int64))])",
     r"ValueError: object 'desk': vertices must be an array of floats"),
    ("vertices strings", "analyse(objects=[desk(vertices='abc')])",
     r"ValueError: object 'desk': vertices must be an array of floats"),
    ("vertices None", "analyse(objects=[desk(vertices=None)])",
     r"ValueError: object 'desk': vertices must be an array of floats"),
    ("vertex nan", "analyse(objects=[desk(vertices=verts(math.nan))])",
     r"ValueError: object 'desk': vertex 1 has a NaN or infinite coordinate"),
    ("vertex inf", "analyse(objects=[desk(vertices=verts(math.inf))])",
     r"ValueError: object 'desk': vertex 1 has a NaN or infinite coordinate"),
    ("vertex -1e13", "analyse(objects=[desk(vertices=verts(-1e13, 3, 0))])",
     r"ValueError: object 'desk': vertex 3 has a coordinate beyond 1e12"),
    ("no vertices", "analyse(objects=[desk(vertices=np.zeros((0, 3)))])", r"ValueError: object 'desk': .*vert"),
    ("loop_total 2", "analyse(objects=[desk(loop_total=np.array([4, 4, 4, 4, 4, 2]))])",
     r"ValueError: object 'desk': .*polygon 5 has 2 corners"),
    ("loop_start and loop_total differ", "analyse(objects=[desk(loop_total=np.array([4, 4, 4]))])",
     r"ValueError: object 'desk': loop_start has 6 entries but loop_total has 3"),
    ("loops beyond the vertices", "analyse(objects=[desk(loops=np.arange(24) % 9)])",
     r"ValueError: object 'desk': loop 8 refers to vertex 8 but there are 8 vertices"),
    ("loop index negative", "analyse(objects=[desk(loops=-np.ones(24, dtype=np.int64))])",
     r"ValueError: object 'desk': loops holds index -1, out of range"),
    ("loops floats", "analyse(objects=[desk(loops=np.zeros(24))])",
     r"ValueError: object 'desk': loops must be an array of integers"),
    ("loops 2-D", "analyse(objects=[desk(loops=np.zeros((24, 1), dtype=np.int64))])",
     r"ValueError: object 'desk': loops must have shape \(n,\)"),
    ("polygon beyond loops", "analyse(objects=[desk(loop_start=np.array([0, 4, 8, 12, 16, 22]))])",
     r"ValueError: object 'desk': polygon 5 refers to loops beyond the 24 given"),
    ("triangles beyond the vertices", "analyse(objects=[desk(triangles=np.array([[0, 1, 9]]))])",
     r"ValueError: object 'desk': triangle 0 refers to vertex 9"),
    ("triangles 2 columns", "analyse(objects=[desk(triangles=np.zeros((2, 2), dtype=np.int64))])",
     r"ValueError: object 'desk': triangles must have shape \(n, 3\)"),
    ("triangles floats", "analyse(objects=[desk(triangles=np.zeros((2, 3)))])",
     r"ValueError: object 'desk': triangles must be an array of integers"),
    ("triangles None is none", "len(analyse(objects=[desk(triangles=None)]).regions)", "ok: r == 1"),
    ("attraction -1", "analyse(objects=[desk(attraction=-1)])", r"ValueError: object 'desk'.*attraction"),
    ("attraction nan", "analyse(objects=[desk(attraction=math.nan)])", r"ValueError: object 'desk'.*attraction"),
    ("attraction 'x'", "analyse(objects=[desk(attraction='x')])",
     r"ValueError: object 'desk': attraction must be a number"),
    ("attraction 0 drops", "analyse(objects=[desk(attraction=0)]).regions", "ok: r == []"),
    ("degenerate polygon", "analyse(objects=[desk(vertices=np.zeros((8, 3)))]).regions", "ok: r == []"),
]

# --- the library ----------------------------------------------------------------------------------
CASES += [
    ("library None", "cn.place_clutter([desk()], None, count=1)",
     r"ValueError: library must be a sequence of mappings"),
    ("library a string", "cn.place_clutter([desk()], 'books', count=1)",
     r"ValueError: library must be a sequence of mappings"),
    ("library entry not a mapping", "place(library=[5])", r"ValueError: each library entry must be a mapping"),
    ("library empty", "place(library=[])", r"ValueError: the clutter library has no items"),
    ("library classes only", "place(library=[{'path': 'books'}])", r"ValueError: the clutter library has no items"),
    ("entry without path", "place(library=[{'item': True}])", r"ValueError: each library entry needs a 'path' string"),
    ("path not str", "place(library=[{'path': 5}])", r"ValueError: each library entry needs a 'path' string"),
    ("parent missing", "place(library=[{'path': 'books/novel', 'item': True, 'size': (1, 1, 1)}])",
     r"ValueError: library entry 'books/novel': its parent class 'books' comes later or is missing"),
    ("duplicate sibling", "place(library=lib() + [{'path': 'books'}])",
     r"ValueError: library node 'books': the name is already used"),
    ("item under an item", "place(library=lib() + [{'path': 'books/novel/page'}])",
     r"ValueError: library node 'books/novel/page': its parent"),
    ("unknown entry key", "place(library=lib(colour=1))",
     r"ValueError: library entry 'books/novel': unknown key 'colour'"),
    ("entry name key (the path names a node)", "place(library=lib(name='novel'))",
     r"ValueError: library entry 'books/novel': unknown key 'name' \(a node's name is the last part of its path\)"),
    ("item without size", "place(library=[{'path': 'books'}, {'path': 'books/novel', 'item': True}])",
     r"ValueError: library entry 'books/novel': an item needs a size"),
    ("size 2 components", "place(library=lib(size=(1, 1)))",
     r"ValueError: library entry 'books/novel' size must have 3 components"),
    ("size 0", "place(library=lib(size=(0.1, 0, 0.1)))",
     r"ValueError: library node 'books/novel': every size must be > 0"),
    ("size negative", "place(library=lib(size=(0.1, -1, 0.1)))",
     r"ValueError: library node 'books/novel': every size must be > 0"),
    ("size nan", "place(library=lib(size=(0.1, math.nan, 0.1)))",
     r"ValueError: library entry 'books/novel' size must be finite"),
    ("size inf", "place(library=lib(size=(0.1, math.inf, 0.1)))",
     r"ValueError: library entry 'books/novel' size must be finite"),
    ("size 'x'", "place(library=lib(size='x'))",
     r"ValueError: library entry 'books/novel' size must be an array of real numbers"),
    ("centre_offset nan", "place(library=lib(centre_offset=(0, math.nan, 0)))",
     r"ValueError: library entry 'books/novel' centre_offset must be finite"),
    ("centre_offset 4 components", "place(library=lib(centre_offset=(0, 0, 0, 0)))",
     r"ValueError: library entry 'books/novel' centre_offset must have 3 components"),
    ("hull 2 columns", "place(library=lib(hull=np.zeros((4, 2))))",
     r"ValueError: library entry 'books/novel' hull must have shape \(n, 3\)"),
    ("hull nan", "place(library=lib(hull=np.full((4, 3), math.nan)))",
     r"ValueError: library node 'books/novel': hull point 0 has a NaN"),
    ("mesh vertices alone", "place(library=lib(mesh_vertices=np.zeros((3, 3))))",
     r"ValueError: library entry 'books/novel': give mesh_vertices and mesh_triangles together"),
    ("mesh triangle beyond vertices",
     "place(library=lib(mesh_vertices=np.zeros((3, 3)), mesh_triangles=np.array([[0, 1, 5]])))",
     r"ValueError: library node 'books/novel': mesh triangle 0 names vertex 5 of 3"),
    ("mesh vertex inf",
     "place(library=lib(mesh_vertices=np.full((3, 3), math.inf), mesh_triangles=np.array([[0, 1, 2]])))",
     r"ValueError: library node 'books/novel': mesh vertex 0 has a NaN or infinite component"),
    ("edge_weight -1", "place(library=lib_with(edge_weight=-1))",
     r"ValueError: library node 'books': edge weight is -1"),
    ("edge_weight nan", "place(library=lib_with(edge_weight=math.nan))",
     r"ValueError: library entry 'books' edge_weight must be finite"),
    ("edge_weight 'x'", "place(library=lib_with(edge_weight='x'))",
     r"ValueError: library entry 'books' edge_weight must be a number"),
    ("neatness 2", "place(library=lib_with(neatness=2))", r"ValueError: library node 'books': neatness is 2"),
    ("neatness -0.5", "place(library=lib_with(neatness=-0.5))", r"ValueError: library node 'books': neatness is -0.5"),
    ("batch_likelihood 1.5", "place(library=lib_with(batch_likelihood=1.5))",
     r"ValueError: library node 'books': batch likelihood is 1.5"),
    ("notional_scale 0", "place(library=lib_with(notional_scale=0))",
     r"ValueError: library node 'books': notional scale is 0"),
    ("notional_scale -1", "place(library=lib_with(notional_scale=-1))",
     r"ValueError: library node 'books': notional scale is -1"),
    ("facing_axis 'up'", "place(library=lib_with(facing_axis='up'))",
     r"ValueError: library entry 'books': facing_axis must be one of \+x -x \+y -y \+z -z$"),
    ("carries 'yes'", "place(library=lib_with(carries='yes'))",
     r"ValueError: library entry 'books': carries must be True, False or None"),
    ("patterns not a dict", "place(library=lib_with(patterns=[1]))",
     r"ValueError: library entry 'books' patterns must be a mapping"),
    ("unknown pattern", "place(library=lib_with(patterns={'gravity': 1}))",
     r"ValueError: library entry 'books': unknown pattern 'gravity'"),
    ("pattern negative", "place(library=lib_with(patterns={'containment': -1}))",
     r"ValueError: library node 'books': containment coefficient is -1"),
    ("pattern nan", "place(library=lib_with(patterns={'facing': math.nan}))",
     r"ValueError: library entry 'books' pattern facing must be finite"),
    ("item_shapes of a string", "cn.item_shapes('books')", r"ValueError: library must be a sequence of mappings"),
    ("an empty name", "place(library=[{'path': 'books'}, {'path': 'books/', 'item': True, 'size': (1, 1, 1)}])",
     r"ValueError: library node under 'books': the name is empty"),
]

# --- tags -----------------------------------------------------------------------------------------
CASES += [
    ("tags a list", "place(tags=[1])", r"ValueError: tags must be a mapping"),
    ("unknown tags key", "place(tags={'furniture': {}})", r"ValueError: tags: unknown key 'furniture'"),
    ("default not a mapping", "place(tags={'default': 1})", r"ValueError: the default tag must be a mapping"),
    ("unknown tag key", "place(tags=tag(colour=1))", r"ValueError: the default tag: unknown key 'colour'"),
    ("tag attraction -1", "place(tags=tag(attraction=-1))", r"ValueError: tag 'default': attraction is -1"),
    ("tag attraction nan", "place(tags=tag(attraction=math.nan))",
     r"ValueError: the default tag attraction must be finite"),
    ("tag attraction 'x'", "place(tags=tag(attraction='x'))",
     r"ValueError: the default tag attraction must be a number"),
    ("tag neatness 2", "place(tags=tag(neatness=2))", r"ValueError: tag 'default': neatness is 2"),
    ("neatness -1", "place(tags=tag(neatness=-1))", r"ValueError: tag 'default': neatness is -1"),
    ("composition a list", "place(tags=tag(composition=['books']))",
     r"ValueError: the default tag composition must be a mapping"),
    ("composition weight -1", "place(tags=tag(composition={'books': -1}))",
     r"ValueError: tag 'default': class 'books' has weight -1"),
    ("composition weight 'x'", "place(tags=tag(composition={'books': 'x'}))",
     r"ValueError: the default tag composition weight of 'books' must be a number"),
    ("composition unknown class", "place(tags=tag(composition={'pens': 1}))",
     r"ValueError: tag 'default': unknown class path 'pens'"),
    ("composition key not str", "place(tags=tag(composition={1: 1}))",
     r"ValueError: the default tag composition: class paths must be strings"),
    ("composition all 0", "place(tags=tag(composition={'books': 0}))",
     r"ValueError: tag 'default': every composition weight is 0"),
    ("composition sums to 2", "place(tags=tag(composition={'books': 2}))",
     r"warning: tag 'default': composition weights sum to 2, normalised to 1"),
    ("objects not a mapping", "place(tags={'objects': [1]})", r"ValueError: tags\['objects'\] must be a mapping"),
    ("object tag key not str", "place(tags={'objects': {1: {}}})",
     r"ValueError: tags\['objects'\] keys must be object names"),
    ("object tag neatness 5", "place(tags={'objects': {'desk': {'neatness': 5}}})",
     r"ValueError: tag 'desk': neatness is 5"),
    ("regions not a list", "place(tags={'regions': 5})", r"ValueError: tags\['regions'\] must be a list of overrides"),
    ("override not a mapping", "place(tags={'regions': [5]})", r"ValueError: each region override must be a mapping"),
    ("override without polygon", "place(tags={'regions': [{'object': 'desk'}]})",
     r"ValueError: a region override needs 'object' and 'polygon'"),
    ("override object not str", "place(tags={'regions': [{'object': 5, 'polygon': 1}]})",
     r"ValueError: a region override's object must be a name"),
    ("override polygon -1", "place(tags=override(polygon=-1))",
     r"ValueError: the polygon of a region override of 'desk' must be a whole number"),
    ("override polygon 1.5", "place(tags=override(polygon=1.5))",
     r"ValueError: the polygon of a region override of 'desk' must be a whole number"),
    ("override polygon 'x'", "place(tags=override(polygon='x'))",
     r"ValueError: the polygon of a region override of 'desk' must be a whole number"),
    ("override polygon 2**40", "place(tags=override(polygon=2**40))",
     r"ValueError: the polygon of a region override of 'desk' must be a whole number"),
    ("override unknown key", "place(tags=override(colour=1))", r"ValueError: a region override: unknown key 'colour'"),
    ("override weight_scale -1", "place(tags=override(weight_scale=-1))",
     r"ValueError: region override desk:1: weight scale is -1"),
    ("override weight_scale nan", "place(tags=override(weight_scale=math.nan))",
     r"ValueError: the override of region desk:1 weight_scale must be finite"),
    ("override composition unknown", "place(tags=override(composition={'pens': 1}))",
     r"ValueError: tag 'region override desk:1': unknown class path 'pens'"),
    ("override twice", "place(tags={'regions': [{'object': 'desk', 'polygon': 1}, {'object': 'desk', 'polygon': 1}]})",
     r"warning: region override desk:1: given more than once"),
    ("override disables the desk", "place(tags=override(enabled=False))", r"warning: no region can take clutter"),
    ("override weight_scale 0", "place(tags=override(weight_scale=0)).analysis.dropped[-1].drop_reason",
     r"ok: 'scaled to 0' in r"),
]

# --- place_clutter's own arguments ----------------------------------------------------------------
CASES += [
    ("count and volume", "place(count=1, volume=0.1)", r"ValueError: give exactly one of count and volume"),
    ("neither count nor volume", "place(count=None)", r"ValueError: give exactly one of count and volume"),
    ("volume -1", "place(volume=-1)", r"ValueError: volume must be finite and >= 0"),
    ("volume nan", "place(volume=math.nan)", r"ValueError: volume must be finite and >= 0"),
    ("volume inf", "place(volume=math.inf)", r"ValueError: volume must be finite and >= 0"),
    ("volume 'x'", "place(volume='x')", r"ValueError: volume must be a number"),
    ("volume 1e9", "place(volume=1e9)", r"ValueError: a volume of .* needs more than 1000000 items"),
    ("volume 0.002", "len(place(volume=0.002).placed)", "ok: 1 <= r <= 3"),
    ("population (0, 5)", "place(population=(0, 5))",
     r"ValueError: population must be \(minimum, maximum\) whole numbers in \[1, 100000\]"),
    ("population (1.5, 2)", "place(population=(1.5, 2))",
     r"ValueError: population must be \(minimum, maximum\) whole numbers"),
    ("population (1, 200000)", "place(population=(1, 200000))",
     r"ValueError: population must be \(minimum, maximum\) whole numbers in \[1, 100000\]"),
    ("population (1, 2, 3)", "place(population=(1, 2, 3))", r"ValueError: population must be \(minimum, maximum\)"),
    ("population 'x'", "place(population='x')", r"ValueError: population must be an array of real numbers"),
    ("population 5", "place(population=5)", r"ValueError: population must be 1-dimensional"),
    ("population (5, 2)", "place(population=(5, 2))",
     r"ValueError: population must have minimum <= maximum, got \(5, 2\)"),
    ("generations (0, 1)", "place(generations=(0, 1))",
     r"ValueError: generations must be \(minimum, maximum\) whole numbers in \[1, 100000\]"),
    ("generations (nan, 1)", "place(generations=(math.nan, 1))",
     r"ValueError: generations must be \(minimum, maximum\) whole numbers"),
    ("generations (9, 4)", "place(generations=(9, 4))",
     r"ValueError: generations must have minimum <= maximum, got \(9, 4\)"),
    ("collision_shape 'sphere'", "place(collision_shape='sphere')",
     r"ValueError: collision_shape must be 'auto', 'box' or 'hull', got 'sphere'"),
    ("collision_shape 5", "place(collision_shape=5)", r"ValueError: collision_shape must be a string"),
    ("attractors a dict", "place(attractors={'centre': (0, 0, 0)})",
     r"ValueError: attractors must be a sequence of mappings"),
    ("attractor not a mapping", "place(attractors=[5])", r"ValueError: each attractor must be a mapping"),
    ("attractor without centre", "place(attractors=[{'radius': 1}])", r"ValueError: an attractor needs a centre"),
    ("attractor centre 2-D", "place(attractors=attractors(centre=(0, 0)))",
     r"ValueError: an attractor's centre must have 3 components"),
    ("attractor centre nan", "place(attractors=attractors(centre=(0, math.nan, 0)))",
     r"ValueError: an attractor's centre must be finite"),
    ("attractor radius -1", "place(attractors=attractors(radius=-1))",
     r"ValueError: an attractor needs radius >= 0 and falloff > 0"),
    ("attractor falloff 0", "place(attractors=attractors(falloff=0))",
     r"ValueError: an attractor needs radius >= 0 and falloff > 0"),
    ("attractor unknown key", "place(attractors=attractors(strength=1))",
     r"ValueError: an attractor: unknown key 'strength'"),
    ("place unknown setting", "place(speed=1)", r"ValueError: unknown setting 'speed'"),
    ("place without a region", "place(objects=[desk(attraction=0)])", r"warning: no region can take clutter"),
]

# --- allocation, sampling and the spiral ----------------------------------------------------------
CASES += [
    ("allocate weights negative", "cn.allocate_counts([1, -1], 3)",
     r"ValueError: weight 1 is -1.*weights must be finite and >= 0"),
    ("allocate weights nan", "cn.allocate_counts([1, math.nan], 3)", r"ValueError: weight 1 is nan"),
    ("allocate weights 'x'", "cn.allocate_counts('x', 3)", r"ValueError: weights must be an array of real numbers"),
    ("allocate weights 2-D", "cn.allocate_counts([[1, 2]], 3)", r"ValueError: weights must be 1-dimensional"),
    ("allocate weights all 0", "cn.allocate_counts([0, 0], 3)", r"ValueError: the weights sum to 0"),
    ("allocate total -1", "cn.allocate_counts([1, 1], -1)", r"ValueError: the total to allocate is negative"),
    ("allocate total 2**60", "cn.allocate_counts([1, 1], 2**60)",
     r"ValueError: the total to allocate must be at most 2\^53"),
    ("allocate total 2**100", "cn.allocate_counts([1, 1], 2**100)",
     r"ValueError: the total to allocate must be at most 2\^53"),
    ("allocate total 1.5", "cn.allocate_counts([1, 1], 1.5)", r"ValueError: total must be a whole number, got 1\.5"),
    ("allocate total 'x'", "cn.allocate_counts([1, 1], 'x')", r"ValueError: total must be a whole number, got 'x'"),
    ("allocate total 3", "list(cn.allocate_counts([1, 2], 3))", "ok: r == [1, 2]"),
    ("allocate volume nan", "cn.allocate_volume([1, 1], math.nan)",
     r"ValueError: the volume to allocate must be finite and >= 0"),
    ("allocate volume 'x'", "cn.allocate_volume([1, 1], 'x')", r"ValueError: total must be a number"),
    ("normalise composition 5", "cn.normalise_composition(5, lib())", r"ValueError: composition must be a mapping"),
    ("normalise weight 'x'", "cn.normalise_composition({'books': 'x'}, lib())",
     r"ValueError: composition weight of 'books' must be a number"),
    ("normalise weight nan", "cn.normalise_composition({'books': math.nan}, lib())",
     r"ValueError: composition weight of 'books' must be finite"),
    ("normalise path 3", "cn.normalise_composition({3: 1}, lib())",
     r"ValueError: composition: class paths must be strings"),
    ("normalise unknown class", "cn.normalise_composition({'pens': 1}, lib(), 'desk')",
     r"ValueError: tag 'desk': unknown class path 'pens'"),
    ("normalise library 5", "cn.normalise_composition({'books': 1}, 5)", r"ValueError: library must be a sequence"),
    ("normalise name 5", "cn.normalise_composition({'books': 1}, lib(), 5)",
     r"ValueError: name must be a string, got 5"),
    ("normalise sum 2", "cn.normalise_composition({'books': 2}, lib())", "ok: r == ({'books': 1.0}, "
     "[\"tag 'tag': composition weights sum to 2, normalised to 1\"])"),
    ("derive seed -1", "cn.derive_seed(-1, 0)", r"ValueError: seed must be a whole number in \[0, 2\*\*64\), got -1"),
    ("derive key 2**64", "cn.derive_seed(0, 2**64)", r"ValueError: key must be a whole number in \[0, 2\*\*64\)"),
    ("derive key 1.5", "cn.derive_seed(0, 1.5)", r"ValueError: key must be a whole number.*got 1\.5"),
    ("derive seed 2**64-1", "cn.derive_seed(2**64 - 1, 2**64 - 1)", "ok: 0 <= r < 2**64"),
    ("spiral -1", "cn.hemisphere_spiral(-1)", r"ValueError: count must be a whole number in \[0, 1000000\], got -1"),
    ("spiral 1.5", "cn.hemisphere_spiral(1.5)",
     r"ValueError: count must be a whole number in \[0, 1000000\], got 1\.5"),
    ("spiral 10**7", "cn.hemisphere_spiral(10**7)", r"ValueError: count must be a whole number in \[0, 1000000\]"),
    ("spiral 'x'", "cn.hemisphere_spiral('x')", r"ValueError: count must be a whole number"),
    ("sample region -1", "sample(region=-1)", r"ValueError: region -1 is out of range: there are 1 kept regions"),
    ("sample region 5", "sample(region=5)", r"ValueError: region 5 is out of range: there are 1 kept regions"),
    ("sample region 'x'", "sample(region='x')", r"ValueError: region must be a whole number, got 'x'"),
    ("sample region 1.5", "sample(region=1.5)", r"ValueError: region must be a whole number, got 1\.5"),
    ("sample count -1", "sample(count=-1)", r"ValueError: count must be a whole number in \[0, 100000000\], got -1"),
    ("sample count 10**9", "sample(count=10**9)", r"ValueError: count must be a whole number in \[0, 100000000\]"),
    ("sample count 1.5", "sample(count=1.5)", r"ValueError: count must be a whole number in \[0, 100000000\]"),
    ("sample seed -1", "sample(seed=-1)", r"ValueError: seed must be a whole number in \[0, 2\*\*64\)"),
    ("sample seed 'x'", "sample(seed='x')", r"ValueError: seed must be a whole number"),
    ("sample 4 points", "sample(count=4).shape", "ok: r == (4, 3)"),
]

# --- the core's faults of issue 22 ----------------------------------------------------------------
CASES += [
    ("fixed 1e9 m out", "place(fixed=[{'item_path': 'books/novel', 'matrix': moved(1e9)}])",
     r"ValueError: fixed item 0 lies 1e\+09 m from the scene's objects; fixed clutter must lie within 1000 m"),
    ("fixed beside the desk", "len(place(fixed=[{'item_path': 'books/novel', 'matrix': moved(2.0)}]).placed)",
     "ok: r == 2"),
    ("volume beyond capacity", "place(volume=90.0, library=lib_with(carries=False))",
     r"warning: a volume of 90 is more than the regions can hold \(at most \d+ of this library's items\)"),
    ("object name with a lone surrogate", "analyse(objects=[desk(name='a\\udc80b')])",
     r"ValueError: the name of objects\[0\] 'a\\udc80b' holds a lone surrogate"),
    ("composition path with a lone surrogate", "place(tags=tag(composition={'\\udc80': 1}))",
     r"ValueError: the default tag composition class path '\\udc80' holds a lone surrogate"),
    ("attraction 10**400", "place(objects=[desk(attraction=10**400)])",
     r"ValueError: object 'desk': attraction must be finite and >= 0"),
    ("tag attraction -10**400", "place(tags=tag(attraction=-10**400))",
     r"ValueError: the default tag attraction must be finite"),
    ("triangles leave the top open", "place(objects=[desk(triangles=np.array([[0, 3, 2], [0, 2, 1]]))])",
     r"warning: object 'desk': its triangles cover 44% of its polygons' area \(56% left open\)"),
    ("desks 3e7 m apart", "place(objects=[desk(), box((3e7, 0, 0.7), (3e7 + 1.2, 0.6, 0.75), name='far')])",
     r"warning: 2 objects lie beyond 16384 m of the scene's centre .* the ray tracer resolves only 1 m"),
    ("library path /mugs", "place(library=lib() + [{'path': 'mugs'}, {'path': '/mugs'}])",
     r"ValueError: library entry '/mugs': the path has an empty class name"),
    ("library path mugs//mug", "place(library=lib() + [{'path': 'mugs'}, {'path': 'mugs//mug'}])",
     r"ValueError: library entry 'mugs//mug': the path has an empty class name"),
    ("yaw_range (720, 740)", "len(place(library=lib_with(yaw_range=(720, 740))).placed)", "ok: r == 2"),
]


def outcome_of(case_id, scope):
    """Runs one case in this process; returns its outcome."""
    code = dict((c[0], c[1]) for c in CASES)[case_id]
    try:
        result = eval(code, scope)  # noqa: S307 (the matrix's own code)
    except Exception as e:  # noqa: BLE001 (every outcome is reported)
        return {"kind": "error", "type": type(e).__name__, "message": str(e)}
    warnings = list(getattr(result, "warnings", []) or [])
    if hasattr(result, "analysis"):
        warnings += list(result.analysis.warnings)
    expected = dict((c[0], c[2]) for c in CASES)[case_id]
    check = None
    if expected.startswith("ok: "):
        check = bool(eval(expected[4:], dict(scope, r=result)))  # noqa: S307
    return {"kind": "returned", "warnings": warnings, "check": check, "result": repr(result)[:300]}


def run_all(seconds, workers=2):
    """Prints every case's outcome as one JSON line {id: outcome}. Each case runs in its own
    process, forked from this one once the module is imported (so a case costs no start-up): a
    case that crashes or outlives `seconds` is reported as such, and the others carry on."""
    import select
    import signal
    import time

    scope = namespace()
    pending = [c[0] for c in CASES]
    running = {}  # pid -> (case id, read end, started, chunks)
    outcomes = {}
    while pending or running:
        while pending and len(running) < workers:
            case_id = pending.pop(0)
            read, write = os.pipe()
            pid = os.fork()
            if pid == 0:  # the case's own process
                os.close(read)
                with os.fdopen(write, "w") as out:
                    out.write(json.dumps(outcome_of(case_id, scope)))
                os._exit(0)
            os.close(write)
            running[pid] = (case_id, read, time.monotonic(), [])
        readable, _, _ = select.select([r[1] for r in running.values()], [], [], 0.05)
        for pid, (case_id, read, started, chunks) in list(running.items()):
            if read in readable:
                chunks.append(os.read(read, 1 << 16))
            done, status = os.waitpid(pid, os.WNOHANG)
            if not done and time.monotonic() - started > seconds:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                outcomes[case_id] = {"kind": "hang", "message": f"no outcome within {seconds} s"}
            elif done:
                while True:
                    chunk = os.read(read, 1 << 16)
                    if not chunk:
                        break
                    chunks.append(chunk)
                text = b"".join(chunks).decode()
                if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 and text:
                    outcomes[case_id] = json.loads(text)
                else:
                    outcomes[case_id] = {"kind": "crash", "message": f"wait status {status}, output {text[-500:]!r}"}
            else:
                continue
            os.close(read)
            del running[pid]
    print(json.dumps(outcomes))


def matches(expected, outcome):
    """Whether an outcome is the one expected; returns (ok, explanation)."""
    kind, _, pattern = expected.partition(": ")
    if kind in ("ok", "warning") and outcome["kind"] != "returned":
        return False, f"raised {outcome['type']}: {outcome['message']}"
    if kind == "ok":
        return outcome["check"] is True, f"returned {outcome['result']}"
    if kind == "warning":
        return any(re.search(pattern, w) for w in outcome["warnings"]), f"warnings {outcome['warnings']}"
    if outcome["kind"] != "error":
        return False, f"returned {outcome['result']} with warnings {outcome['warnings']}"
    ok = outcome["type"] == kind and re.search(pattern, outcome["message"]) is not None
    return ok, f"raised {outcome['type']}: {outcome['message']}"


if __name__ == "__main__":
    if sys.argv[1] == "--all":
        run_all(float(sys.argv[2]))
    else:
        print(json.dumps(outcome_of(sys.argv[1], namespace())))
