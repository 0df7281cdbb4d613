"""The ``osm`` target adapter: selection by id / name / point, obstacles, origin, info, options."""

import numpy as np
import pytest
from shapely.geometry import shape

from vcpp.errors import InputFileError, MissionError
from vcpp.options import parse_options
from vcpp.plugins import load_plugins
from vcpp.testing import check_target, context


def _build(tmp_path=None, **table):
    from vcpp_osm.target import OsmTarget
    return OsmTarget(parse_options(OsmTarget.Options, table, "target")).build(context(mission_dir=tmp_path))


@pytest.fixture(scope="module")
def archives(osm_files):
    return _build(file=str(osm_files["helsinki"]), targets=["relation/6066"])


def test_registered_and_conformant():
    cls = load_plugins().registries["targets"].get("osm")
    scene = check_target(cls)
    assert scene.target_names == ("relation/6066",)


def test_target_by_id_with_neighbours_as_obstacles(archives):
    s = archives
    assert s.target_names == ("relation/6066",) and len(s.targets) == 1
    assert s.obstacle_names == ("way/17359600", "way/17359934", "way/17360241", "way/17360284")
    assert s.ground_z_m == 0.0 and s.origin.alt_m == 0.0 and s.origin.alt_ref == "ellipsoid"
    # the frame sits at the target's centre: its footprint is centred on (0, 0)
    lo, hi = s.target.bounds
    assert np.allclose((lo[:2] + hi[:2]) / 2, 0.0, atol=0.5)
    features = s.summary.footprints_geojson["features"]
    roles = {f["properties"]["osm_id"]: f["properties"]["role"] for f in features}
    assert roles == {"relation/6066": "target", **{n: "obstacle" for n in s.obstacle_names}}
    target = shape(features[0]["geometry"])
    for name, mesh in zip(s.obstacle_names, s.obstacles):
        f = next(f for f in features if f["properties"]["osm_id"] == name)
        gap_deg = target.distance(shape(f["geometry"]))
        assert gap_deg * 111_000 * 0.5 < 30.0  # within the margin (generous degree-to-metre bound)
        assert mesh.is_watertight


def test_obstacle_margin_widens_and_narrows_the_obstacle_set(osm_files, archives):
    wide = _build(file=str(osm_files["helsinki"]), targets=["relation/6066"], obstacle_margin_m=80.0)
    none = _build(file=str(osm_files["helsinki"]), targets=["relation/6066"], obstacle_margin_m=0.0)
    assert set(archives.obstacle_names) < set(wide.obstacle_names) and len(wide.obstacle_names) > 10
    assert none.obstacle_names == ()


def test_the_import_summary_is_complete_for_the_cli(archives):
    summary = archives.summary.figures
    assert summary["buildings_read"] == 630 and summary["targets"] == 1 and summary["obstacles"] == 4
    # only the target and the buildings near it are modelled (and warned about): 8 of the 630
    assert summary["heights"] == {"tags": 0, "levels": 1, "default": 7}
    assert summary["skipped"] == {"missing_members": 1, "missing_nodes": 1}
    assert len(archives.summary.warnings) == summary["warnings"] == 2
    lines = archives.summary.lines
    assert lines[0].startswith("osm: Helsinki.osm.pbf: 630 buildings read, 8 modelled + 0 building:parts")
    assert "relation/6066 'Kansallisarkisto'" in lines[2]
    assert any("OpenStreetMap contributors, ODbL 1.0" in line for line in lines)
    fc = archives.summary.footprints_geojson
    assert fc["type"] == "FeatureCollection" and fc["license"] == "ODbL-1.0"
    assert fc["import_summary"] == summary and fc["import_warnings"] == list(archives.summary.warnings)
    props = fc["features"][0]["properties"]
    assert props["height_m"] == 10.0 and props["min_height_m"] == 0.0 and props["height_source"] == "default"
    ring = fc["features"][0]["geometry"]["coordinates"]
    assert len(ring) == 2  # the courtyard hole is in the GeoJSON too
    lon, lat = np.array(ring[0]).T
    assert 24.95 < lon.min() and lon.max() < 24.956 and 60.171 < lat.min() and lat.max() < 60.173


def test_target_by_name_and_outline_id_give_the_parts_merged_into_one_solid(osm_files):
    by_name = _build(file=str(osm_files["helsinki"]), targets=["Helsingin tuomiokirkko"])
    by_id = _build(file=str(osm_files["helsinki"]), targets=["way/419479428"], merge_touching=False)
    assert len(by_id.target_names) == 11 and "way/234870674" in by_id.target_names  # the central dome
    assert by_name.target_names == ("way/419479428",)  # the 11 touching parts as one solid
    (solid,) = by_name.targets
    assert solid.is_watertight and solid.is_winding_consistent
    assert solid.bounds[1][2] == 38.0 and by_id.target.bounds[1][2] == 38.0
    # the walls the parts share are gone: 30 % less surface, the union's volume (overlaps once)
    parts_area = sum(m.area for m in by_id.targets)
    assert solid.area < 0.75 * parts_area
    assert by_name.summary.figures["target_meshes"] == 1 and by_name.summary.figures["targets"] == 11
    assert "as 1 mesh(es) (way/419479428)" in by_name.summary.lines[2]


