"""`vcpp osm-list FILE`: the buildings of a map file (ids, names, heights) to pick targets from."""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from vcpp.errors import InputFileError
from vcpp.model.scene import GeoOrigin
from vcpp.options import Options
from vcpp.stages import CommandProblem, StageBase, StageContext
from vcpp_osm.footprints_geojson import ATTRIBUTION
from vcpp_osm.importer import ImportSettings, build_buildings, centre_lonlat, read_footprints
from vcpp_osm.project import xy_to_lonlat
from vcpp_osm.records import ImportLog


class OsmListCommand(StageBase):
    """Import a map file as the ``osm`` target would and list what it modelled and skipped."""

    name: ClassVar[str] = "osm-list"
    help: ClassVar[str] = "list the buildings of an OSM / Overpass / GeoJSON file (ids, names, heights)"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        pass

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("file", type=Path, help="an .osm (XML), .osm.pbf, Overpass .json or .geojson file")
        parser.add_argument("--find", default="", help="only buildings whose id or name contains this text")
        parser.add_argument("--limit", type=int, default=40, help="at most this many rows (0: all)")
        parser.add_argument("--warnings", action="store_true", help="print every import warning too")
        parser.add_argument("--json", action="store_true", help="one JSON object: summary, buildings, warnings")

    def run(self, problem: CommandProblem, ctx: StageContext) -> int:
        args = problem.args
        log = ImportLog()
        footprints = read_footprints(args.file, log)
        if not footprints:
            raise InputFileError(f"{args.file}: no buildings found ({len(log.warnings)} warnings)")
        lon, lat = centre_lonlat(footprints)
        result = build_buildings(footprints, GeoOrigin(lat_deg=lat, lon_deg=lon), ImportSettings(), log)
        text = args.find.strip().lower()
        rows = [_row(result.frame, b, result.outline_tags.get(b.parent, {}).get("name", ""))
                for b in result.buildings]
        rows = [r for r in rows if any(text in str(r[k] or "").lower() for k in ("osm_id", "name", "part_of"))]
        if args.json:
            print(json.dumps({"summary": log.summary(), "buildings": rows, "warnings": log.warnings,
                              "attribution": ATTRIBUTION}, indent=1))
            return 0
        shown = rows if args.limit <= 0 else rows[:args.limit]
        for r in shown:
            print(f"{r['osm_id']:<18} {r['kind']:<8} {r['height_m']:6.1f} m ({r['height_source']:<7}) "
                  f"{r['area_m2']:8.0f} m2  {r['lat_deg']:.6f} {r['lon_deg']:.6f}  {r['name']}"
                  + (f"  [part of {r['part_of']}]" if r["part_of"] else ""))
        if len(shown) < len(rows):
            print(f"... {len(rows) - len(shown)} more (use --limit 0 or --find)")
        s = log.summary()
        print(f"{s['buildings_read']} read, {s['buildings_modelled']} modelled + {s['parts_modelled']} parts, "
              f"{s['skipped_total']} skipped {s['skipped']}, heights {s['heights']}; {ATTRIBUTION}")
        for w in log.warnings if args.warnings else ():
            print(f"warning: {w}")
        return 0


def _row(frame, b, outline_name: str) -> dict:
    """One building: where to point at it (lat/lon of a point inside) and what was modelled."""
    p = b.polygon_m.representative_point()
    lon, lat = xy_to_lonlat(frame, [[p.x, p.y]])[0]
    part_of = f"{b.parent} '{outline_name}'" if b.parent and outline_name else b.parent
    return {"osm_id": b.osm_id, "kind": b.kind, "name": b.name, "part_of": part_of,
            "height_m": b.heights.height_m, "min_height_m": b.heights.min_height_m,
            "height_source": b.heights.source, "area_m2": round(b.polygon_m.area, 1),
            "lat_deg": round(float(lat), 7), "lon_deg": round(float(lon), 7)}
