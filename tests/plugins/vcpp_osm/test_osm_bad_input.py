"""Bad input real extracts contain: each bad element is skipped or repaired with a warning naming it;
a file that cannot be parsed at all is one InputFileError."""

import bz2
import json

import numpy as np
import pytest

from vcpp.errors import InputFileError
from vcpp_osm.importer import ImportSettings, build_buildings, centre_lonlat, read_footprints
from vcpp.model.scene import GeoOrigin
from vcpp_osm.records import ImportLog

LAT0, LON0 = 60.17, 24.94
M_LAT, M_LON = 1 / 111_400.0, 1 / 55_500.0  # degrees per metre near Helsinki (approximate)


def _node(i, x, y, extra=""):
    return f'<node id="{i}" lat="{LAT0 + y * M_LAT:.9f}" lon="{LON0 + x * M_LON:.9f}"{extra}/>'


def _way(i, refs, tags, extra=""):
    nds = "".join(f'<nd ref="{r}"/>' for r in refs)
    kv = "".join(f'<tag k="{k}" v="{v}"/>' for k, v in tags.items())
    return f'<way id="{i}"{extra}>{nds}{kv}</way>'


def _square(first_id, x, y, size):
    pts = [(x, y), (x + size, y), (x + size, y + size), (x, y + size)]
    return [_node(first_id + k, px, py) for k, (px, py) in enumerate(pts)], [first_id + k for k in range(4)]


def _osm(*items):
    return '<?xml version="1.0"?>\n<osm version="0.6">\n' + "\n".join(items) + "\n</osm>\n"


def _import(path):
    log = ImportLog()
    fps = read_footprints(path, log)
    lon, lat = centre_lonlat(fps)
    result = build_buildings(fps, GeoOrigin(lat_deg=lat, lon_deg=lon), ImportSettings(), log)
    return {b.osm_id: b for b in result.buildings}, log


def _good(way_id=1, node0=100, x=0.0):
    nodes, refs = _square(node0, x, 0, 20)
    return nodes + [_way(way_id, refs + refs[:1], {"building": "yes", "height": "12"})]


