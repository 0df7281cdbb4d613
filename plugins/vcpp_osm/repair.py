"""Footprint clean-up with shapely: make_valid, slivers and tiny rings dropped, holes kept."""

from __future__ import annotations

from dataclasses import dataclass

import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

GRID_M = 0.001  # snap to millimetres: removes repeated points, keeps the output valid
ZERO_AREA_M2 = 0.01  # collinear nodes (after projection: a few mm2) count as zero area
SLIVER_HALF_WIDTH_M = 0.05  # area / perimeter below this (a strip under ~10 cm wide) is a sliver
APART_M = 0.01  # pieces that touch at a point or along an edge are each pulled in this far


@dataclass(frozen=True)
class Cleaned:
    geometry: Polygon | MultiPolygon | None
    notes: tuple[str, ...]  # what was repaired (empty: nothing)
    reason: str = ""  # why nothing is left (skip reason key), when geometry is None


def _polygons(geom: BaseGeometry) -> list[Polygon]:
    if isinstance(geom, Polygon):
        return [geom] if not geom.is_empty else []
    if hasattr(geom, "geoms"):
        return [p for g in geom.geoms for p in _polygons(g)]
    return []  # lines / points from collapsed parts


def _is_sliver(poly: Polygon) -> bool:
    return poly.length > 0 and poly.area / poly.length < SLIVER_HALF_WIDTH_M


def _valid_union(polys: list[Polygon], notes: list[str]) -> BaseGeometry:
    """Each outer ring with its holes made valid on its own, then united: OSM multipolygons may
    have islands inside a courtyard that touch or fill it, which make_valid on the whole
    MultiPolygon would cancel out (its even-odd rule) instead of keeping."""
    valid = []
    for poly in polys:
        if not poly.is_valid:
            notes.append(f"invalid ring ({shapely.is_valid_reason(poly)}) made valid")
            poly = shapely.make_valid(poly)
        valid.append(poly)
    if len(valid) == 1:
        return valid[0]
    merged = shapely.union_all(valid)
    if not MultiPolygon([p for g in valid for p in _polygons(g)]).is_valid:
        notes.append(f"{len(valid)} touching or overlapping outer rings merged")
    return merged


def _apart(parts: list[Polygon], notes: list[str]) -> list[Polygon]:
    """Pieces that touch (a bow-tie's two triangles meet at a point) would extrude into solids
    sharing a vertical edge, a non-manifold building: each touching piece is pulled in by
    ``APART_M`` so they become separate valid polygons."""
    touching = {i for i, a in enumerate(parts) for j, b in enumerate(parts) if i != j and a.intersects(b)}
    if not touching:
        return parts
    out = []
    for i, part in enumerate(parts):
        if i in touching:
            part = shapely.set_precision(part.buffer(-APART_M, join_style="mitre"), GRID_M)
        out.extend(p for p in _polygons(part) if p.area > 0)
    notes.append(f"{len(touching)} pieces touching at a point or edge (a bow-tie) made separate polygons, "
                 f"each pulled in {100 * APART_M:g} cm")
    return out


def clean_footprint(polys: list[Polygon], min_area_m2: float) -> Cleaned:
    """A valid (Multi)Polygon in metres from outer rings with their holes, or None with a reason
    ("zero_area", "too_small")."""
    notes: list[str] = []
    geom = shapely.set_precision(_valid_union(polys, notes), GRID_M)
    area = sum(p.area for p in polys)
    kept: list[Polygon] = []
    for part in _polygons(geom):
        if part.area < min_area_m2 or _is_sliver(part):
            notes.append(f"dropped a {part.area:.2f} m2 piece (sliver or under {min_area_m2:g} m2)")
            continue
        holes = [h for h in part.interiors if Polygon(h).area >= min_area_m2 and not _is_sliver(Polygon(h))]
        if len(holes) < len(part.interiors):
            notes.append(f"dropped {len(part.interiors) - len(holes)} hole(s) under {min_area_m2:g} m2 or slivers")
            part = Polygon(part.exterior, holes)
        kept.append(part)
    if not kept:
        reason = "zero_area" if area < ZERO_AREA_M2 else "too_small"
        return Cleaned(None, tuple(notes), reason)
    kept = _apart(kept, notes)
    out = kept[0] if len(kept) == 1 else MultiPolygon(kept)
    if not out.is_valid:  # dropping a hole can't break validity, but be sure before extruding
        out = shapely.set_precision(shapely.make_valid(out), GRID_M)
    return Cleaned(out, tuple(notes))
