"""Building footprints (geodetic rings) from closed ways and multipolygon relations."""

from __future__ import annotations

from typing import Hashable

from shapely.geometry import Polygon

from vcpp_osm.records import GeoFootprint, ImportLog, OsmData, Relation, Way, element_id, is_building, is_yes
from vcpp_osm.rings import join_rings

Ring = list[tuple[float, float]]  # (lon, lat)


class _Broken(Exception):
    """An element that cannot be assembled: (reason key, message)."""


def assemble(data: OsmData, log: ImportLog, keep: set[str] | None = None) -> list[GeoFootprint]:
    """Every building / building:part found, as GeoFootprints; broken ones are skipped with a warning.

    ``keep``: assemble only these element ids (see vcpp_osm.zone); every building is still counted
    as read, and only the kept ones are assembled or warned about."""
    out: list[GeoFootprint] = list(data.footprints)
    absorbed: dict[int, str] = {}  # way id -> relation id that models it
    for rid, rel in data.relations.items():
        tags = _relation_tags(rel, data)
        if tags is None:
            continue
        osm_id = element_id("relation", rid)
        log.counts["read"] += 1
        old_style = not is_building(rel.tags)  # the tags came from the outer way
        for m in rel.members:  # an outer way tagged as the building itself is the same building
            way = data.ways.get(m.ref) if m.type == "way" and m.role in ("outer", "") else None
            if way is not None and (old_style or not is_yes(way.tags.get("building:part"))):
                absorbed[m.ref] = osm_id
        if keep is not None and osm_id not in keep:
            continue
        try:
            out.append(GeoFootprint(osm_id, tags, _relation_polygons(rel, data, osm_id, log)))
        except _Broken as exc:
            log.skip(osm_id, *exc.args)
    for wid, way in data.ways.items():
        if not is_building(way.tags):
            continue
        osm_id = element_id("way", wid)
        if keep is not None and osm_id not in keep:
            log.counts["read"] += wid not in absorbed
            continue
        if wid in absorbed:
            log.warn(osm_id, f"is the outline of {absorbed[wid]}; modelled once, as the relation")
            continue
        log.counts["read"] += 1
        try:
            keys, ring = _way_points(way, data)
            if len(keys) < 4:
                raise _Broken("too_few_nodes", f"a closed footprint needs at least 3 distinct nodes, has {len(keys)} refs")
            if keys[0] != keys[-1]:
                raise _Broken("unclosed_way", "the way is tagged as a building but its first and last nodes differ")
            out.append(GeoFootprint(osm_id, dict(way.tags), [(ring, [])]))
        except _Broken as exc:
            log.skip(osm_id, *exc.args)
    return out


def _relation_tags(rel: Relation, data: OsmData) -> dict[str, str] | None:
    """Tags of a building multipolygon; old-style tagging (tags on the single outer way) is accepted."""
    if rel.tags.get("type") != "multipolygon":
        return None
    if is_building(rel.tags):
        return dict(rel.tags)
    outers = [m for m in rel.members if m.type == "way" and m.role == "outer"]
    if len(outers) == 1 and outers[0].ref in data.ways and is_building(data.ways[outers[0].ref].tags):
        return {**data.ways[outers[0].ref].tags, **{k: v for k, v in rel.tags.items() if k != "type"}}
    return None


def _way_points(way: Way, data: OsmData) -> tuple[list[Hashable], Ring]:
    """Node keys (ids, or coordinates when only geometry is known) and (lon, lat) points."""
    if way.coords is not None:
        coords = list(way.coords)
        keys: list[Hashable] = list(way.refs) if way.refs else list(coords)
    else:
        coords = [data.nodes.get(r) for r in way.refs]
        keys = list(way.refs)
    missing = sum(c is None for c in coords)
    if missing:
        raise _Broken("missing_nodes", f"{missing} of {len(coords)} nodes are missing from the file "
                                       "(cut at the extract's edge?)")
    return keys, [(lon, lat) for lat, lon in coords]


def _member_points(m, data: OsmData) -> tuple[list[Hashable], Ring]:
    way = data.ways.get(m.ref)
    if way is None or (way.coords is None and m.coords is not None):
        way = Way((), {}, m.coords)
    return _way_points(way, data)


def _relation_polygons(rel: Relation, data: OsmData, osm_id: str, log: ImportLog):
    rings: dict[str, list] = {"outer": [], "inner": []}
    coord_of: dict[Hashable, tuple[float, float]] = {}
    ways = [m for m in rel.members if m.type == "way"]
    missing = [f"way/{m.ref}" for m in ways if m.ref not in data.ways and m.coords is None]
    if missing:
        more = f" and {len(missing) - 3} more" if len(missing) > 3 else ""
        raise _Broken("missing_members", f"member {', '.join(missing[:3])}{more} missing from the file")
    for m in ways:
        role = "inner" if m.role == "inner" else "outer"
        if m.role not in ("inner", "outer", ""):
            log.warn(osm_id, f"member way/{m.ref} has role '{m.role}'; treated as outer")
        try:
            keys, pts = _member_points(m, data)
        except _Broken as exc:
            raise _Broken(exc.args[0], f"member way/{m.ref}: {exc.args[1]}") from None
        coord_of.update(zip(keys, pts))
        rings[role].append(keys)
    if not rings["outer"]:
        raise _Broken("missing_members", "the multipolygon has no outer way")
    closed = {}
    for role, segs in rings.items():
        joined, unclosed = join_rings(segs)
        if unclosed:
            raise _Broken("unclosed_ring", f"{unclosed} {role} ring(s) cannot be closed from the member ways")
        closed[role] = [[coord_of[k] for k in ring] for ring in joined]
    return _nest(closed["outer"], closed["inner"], osm_id, log)


def _nest(outers: list[Ring], inners: list[Ring], osm_id: str, log: ImportLog):
    """Assign each inner ring to the smallest outer ring that contains it."""
    shells = sorted(outers, key=lambda r: -abs(Polygon(r).area) if len(r) >= 4 else 0.0)
    holes: list[list[Ring]] = [[] for _ in shells]
    shell_polys = [Polygon(r).buffer(0) if len(r) >= 4 else None for r in shells]
    for inner in inners:
        if len(inner) < 4:
            log.warn(osm_id, "an inner ring has fewer than 3 distinct nodes; dropped")
            continue
        ring = Polygon(inner).buffer(0)
        # the smallest outer ring around it (an island in a courtyard may have a courtyard too)
        order = [i for i in reversed(range(len(shells))) if shell_polys[i] is not None]
        host = next((i for i in order if shell_polys[i].covers(ring)), None)
        if host is None:  # a hole crossing its outline (bad data): make_valid sorts it out later
            probe = ring.representative_point() if not ring.is_empty else Polygon(inner).centroid
            host = next((i for i in order if shell_polys[i].contains(probe)), None)
        if host is None:
            log.warn(osm_id, "an inner ring lies outside every outer ring; dropped")
            continue
        holes[host].append(inner)
    return [(s, h) for s, h in zip(shells, holes)]
