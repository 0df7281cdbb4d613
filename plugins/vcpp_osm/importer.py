"""Map file -> modelled buildings: read, assemble, project, repair, parts, heights, extrude."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from shapely.geometry import MultiPolygon, Polygon

from vcpp.geo import LocalFrame
from vcpp.model.scene import GeoOrigin
from vcpp_osm.assemble import assemble
from vcpp_osm.building import Building
from vcpp_osm.extrude import extrude, is_closed_outward
from vcpp_osm.heights import HeightRules, resolve_heights
from vcpp_osm.parts import assign_parts
from vcpp_osm.project import lonlat_to_xy
from vcpp_osm.reader import Format, read_map
from vcpp_osm.records import GeoFootprint, ImportLog, OsmData
from vcpp_osm.repair import clean_footprint


@dataclass(frozen=True)
class ImportSettings:
    heights: HeightRules = HeightRules()
    min_area_m2: float = 1.0
    use_parts: bool = True


@dataclass(frozen=True)
class _Flat:
    """A footprint projected and repaired, before heights and extrusion."""

    fp: GeoFootprint
    polygon_m: Polygon | MultiPolygon


@dataclass
class ImportResult:
    buildings: list[Building]
    replaced: dict[str, list[str]]  # outline id -> ids of the parts modelled instead
    outline_tags: dict[str, dict[str, str]]  # tags of the outlines replaced by parts
    frame: LocalFrame
    log: ImportLog
    settings: ImportSettings


def read_footprints(path: Path, log: ImportLog, fmt: Format = "auto",
                    keep: set[str] | None = None) -> list[GeoFootprint]:
    """The building / building:part footprints in a map file (geodetic), all or only the element
    ids in ``keep``; the warnings and counts of reading go to ``log``."""
    return assemble(read_data(path, log, fmt), log, keep)


def read_data(path: Path, log: ImportLog, fmt: Format = "auto") -> OsmData:
    """The raw elements of a map file; re-reading an unchanged file in the same process is free."""
    path = Path(path).resolve()
    stat = path.stat() if path.is_file() else None
    if stat is None or stat.st_size == 0:
        return read_map(path, log, fmt)  # the reader raises the right error
    data, read_log = _read_cached(path, stat.st_mtime_ns, stat.st_size, fmt)
    log.warnings.extend(read_log.warnings)
    for mine, theirs in ((log.skipped, read_log.skipped), (log.counts, read_log.counts)):
        mine.update(theirs)
    log.skipped_ids.update(read_log.skipped_ids)
    return data


@lru_cache(maxsize=4)
def _read_cached(path: Path, mtime_ns: int, size: int, fmt: str) -> tuple[OsmData, ImportLog]:
    log = ImportLog()
    return read_map(path, log, fmt), log


def centre_lonlat(footprints: list[GeoFootprint]) -> tuple[float, float]:
    """Centre of the footprints' lon/lat bounding box."""
    pts = np.array([p for fp in footprints for shell, _ in fp.polygons for p in shell], float)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return float((lo[0] + hi[0]) / 2), float((lo[1] + hi[1]) / 2)


def build_buildings(footprints: list[GeoFootprint], origin: GeoOrigin, settings: ImportSettings,
                    log: ImportLog) -> ImportResult:
    """Project into the ENU frame at ``origin`` (ground height), repair, pick parts, extrude."""
    frame = LocalFrame(origin)
    flats = _project_and_clean(footprints, frame, settings, log)
    outlines = [f for f in flats if not f.fp.is_part]
    parts = [f for f in flats if f.fp.is_part] if settings.use_parts else []
    if not settings.use_parts:
        log.counts["parts_ignored"] = sum(f.fp.is_part for f in flats)
    owned = assign_parts(outlines, parts)
    replaced = {outlines[i].fp.osm_id: [parts[j].fp.osm_id for j in js] for i, js in owned.items()}
    parent = {parts[j].fp.osm_id: outlines[i].fp.osm_id for i, js in owned.items() for j in js}
    log.counts["replaced_by_parts"] = len(replaced)
    buildings = []
    for flat in [o for i, o in enumerate(outlines) if i not in owned] + parts:
        b = _model(flat, parent.get(flat.fp.osm_id), settings, log)
        if b is not None:
            buildings.append(b)
    log.counts["modelled"] = sum(b.kind == "building" for b in buildings)
    log.counts["parts_modelled"] = sum(b.kind == "part" for b in buildings)
    outline_tags = {outlines[i].fp.osm_id: outlines[i].fp.tags for i in owned}
    return ImportResult(buildings, replaced, outline_tags, frame, log, settings)


def _project_and_clean(footprints, frame, settings, log) -> list[_Flat]:
    rings = [r for fp in footprints for shell, holes in fp.polygons for r in (shell, *holes)]
    sizes = [len(r) for r in rings]
    allxy = lonlat_to_xy(frame, np.array([p for r in rings for p in r], float)) if rings else np.zeros((0, 2))
    split = iter(np.split(allxy, np.cumsum(sizes)[:-1]) if rings else [])
    out = []
    for fp in footprints:
        polys = []
        for shell, holes in fp.polygons:
            shell_xy, holes_xy = next(split), [next(split) for _ in holes]
            polys.append((shell_xy, holes_xy))
        try:
            shapes = _polygons(polys)
        except ValueError as exc:
            log.skip(fp.osm_id, "bad_geometry", str(exc))
            continue
        cleaned = clean_footprint(shapes, settings.min_area_m2)
        if cleaned.geometry is None:
            what = ("the footprint has (almost) no area" if cleaned.reason == "zero_area" else
                    f"nothing of at least min_area_m2 = {settings.min_area_m2:g} is left after repair")
            log.skip(fp.osm_id, cleaned.reason, f"{what} ({sum(p.area for p in shapes):.3g} m2)")
            continue
        if cleaned.notes:
            log.counts["repaired"] += 1
            log.warn(fp.osm_id, "repaired: " + "; ".join(cleaned.notes))
        out.append(_Flat(fp, cleaned.geometry))
    return out


def _polygons(polys) -> list[Polygon]:
    shapes = []
    for shell, holes in polys:
        if len(shell) < 4 or any(len(h) < 4 for h in holes):
            raise ValueError("a ring has fewer than 3 distinct points")
        shapes.append(Polygon(shell, list(holes)))
    return shapes


def _model(flat: _Flat, parent: str | None, settings: ImportSettings, log: ImportLog) -> Building | None:
    fp = flat.fp
    h = resolve_heights(fp.tags, fp.osm_id, log, settings.heights)
    if h.height_m <= h.min_height_m:
        log.skip(fp.osm_id, "bad_height", f"height {h.height_m:g} m is not above min_height {h.min_height_m:g} m")
        return None
    mesh = extrude(flat.polygon_m, h.min_height_m, h.height_m)
    if not is_closed_outward(mesh):
        log.skip(fp.osm_id, "mesh_failed", "extruded mesh is not closed and outward-oriented")
        return None
    log.heights[h.source] += 1
    kind = "part" if fp.is_part else "building"
    return Building(fp.osm_id, kind, fp.tags, flat.polygon_m, h, mesh, parent)
