"""Which buildings are targets (by OSM id, name, or point + radius) and which are obstacles."""

from __future__ import annotations

import re

from shapely import STRtree, union_all
from shapely.geometry import Point, Polygon

from vcpp.errors import MissionError
from vcpp_osm.importer import ImportResult
from vcpp_osm.records import GeoFootprint

_ID = re.compile(r"(?:^|openstreetmap\.org/)(way|relation)/(\d+)/?$")  # also the osm.org URL a user copies


def normalise(spec: str) -> str:
    """ "way/123" from "way/123", " way/123 " or "https://www.openstreetmap.org/way/123"; names as given."""
    m = _ID.search(spec.strip())
    return f"{m[1]}/{m[2]}" if m else spec.strip()


def matching_footprints(footprints: list[GeoFootprint], specs: tuple[str, ...]) -> list[GeoFootprint]:
    """Footprints named by ``specs`` (ids or names), to centre the frame before projecting."""
    wanted = {normalise(s).lower() for s in specs}
    return [fp for fp in footprints
            if fp.osm_id in wanted or fp.tags.get("name", "").strip().lower() in wanted]


def _by_spec(result: ImportResult, spec: str) -> list[int]:
    index = {b.osm_id: i for i, b in enumerate(result.buildings)}
    spec = normalise(spec)
    if _ID.search(spec):
        if spec in index:
            return [index[spec]]
        if spec in result.replaced:
            parts = [index[p] for p in result.replaced[spec] if p in index]
            if not parts:
                raise MissionError("target.targets", f"{spec} is modelled by building:parts, all of which were skipped")
            return parts
        why = result.log.skipped_ids.get(spec)
        raise MissionError("target.targets", f"{spec} is not modelled ({why})" if why
                           else f"{spec} is not a building in the map file")
    name = spec.strip().lower()
    hits = [i for i, b in enumerate(result.buildings) if b.name.strip().lower() == name]
    for outline, tags in result.outline_tags.items():
        if tags.get("name", "").strip().lower() == name:
            hits += [index[p] for p in result.replaced[outline] if p in index]
    if not hits:
        raise MissionError("target.targets", f"no modelled building is named '{spec}' "
                                             "(give an OSM id such as way/123 instead)")
    return hits


def select_targets(result: ImportResult, specs: tuple[str, ...], point_xy: tuple[float, float] | None,
                   radius_m: float, area_m: Polygon | None = None) -> list[int]:
    """Indices of target buildings; no specs, point or area: every modelled building. A building
    is in the area when a point inside its footprint is (so areas that tile a district share
    nobody out twice)."""
    if not specs and point_xy is None and area_m is None:
        return list(range(len(result.buildings)))
    chosen: list[int] = []
    for spec in specs:
        chosen += _by_spec(result, spec)
    if point_xy is not None:
        p = Point(point_xy)
        near = [i for i, b in enumerate(result.buildings) if b.polygon_m.distance(p) <= radius_m]
        if not near:
            raise MissionError("target.point_latlon_deg", f"no modelled building within radius_m = {radius_m:g} m")
        chosen += near
    if area_m is not None:
        inside = [i for i, b in enumerate(result.buildings) if area_m.contains(b.polygon_m.representative_point())]
        if not inside:
            raise MissionError("target.area_latlon_deg", "no modelled building has a point inside the area")
        chosen += inside
    return sorted(set(chosen))


def select_obstacles(result: ImportResult, targets: list[int], margin_m: float) -> list[int]:
    """Every other building within ``margin_m`` of a target footprint."""
    if not targets:
        return []
    tree = STRtree([b.polygon_m for b in result.buildings])
    zone = union_all([result.buildings[i].polygon_m for i in targets])
    near = tree.query(zone, predicate="dwithin", distance=margin_m)
    taken = set(targets)
    return sorted(int(i) for i in near if int(i) not in taken)
