"""Selective import: modelling only the targets and their neighbours gives the same scene as
modelling the whole file and then selecting; area / bbox targets; the reader's filters."""

import numpy as np
import pytest

from vcpp.errors import MissionError
from vcpp.options import parse_options
from vcpp.testing import context
from vcpp_osm import target as target_module
from vcpp_osm.read_pbf import read_osm_pbf
from vcpp_osm.records import ImportLog
from vcpp_osm.target import OsmTarget
from vcpp_osm.zone import Selection, elements_near


def _build(**table):
    return OsmTarget(parse_options(OsmTarget.Options, table, "target")).build(context())


def _whole_file(monkeypatch, **table):
    """The same stage with the zone switched off: every building of the file is modelled."""
    monkeypatch.setattr(target_module, "elements_near", lambda data, sel: None)
    try:
        return _build(**table)
    finally:
        monkeypatch.undo()


def _fingerprint(scene):
    return (scene.target_names, scene.obstacle_names, scene.origin,
            [np.round(m.bounds, 6).tolist() for m in (*scene.targets, *scene.obstacles)],
            [round(m.area, 4) for m in (*scene.targets, *scene.obstacles)])


@pytest.mark.slow
@pytest.mark.parametrize("table", [
    {"targets": ["relation/6066"]},
    {"targets": ["Helsingin tuomiokirkko"], "obstacle_margin_m": 60.0},
    {"targets": ["way/419479428"], "merge_touching": False},
    {"point_latlon_deg": [60.167801, 24.938653], "radius_m": 40.0},
    {"bbox_latlon_deg": [60.1690, 24.9500, 60.1710, 24.9540]},
], ids=["id", "name", "outline-parts", "point", "bbox"])
def test_zone_import_equals_whole_file_import(osm_files, monkeypatch, table):
    table = {"file": str(osm_files["helsinki"]), **table}
    zoned = _build(**table)
    whole = _whole_file(monkeypatch, **table)
    assert _fingerprint(zoned) == _fingerprint(whole)
    assert zoned.summary.figures["buildings_modelled"] < whole.summary.figures["buildings_modelled"]


def test_area_polygon_and_bbox_select_the_same_buildings(osm_files):
    s, w, n, e = 60.1690, 24.9500, 60.1710, 24.9540
    by_box = _build(file=str(osm_files["helsinki"]), bbox_latlon_deg=[s, w, n, e])
    by_ring = _build(file=str(osm_files["helsinki"]), area_latlon_deg=[[s, w], [s, e], [n, e], [n, w]])
    assert by_box.target_names == by_ring.target_names and len(by_box.target_names) >= 5
    assert (by_box.origin.lat_deg, by_box.origin.lon_deg) == pytest.approx(((s + n) / 2, (w + e) / 2))
    features = by_box.summary.footprints_geojson["features"]
    for f in (f for f in features if f["properties"]["role"] == "target"):
        lon, lat = np.array(f["geometry"]["coordinates"][0][0] if f["geometry"]["type"] == "MultiPolygon"
                            else f["geometry"]["coordinates"][0]).T
        assert lon.max() > w and lon.min() < e and lat.max() > s and lat.min() < n  # it reaches into the box


@pytest.mark.parametrize("table, message", [
    ({"bbox_latlon_deg": [60.2, 24.9, 60.1, 25.0]}, "bbox_latlon_deg: must be [south, west, north, east] in degrees, got "),
    ({"area_latlon_deg": [[60.1, 24.9], [60.2, 24.9]]}, "area_latlon_deg: must be empty or a polygon of at least 3"),
    ({"area_latlon_deg": [[60.1, 24.9], [60.2, 24.9], [60.2, 25.0]], "bbox_latlon_deg": [60.1, 24.9, 60.2, 25.0]},
     "give either area_latlon_deg or bbox_latlon_deg"),
])
def test_impossible_areas_are_rejected(table, message):
    with pytest.raises(MissionError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_options(OsmTarget.Options, {"file": "x.osm", **table}, "target")


def test_area_without_buildings_is_a_mission_error(osm_files):
    with pytest.raises(MissionError, match="no modelled building has a point inside the area"):
        _build(file=str(osm_files["helsinki"]), bbox_latlon_deg=[60.0, 24.0, 60.0001, 24.0001])


def test_zone_keeps_the_seeds_their_neighbours_and_the_parts_of_kept_outlines(osm_files):
    data = read_osm_pbf(osm_files["helsinki"], ImportLog())
    keep = elements_near(data, Selection(specs=("way/419479428",), margin_m=0.0))
    parts = [f"way/{w}" for w, way in data.ways.items() if way.tags.get("building:part")]
    assert "way/419479428" in keep and "way/234870674" in keep  # the cathedral and its dome part
    assert len(keep) < 40 and len(set(parts) & keep) >= 11
    far = elements_near(data, Selection(specs=("way/419479428",), margin_m=500.0))
    assert keep < far


def test_the_pbf_reader_passes_only_buildings_and_multipolygon_ways_to_python(osm_files):
    data = read_osm_pbf(osm_files["helsinki"], ImportLog())
    members = {m.ref for r in data.relations.values() for m in r.members if m.type == "way"}
    assert not data.nodes  # locations stay in libosmium; the ways carry their coordinates
    assert all(w.coords is not None and len(w.coords) >= len(w.refs) for w in data.ways.values())
    assert all(wid in members or "building" in w.tags or "building:part" in w.tags for wid, w in data.ways.items())
    assert all(r.tags.get("type") == "multipolygon" for r in data.relations.values())