def _write(tmp_path, text, name="bad.osm"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _one_warning(log, osm_id):
    mine = [w for w in log.warnings if w.startswith(osm_id + ":")]
    assert len(mine) == 1, log.warnings
    return mine[0]


def test_way_with_missing_nodes_is_skipped_and_named(tmp_path):
    nodes, refs = _square(200, 40, 0, 10)
    text = _osm(*_good(), *nodes[:3], _way(2, refs + refs[:1], {"building": "yes"}))
    modelled, log = _import(_write(tmp_path, text))
    assert set(modelled) == {"way/1"}
    assert "skipped (missing_nodes): 1 of 5 nodes are missing" in _one_warning(log, "way/2")
    assert log.summary()["skipped"] == {"missing_nodes": 1}


def test_unclosed_building_way_is_skipped(tmp_path):
    nodes, refs = _square(200, 40, 0, 10)
    modelled, log = _import(_write(tmp_path, _osm(*_good(), *nodes, _way(2, refs, {"building": "yes"}))))
    assert set(modelled) == {"way/1"}
    assert "skipped (unclosed_way)" in _one_warning(log, "way/2")


def _relation(i, members, tags):
    ms = "".join(f'<member type="way" ref="{r}" role="{role}"/>' for r, role in members)
    kv = "".join(f'<tag k="{k}" v="{v}"/>' for k, v in tags.items())
    return f'<relation id="{i}">{ms}{kv}</relation>'


def test_relation_rings_assembled_from_several_ways_keep_the_courtyard(tmp_path):
    outer, o = _square(300, 0, 0, 40)
    inner, n = _square(400, 15, 15, 10)
    ways = [_way(31, [o[0], o[1], o[2]], {}), _way(32, [o[3], o[2]], {}), _way(33, [o[3], o[0]], {}),
            _way(34, n + n[:1], {})]
    rel = _relation(7, [(31, "outer"), (32, "outer"), (33, "outer"), (34, "inner")],
                    {"type": "multipolygon", "building": "yes", "building:levels": "4"})
    modelled, log = _import(_write(tmp_path, _osm(*outer, *inner, *ways, rel)))
    b = modelled["relation/7"]
    assert len(b.polygon_m.interiors) == 1 and b.heights.height_m == 12.0
    assert b.polygon_m.area == pytest.approx(40 * 40 - 10 * 10, rel=0.01)
    assert b.mesh.is_watertight and b.mesh.euler_number == 0
    assert log.warnings == []


def test_island_inside_a_courtyard_is_kept(tmp_path):
    outer, o = _square(300, 0, 0, 40)
    inner, n = _square(400, 10, 10, 20)
    island, i = _square(500, 15, 15, 10)
    well, w = _square(600, 18, 18, 4)  # the island has a courtyard of its own
    rel = _relation(7, [(31, "outer"), (34, "inner"), (35, "outer"), (36, "inner")],
                    {"type": "multipolygon", "building": "yes"})
    text = _osm(*outer, *inner, *island, *well, _way(31, o + o[:1], {}), _way(34, n + n[:1], {}),
                _way(35, i + i[:1], {}), _way(36, w + w[:1], {}), rel)
    modelled, log = _import(_write(tmp_path, text))
    b = modelled["relation/7"]
    assert b.polygon_m.geom_type == "MultiPolygon" and len(b.polygon_m.geoms) == 2
    assert sorted(len(g.interiors) for g in b.polygon_m.geoms) == [1, 1]
    assert b.polygon_m.area == pytest.approx(40 * 40 - 20 * 20 + 10 * 10 - 4 * 4, rel=0.01)
    assert b.mesh.is_watertight and b.mesh.volume == pytest.approx(b.polygon_m.area * 10.0)


def test_relation_with_missing_member_or_unclosable_ring_is_skipped(tmp_path):
    outer, o = _square(300, 0, 0, 40)
    ways = [_way(31, [o[0], o[1], o[2]], {}), _way(32, [o[3], o[2]], {})]
    missing = _relation(7, [(31, "outer"), (32, "outer"), (99, "outer")], {"type": "multipolygon", "building": "yes"})
    gap = _relation(8, [(31, "outer"), (32, "outer")], {"type": "multipolygon", "building": "yes"})
    modelled, log = _import(_write(tmp_path, _osm(*_good(x=100), *outer, *ways, missing, gap)))
    assert set(modelled) == {"way/1"}
    assert "skipped (missing_members): member way/99 missing from the file" in _one_warning(log, "relation/7")
    assert "skipped (unclosed_ring): 1 outer ring(s) cannot be closed" in _one_warning(log, "relation/8")


def test_self_intersecting_footprint_is_repaired(tmp_path):
    pts = [(0, 0), (20, 20), (20, 0), (0, 20)]  # a bow tie
    nodes = [_node(500 + k, x, y) for k, (x, y) in enumerate(pts)]
    modelled, log = _import(_write(tmp_path, _osm(*nodes, _way(5, [500, 501, 502, 503, 500], {"building": "yes"}))))
    b = modelled["way/5"]
    assert b.polygon_m.is_valid and b.polygon_m.geom_type == "MultiPolygon" and len(b.polygon_m.geoms) == 2
    assert b.polygon_m.area == pytest.approx(200.0, rel=0.02)  # two 10 m-high triangles of 100 m2
    assert b.mesh.is_watertight and b.mesh.volume == pytest.approx(b.polygon_m.area * 10.0)
    assert "repaired: invalid ring (Self-intersection" in _one_warning(log, "way/5")
    assert log.summary()["repaired"] == 1
    # two separate valid polygons, so the solid is two closed manifold prisms, not one sharing an edge
    first, second = b.polygon_m.geoms
    assert first.is_valid and second.is_valid and first.distance(second) > 0.01
    edges = np.unique(b.mesh.edges_sorted, axis=0, return_counts=True)[1]
    assert edges.max() == 2 and len(b.mesh.split(only_watertight=True)) == 2
    welded = b.mesh.copy()
    welded.merge_vertices()
    assert welded.is_watertight  # still manifold with coincident vertices welded
    assert "bow-tie" in _one_warning(log, "way/5")


def test_bow_tie_warning_is_printed_on_the_console(tmp_path):
    from vcpp.testing import context, instantiate
    from vcpp_osm.target import OsmTarget

    pts = [(0, 0), (20, 20), (20, 0), (0, 20)]
    nodes = [_node(500 + k, x, y) for k, (x, y) in enumerate(pts)]
    osm = _write(tmp_path, _osm(*nodes, _way(5, [500, 501, 502, 503, 500], {"building": "yes", "height": "10"})))
    scene = instantiate(OsmTarget, {"file": str(osm), "targets": ["way/5"]}).build(context())
    lines = scene.summary.lines  # what `vcpp scene` and `vcpp plan` print
    assert any(line.startswith("osm: warning: way/5: repaired:") and "bow-tie" in line for line in lines)


def test_zero_area_and_tiny_footprints_are_skipped(tmp_path):
    line = [_node(600 + k, 50 + 5 * k, 0) for k in range(3)]  # three collinear nodes
    tiny, t = _square(700, 90, 0, 0.5)
    text = _osm(*_good(), *line, _way(6, [600, 601, 602, 600], {"building": "yes"}),
                *tiny, _way(7, t + t[:1], {"building": "shed"}))
    modelled, log = _import(_write(tmp_path, text))
    assert set(modelled) == {"way/1"}
    assert "skipped (zero_area)" in _one_warning(log, "way/6")
    assert "skipped (too_small)" in _one_warning(log, "way/7")


def test_non_numeric_and_absurd_heights_warn_and_fall_back(tmp_path):
    a, ra = _square(200, 40, 0, 10)
    b, rb = _square(300, 80, 0, 10)
    text = _osm(*a, _way(2, ra + ra[:1], {"building": "yes", "height": "tall", "building:levels": "2"}),
                *b, _way(3, rb + rb[:1], {"building": "yes", "height": "5000"}))
    modelled, log = _import(_write(tmp_path, text))
    assert modelled["way/2"].heights.height_m == 6.0 and modelled["way/2"].heights.source == "levels"
    assert modelled["way/3"].heights.height_m == 10.0 and modelled["way/3"].heights.source == "default"
    assert _one_warning(log, "way/2") == "way/2: height: 'tall' is not a length; ignored"
    assert "5000 m is not a plausible height" in _one_warning(log, "way/3")
    assert log.summary()["heights"] == {"tags": 0, "levels": 1, "default": 1}


def test_duplicate_ids_keep_the_newer_version_with_a_warning(tmp_path):
    nodes, refs = _square(100, 0, 0, 20)
    v1 = _way(1, refs + refs[:1], {"building": "yes", "height": "5"}, extra=' version="1"')
    v2 = _way(1, refs + refs[:1], {"building": "yes", "height": "9"}, extra=' version="2"')
    modelled, log = _import(_write(tmp_path, _osm(*nodes, v2, v1, nodes[0])))
    assert modelled["way/1"].heights.height_m == 9.0
    assert "way/1: duplicate id in the file; the later copy is ignored" in log.warnings
    assert "node/100: duplicate id in the file; the later copy is ignored" in log.warnings
    assert log.counts["duplicate_ids"] == 2


def test_bad_coordinates_and_ids_are_warned(tmp_path):
    nodes, refs = _square(100, 0, 0, 20)
    nodes[1] = '<node id="101" lat="north" lon="24.94"/>'
    text = _osm(*nodes, '<node id="x1" lat="60" lon="24"/>', _way(1, refs + refs[:1], {"building": "yes"}),
                *_good(way_id=9, node0=900, x=100))
    modelled, log = _import(_write(tmp_path, text))
    assert set(modelled) == {"way/9"}
    assert any(w.startswith("node/101: coordinates lat='north'") for w in log.warnings)
    assert any(w.startswith("node/?: id 'x1' is not an integer") for w in log.warnings)
    assert "way/1: skipped (missing_nodes)" in _one_warning(log, "way/1")


@pytest.mark.parametrize("name, payload, message", [
    ("empty.osm", b"", "the map file is empty"),
    ("cut.osm", _osm(*_good()).encode()[:-40], "not readable OSM XML (truncated or corrupt?"),
    ("junk.osm", b"\x00\x01garbage", "not readable OSM XML"),
    ("html.osm", b"<html><body>rate limited</body></html>", "root element is <html>"),
    ("cut.osm.bz2", bz2.compress(_osm(*_good()).encode())[:50], "cannot decompress"),
    ("fake.osm.pbf", b"\x00\x00\x00\x0dnot a pbf at all", "not a readable OSM PBF file"),
    ("cut.json", json.dumps({"elements": []}).encode()[:-3], "not valid JSON"),
    ("other.json", b"[1, 2]", "JSON top level is not an object"),
    ("other2.geojson", b'{"type": "Topology"}', "neither an Overpass answer"),
])
def test_unparseable_files_raise_one_input_file_error(tmp_path, name, payload, message):
    path = tmp_path / name
    path.write_bytes(payload)
    with pytest.raises(InputFileError) as info:
        read_footprints(path, ImportLog())
    text = str(info.value)
    assert message in text and str(path) in text and "\n" not in text


def test_missing_file_is_an_input_file_error(tmp_path):
    with pytest.raises(InputFileError, match="map file not found"):
        read_footprints(tmp_path / "nope.osm", ImportLog())


def test_a_file_with_every_problem_still_imports_the_good_building(tmp_path):
    a, ra = _square(200, 40, 0, 10)
    zero = [_node(600 + k, 50 + 5 * k, 0) for k in range(3)]
    text = _osm(*_good(), *a[:3], _way(2, ra + ra[:1], {"building": "yes"}), _way(3, ra[:3], {"building": "yes"}),
                *zero, _way(6, [600, 601, 602, 600], {"building": "yes", "height": "x"}),
                _relation(9, [(77, "outer")], {"type": "multipolygon", "building": "yes"}), _way(1, [1, 2], {}))
    modelled, log = _import(_write(tmp_path, text))
    assert set(modelled) == {"way/1"}
    assert log.summary()["skipped"] == {"missing_members": 1, "missing_nodes": 1, "too_few_nodes": 1, "zero_area": 1}
    for osm_id in ("way/2", "way/3", "way/6", "relation/9"):
        assert any(w.startswith(osm_id + ": skipped") for w in log.warnings)


@pytest.mark.parametrize("name, keep_bytes, message", [
    ("Helsinki.osm.pbf", 300_000, "not a readable OSM PBF file (truncated or corrupt? PBF error: unexpected EOF)"),
    ("West-Oakland.osm.bz2", 6_000, "cannot decompress/read the file (Compressed file ended"),
])
def test_truncated_real_downloads_are_input_file_errors(tmp_path, osm_files, name, keep_bytes, message):
    source = next(p for p in osm_files.values() if p.name == name)
    cut = tmp_path / name
    cut.write_bytes(source.read_bytes()[:keep_bytes])
    with pytest.raises(InputFileError) as info:
        read_footprints(cut, ImportLog())
    assert message in str(info.value)