def test_target_by_point_and_radius(osm_files, archives):
    feature = archives.summary.footprints_geojson["features"][0]
    inside = shape(feature["geometry"]).representative_point()
    s = _build(file=str(osm_files["helsinki"]), point_latlon_deg=[inside.y, inside.x])
    assert s.target_names == ("relation/6066",)  # radius 0: the building under the point
    assert (s.origin.lat_deg, s.origin.lon_deg) == (inside.y, inside.x)
    courtyard = shape({"type": "Polygon", "coordinates": [feature["geometry"]["coordinates"][1]]}).centroid
    with pytest.raises(MissionError, match="no modelled building within radius_m = 0 m"):
        _build(file=str(osm_files["helsinki"]), point_latlon_deg=[courtyard.y, courtyard.x])
    wide = _build(file=str(osm_files["helsinki"]), point_latlon_deg=[courtyard.y, courtyard.x], radius_m=60.0)
    assert "relation/6066" in wide.target_names and len(wide.target_names) > 1


def test_all_buildings_are_targets_when_none_is_selected(osm_files):
    s = _build(file=str(osm_files["oakland"]), merge_touching=False)
    assert len(s.targets) == 23 and s.obstacles == ()
    assert all(m.is_watertight for m in s.targets)
    merged = _build(file=str(osm_files["oakland"]))  # row houses sharing walls become one solid each
    assert merged.summary.figures["targets"] == 23 and len(merged.targets) == 18
    joined = [n for n in merged.target_names if "+" in n]
    assert len(joined) == 2 and sum(n.count("+") + 1 for n in joined) == 7  # 7 houses in 2 rows
    assert all(m.is_watertight and m.is_winding_consistent for m in merged.targets)
    assert sum(m.volume for m in merged.targets) == pytest.approx(sum(m.volume for m in s.targets), rel=1e-3)


@pytest.mark.parametrize("targets, message", [
    (["way/1"], "target.targets: way/1 is not a building in the map file"),
    (["way/17361610"], "way/17361610 is not modelled (missing_nodes: 1 of 7 nodes are missing"),
    (["No Such House"], "no modelled building is named 'No Such House'"),
])
def test_unknown_or_skipped_targets_are_mission_errors(osm_files, targets, message):
    with pytest.raises(MissionError, match=message.replace("(", r"\(")):
        _build(file=str(osm_files["helsinki"]), targets=targets)


def test_point_with_no_building_near_is_a_mission_error(osm_files):
    with pytest.raises(MissionError, match="no modelled building within radius_m = 5 m"):
        _build(file=str(osm_files["helsinki"]), point_latlon_deg=[60.0, 24.0], radius_m=5.0)


@pytest.mark.parametrize("table, message", [
    ({"level_height_m": 0.0}, "level_height_m: must be > 0"),
    ({"radius_m": -1.0}, "radius_m: must be >= 0"),
    ({"point_latlon_deg": [95.0, 24.0]}, "point_latlon_deg\\[0\\]: must be in \\[-90, 90\\] deg, got 95.0"),
    ({"default_height_m": 2000.0}, "default_height_m: 2000.0 exceeds max_height_m"),
    ({"targets": [""]}, "targets\\[0\\]: must be an OSM id, URL or name, got ''"),
    ({"colour": "red"}, "unknown key 'colour'"),
])
def test_impossible_options_are_rejected(table, message):
    from vcpp_osm.target import OsmTarget
    with pytest.raises(MissionError, match=message):
        parse_options(OsmTarget.Options, {"file": "x.osm", **table}, "target")


def test_relative_file_resolves_against_the_mission_folder_and_empty_map_is_an_error(tmp_path):
    (tmp_path / "empty.osm").write_text('<?xml version="1.0"?><osm version="0.6"></osm>')
    with pytest.raises(InputFileError, match="empty.osm: no buildings found"):
        _build(tmp_path, file="empty.osm")


def test_overpass_timeout_remark_is_reported(tmp_path):
    (tmp_path / "timeout.json").write_text(
        '{"version": 0.6, "elements": [], "remark": "runtime error: Query timed out in \\"query\\" at line 3"}')
    with pytest.raises(InputFileError, match="no buildings found .*overpass: the server remarked: runtime error"):
        _build(tmp_path, file="timeout.json")


def test_target_by_the_url_a_user_copies_from_openstreetmap_org(osm_files, archives):
    s = _build(file=str(osm_files["helsinki"]), targets=[" https://www.openstreetmap.org/relation/6066 "])
    assert s.target_names == archives.target_names and s.origin == archives.origin


def test_party_walls_shared_with_neighbours_are_measured(osm_files, archives):
    import trimesh

    s = _build(file=str(osm_files["helsinki"]), point_latlon_deg=[60.167801, 24.938653], obstacle_margin_m=25.0)
    summary = s.summary.figures
    assert s.target_names == ("way/123525580",)  # Hotelli Torni, built against its neighbours
    share = summary["party_wall_m2"] / summary["target_area_m2"]
    # independent estimate: the share of surface samples lying on a neighbour's surface
    points, _ = trimesh.sample.sample_surface(s.targets[0], 20000, seed=1)
    _, dist, _ = trimesh.proximity.closest_point(trimesh.util.concatenate(list(s.obstacles)), points)
    assert share == pytest.approx((dist < 0.05).mean(), abs=0.005) and 0.02 < share < 0.04
    assert any("of the target surface is wall shared with a neighbour" in line for line in s.summary.lines)
    assert archives.summary.figures["party_wall_m2"] == 0.0  # the archive stands free
