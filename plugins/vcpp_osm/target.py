"""The ``osm`` target adapter: buildings from OpenStreetMap data as targets and obstacles."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from shapely.geometry import Polygon

from vcpp.errors import InputFileError
from vcpp.model.scene import GeoOrigin, ImportSummary, Scene
from vcpp.options import Annotated, Check, Ge, Gt, LatLonDeg, Options
from vcpp.stages.base import StageBase, StageContext
from vcpp_osm.footprints_geojson import footprints_collection
from vcpp_osm.group import target_meshes
from vcpp_osm.heights import HeightRules
from vcpp_osm.assemble import assemble
from vcpp_osm.importer import ImportResult, ImportSettings, build_buildings, centre_lonlat, read_data
from vcpp_osm.party import party_wall_m2
from vcpp_osm.project import lonlat_to_xy
from vcpp_osm.records import ImportLog
from vcpp_osm.select import matching_footprints, select_obstacles, select_targets
from vcpp_osm.summary import summary_lines
from vcpp_osm.zone import Selection, elements_near

HELSINKI = Path(__file__).resolve().parents[3] / "shared" / "data" / "osm" / "helsinki" / "Helsinki.osm.pbf"


def is_area(ring: tuple) -> bool:
    return len(ring) == 0 or len(ring) >= 3


def is_bbox(b: tuple) -> bool:
    return -90 <= b[0] < b[2] <= 90 and -180 <= b[1] < b[3] <= 180


class OsmTarget(StageBase):
    """Footprints from OSM XML / PBF, Overpass JSON or GeoJSON, extruded to their tagged heights.

    Targets: ``targets`` (OSM ids "way/123" / "relation/456", openstreetmap.org URLs, or name
    tags) and/or every building within ``radius_m`` of ``point_latlon_deg`` and/or every building
    with a point inside ``area_latlon_deg`` (a polygon of [lat, lon]) or ``bbox_latlon_deg``
    ([south, west, north, east]); none of these: all of them. Every other building within
    ``obstacle_margin_m`` of a target is an obstacle. Only the targets and those neighbours are
    modelled (a district in a national extract costs its own size, not the file's). Heights:
    height / building:height, else building:levels x ``level_height_m`` (+ roof), else
    ``default_height_m``; values above ``max_height_m`` are rejected with a warning. Footprints
    (or pieces, holes) under ``min_area_m2`` are dropped. ``use_parts``: model building:part
    objects instead of their outline; ``merge_touching``: touching targets become one solid.
    The ENU frame sits at the centre of the targets (or ``origin_latlon_deg``), at the ground,
    whose height is ``ground_alt_m`` above ``alt_ref``."""

    name: ClassVar[str] = "osm"
    conformance_options: ClassVar[dict] = {"file": str(HELSINKI), "targets": ["relation/6066"]}

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        file: Annotated[str, Check(str.strip, "the name of an OSM/Overpass/GeoJSON file")]
        """map file: OSM XML (.osm), PBF (.osm.pbf), Overpass JSON or GeoJSON footprints; a relative path starts at the mission file's folder"""
        format: Literal["auto", "xml", "pbf", "json"] = "auto"
        """how to read file ("auto": from its name: .pbf, .json/.geojson, else OSM XML)"""
        targets: tuple[Annotated[str, Check(str.strip, "an OSM id, URL or name")], ...] = ()
        """buildings to inspect: OSM ids ("way/123", "relation/456"), openstreetmap.org URLs or name tags (none of targets, point, area: every building in the file)"""
        point_latlon_deg: LatLonDeg | None = None
        """every building within radius_m of this [lat, lon] is a target (none: no point)"""
        radius_m: Annotated[float, Ge(0)] = 0.0
        """distance from point_latlon_deg to a building's footprint that makes it a target (0: the footprints containing the point)"""
        area_latlon_deg: Annotated[tuple[LatLonDeg, ...], Check(is_area, "empty or a polygon of at least 3 [lat, lon] points")] = ()
        """every building with a point inside this polygon of [lat, lon] is a target (empty: no area)"""
        bbox_latlon_deg: Annotated[tuple[float, float, float, float], Check(is_bbox, "[south, west, north, east] in degrees")] | None = None
        """the target area as a box [south, west, north, east] instead of area_latlon_deg (none: no box)"""
        obstacle_margin_m: Annotated[float, Ge(0)] = 30.0
        """every other building within this distance of a target is modelled as an obstacle"""
        level_height_m: Annotated[float, Gt(0)] = 3.0
        """height of one storey, for buildings tagged only with building:levels"""
        default_height_m: Annotated[float, Gt(0)] = 10.0
        """height of a building with no height or levels tag"""
        max_height_m: Annotated[float, Gt(0)] = 1000.0
        """tagged heights above this are implausible: ignored with a warning"""
        min_area_m2: Annotated[float, Ge(0)] = 1.0
        """footprints, pieces and holes smaller than this are dropped"""
        use_parts: bool = True
        """model a building's building:part objects (their own heights) instead of its outline"""
        merge_touching: bool = True
        """touching targets become one solid without the walls they share"""
        origin_latlon_deg: LatLonDeg | None = None
        """[lat, lon] of the local frame's origin (none: the centre of the targets)"""
        ground_alt_m: float = 0.0
        """altitude of the ground (z = 0) at the origin, above alt_ref"""
        alt_ref: Literal["ellipsoid", "amsl"] = "ellipsoid"
        """what ground_alt_m is measured from: the WGS84 ellipsoid or mean sea level"""

        def __post_init__(self) -> None:
            if self.default_height_m > self.max_height_m:
                raise ValueError(f"default_height_m: {self.default_height_m} exceeds max_height_m {self.max_height_m}")
            if self.area_latlon_deg and self.bbox_latlon_deg is not None:
                raise ValueError("area_latlon_deg: give either area_latlon_deg or bbox_latlon_deg, not both")

        def area_lonlat(self) -> tuple[tuple[float, float], ...]:
            """The target area as a (lon, lat) ring, or () when none is given."""
            if self.bbox_latlon_deg is not None:
                s, w, n, e = self.bbox_latlon_deg
                return ((w, s), (e, s), (e, n), (w, n))
            return tuple((lon, lat) for lat, lon in self.area_latlon_deg)

        def selection(self) -> Selection:
            point = None if self.point_latlon_deg is None else (self.point_latlon_deg[1], self.point_latlon_deg[0])
            return Selection(specs=self.targets, point_lonlat=point, radius_m=self.radius_m,
                             area_lonlat=self.area_lonlat(), margin_m=self.obstacle_margin_m)

    def settings(self) -> ImportSettings:
        o = self.options
        rules = HeightRules(level_height_m=o.level_height_m, default_height_m=o.default_height_m,
                            max_height_m=o.max_height_m)
        return ImportSettings(heights=rules, min_area_m2=o.min_area_m2, use_parts=o.use_parts)

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        path = ctx.resolve(o.file)
        log = ImportLog()
        data = read_data(path, log, o.format)
        sel = o.selection()
        keep = None if sel.everything else elements_near(data, sel)
        footprints = assemble(data, log, keep)
        if not footprints and keep is not None:  # nothing near: the whole file says why
            footprints = assemble(data, log := read_log(path, o.format))
        if not footprints:
            first = f"; first warning: {log.warnings[0]}" if log.warnings else ""
            raise InputFileError(f"{path}: no buildings found ({len(log.warnings)} warnings{first})")
        result = build_buildings(footprints, self._origin(footprints), self.settings(), log)
        point = area = None
        if o.point_latlon_deg is not None:
            point = tuple(lonlat_to_xy(result.frame, [[o.point_latlon_deg[1], o.point_latlon_deg[0]]])[0])
        if sel.area_lonlat:
            area = Polygon(lonlat_to_xy(result.frame, sel.area_lonlat))
        targets = select_targets(result, o.targets, point, o.radius_m, area)
        obstacles = select_obstacles(result, targets, o.obstacle_margin_m)
        return _scene(result, targets, obstacles, path, o.merge_touching)

    def _origin(self, footprints) -> GeoOrigin:
        o = self.options
        if o.origin_latlon_deg is not None:
            lat, lon = o.origin_latlon_deg
        elif o.area_lonlat() and not o.targets:
            ring = np.asarray(o.area_lonlat())
            lon, lat = (ring.min(axis=0) + ring.max(axis=0)) / 2
        elif o.point_latlon_deg is not None and not o.targets:
            lat, lon = o.point_latlon_deg
        else:
            lon, lat = centre_lonlat(matching_footprints(footprints, o.targets) or footprints)
        return GeoOrigin(lat_deg=float(lat), lon_deg=float(lon), alt_m=o.ground_alt_m, alt_ref=o.alt_ref)


def read_log(path: Path, fmt: str) -> ImportLog:
    """A fresh log holding what reading ``path`` reported (the read itself is cached)."""
    log = ImportLog()
    read_data(path, log, fmt)
    return log


def _scene(result: ImportResult, targets: list[int], obstacles: list[int], path: Path, merge: bool) -> Scene:
    tb = [result.buildings[i] for i in targets]
    ob = [result.buildings[i] for i in obstacles]
    meshes, names = target_meshes(tb, merge)
    hidden = party_wall_m2(tb, ob)
    surface = sum(m.area for m in meshes)
    summary = {"file": str(path), **result.log.summary(),
               "targets": len(tb), "target_meshes": len(meshes), "obstacles": len(ob),
               "target_area_m2": round(surface, 1), "party_wall_m2": round(hidden, 1)}
    footprints = footprints_collection(result.frame, tb, ob)
    # foreign members (RFC 7946 sec. 6.1): `vcpp scene` writes this file, so it carries the report
    footprints.update(import_summary=summary, import_warnings=list(result.log.warnings))
    report = ImportSummary(lines=tuple(summary_lines(path, result, tb, ob, names, hidden, surface)),
                           figures=summary, warnings=tuple(result.log.warnings), footprints_geojson=footprints)
    return Scene(targets=tuple(meshes), obstacles=tuple(b.mesh for b in ob), ground_z_m=0.0,
                 origin=result.frame.origin, target_names=tuple(names),
                 obstacle_names=tuple(b.osm_id for b in ob), summary=report)
