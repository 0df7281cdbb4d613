"""Which raw map elements can matter to a selection: its targets and every neighbour within the
obstacle margin, found on lon/lat bounding boxes before anything is assembled or modelled."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from vcpp_osm.records import OsmData, element_id, is_building, is_yes
from vcpp_osm.select import normalise

M_PER_DEG_LAT = 111_320.0
SLACK = 1.05  # the degree boxes are widened by 5 % (+ 1 m) so that no neighbour is missed


@dataclass(frozen=True)
class Selection:
    """Targets by ``specs`` (ids / names), a point + radius and / or an area (lon, lat ring)."""

    specs: tuple[str, ...] = ()
    point_lonlat: tuple[float, float] | None = None
    radius_m: float = 0.0
    area_lonlat: tuple[tuple[float, float], ...] = ()
    margin_m: float = 30.0

    @property
    def everything(self) -> bool:
        return not self.specs and self.point_lonlat is None and not self.area_lonlat


def elements_near(data: OsmData, sel: Selection) -> set[str]:
    """Ids ("way/1", "relation/2") of the building elements to assemble for ``sel``: the seeds
    (named, or whose box meets the point / area), everything whose box is within the margin of a
    seed's box, and the building:parts inside any outline kept (so an outline is modelled the
    same way as in a whole-file import)."""
    ids, boxes, parts, names = _building_boxes(data)
    seeds = _seeds(ids, boxes, names, sel)
    if not ids or not seeds.any():
        return {i for i, s in zip(ids, seeds) if s}
    tree = shapely.STRtree(shapely.box(*boxes.T))
    zone = shapely.box(*_widen(boxes[seeds], sel.margin_m).T)
    keep = np.zeros(len(ids), bool)
    keep[tree.query(zone, predicate="intersects")[1]] = True
    keep |= seeds
    outlines = keep & ~parts
    inside = tree.query(shapely.box(*boxes[outlines].T), predicate="intersects")[1]
    keep[inside[parts[inside]]] = True
    return {i for i, k in zip(ids, keep) if k}


def _seeds(ids, boxes, names, sel: Selection) -> np.ndarray:
    wanted = {normalise(s).lower() for s in sel.specs}
    seeds = np.array([i in wanted or n in wanted for i, n in zip(ids, names)], bool)
    areas = []
    if sel.point_lonlat is not None:
        lon, lat = sel.point_lonlat
        areas.append(_widen(np.array([[lon, lat, lon, lat]]), sel.radius_m)[0])
    if sel.area_lonlat:
        ring = np.asarray(sel.area_lonlat, float)
        areas.append(np.r_[ring.min(axis=0), ring.max(axis=0)])
    if areas and len(ids):
        hits = shapely.STRtree(shapely.box(*boxes.T)).query(shapely.box(*np.array(areas).T), predicate="intersects")
        seeds[hits[1]] = True
    return seeds


def _widen(boxes: np.ndarray, metres: float) -> np.ndarray:
    """(k, 4) lon/lat boxes grown by ``metres`` (plus slack) on every side."""
    d = (metres * SLACK + 1.0) / M_PER_DEG_LAT
    lat = np.maximum(np.abs(boxes[:, 1]), np.abs(boxes[:, 3]))
    dlon = d / np.maximum(np.cos(np.radians(np.minimum(lat + d, 89.9))), 1e-6)
    return boxes + np.column_stack([-dlon, -np.full(len(boxes), d), dlon, np.full(len(boxes), d)])


def _building_boxes(data: OsmData):
    """Per building way / multipolygon relation: id, (lon0, lat0, lon1, lat1), is-a-part, name."""
    way_box = {wid: w.bbox if hasattr(w, "bbox") else _points_box(_way_latlon(w, data)) for wid, w in data.ways.items()}
    ids, boxes, parts, names = [], [], [], []

    def add(osm_id, box, tags):
        ids.append(osm_id)
        boxes.append(box if box is not None else (math.nan,) * 4)
        parts.append(is_yes(tags.get("building:part")))
        names.append(tags.get("name", "").strip().lower())

    for rid, rel in data.relations.items():
        if rel.tags.get("type") != "multipolygon":
            continue
        outer = [data.ways[m.ref].tags for m in rel.members if m.type == "way" and m.ref in data.ways]
        tags = rel.tags if is_building(rel.tags) else next((t for t in outer if is_building(t)), None)
        if tags is None:
            continue
        member = [way_box.get(m.ref) if m.coords is None else _points_box(m.coords)
                  for m in rel.members if m.type == "way"]
        add(element_id("relation", rid), _union(member), {**tags, **rel.tags})
    for wid, way in data.ways.items():
        if is_building(way.tags):
            add(element_id("way", wid), way_box[wid], way.tags)
    arr = np.array(boxes, float).reshape(-1, 4)
    known = ~np.isnan(arr).any(axis=1)
    arr[~known] = 1e3  # far outside lon/lat space: never near anything (kept only as a seed)
    return ids, arr, np.array(parts, bool), names


def _way_latlon(way, data: OsmData):
    if way.coords is not None:
        return way.coords
    return [data.nodes.get(r) for r in way.refs]


def _points_box(latlon) -> tuple[float, float, float, float] | None:
    pts = [p for p in latlon if p is not None]
    if not pts:
        return None
    lats, lons = zip(*pts)
    return min(lons), min(lats), max(lons), max(lats)


def _union(boxes) -> tuple[float, float, float, float] | None:
    boxes = [b for b in boxes if b is not None]
    if not boxes:
        return None
    a = np.array(boxes)
    return a[:, 0].min(), a[:, 1].min(), a[:, 2].max(), a[:, 3].max()
