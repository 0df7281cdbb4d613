"""Short human-readable lines about an import, for the CLI to print."""

from __future__ import annotations

from pathlib import Path

from vcpp_osm.building import Building
from vcpp_osm.footprints_geojson import ATTRIBUTION
from vcpp_osm.importer import ImportResult


def _label(b: Building) -> str:
    return f"{b.osm_id} '{b.name}'" if b.name else b.osm_id

CONSOLE_WARNINGS = 10  # repairs that change a footprint's shape printed on the console, the rest counted


def summary_lines(path: Path, result: ImportResult, targets: list[Building], obstacles: list[Building],
                  mesh_names: list[str], party_m2: float = 0.0, area_m2: float = 0.0) -> list[str]:
    s = result.log.summary()
    rules = result.settings.heights
    skipped = ", ".join(f"{k} {v}" for k, v in s["skipped"].items()) or "none"
    h = s["heights"]
    names = ", ".join(_label(b) for b in targets[:5]) + (f" and {len(targets) - 5} more" if len(targets) > 5 else "")
    merged = f" as {len(mesh_names)} mesh(es) ({', '.join(mesh_names[:3])}{', ...' if len(mesh_names) > 3 else ''})" \
        if len(mesh_names) != len(targets) else ""
    lines = [
        f"osm: {path.name}: {s['buildings_read']} buildings read, {s['buildings_modelled']} modelled "
        f"+ {s['parts_modelled']} building:parts (replacing {s['outlines_replaced_by_parts']} outlines), "
        f"{s['repaired']} repaired, {s['skipped_total']} skipped ({skipped})",
        f"osm: heights from tags {h['tags']}, from levels {h['levels']} (x {rules.level_height_m:g} m), "
        f"default {h['default']} ({rules.default_height_m:g} m)",
        f"osm: {len(targets)} target(s): {names}{merged}; {len(obstacles)} obstacle(s) nearby",
        f"osm: {s['warnings']} warning(s); {ATTRIBUTION}",
    ]
    bowties = [w for w in result.log.warnings if "bow-tie" in w]
    lines += [f"osm: warning: {w}" for w in bowties[:CONSOLE_WARNINGS]]
    if len(bowties) > CONSOLE_WARNINGS:
        lines.append(f"osm: ... and {len(bowties) - CONSOLE_WARNINGS} more bow-tie repairs (footprints.geojson lists all)")
    if party_m2 > 0 and area_m2 > 0:
        lines.insert(3, f"osm: {party_m2:.0f} m2 ({100 * party_m2 / area_m2:.1f} %) of the target surface is "
                        "wall shared with a neighbour: no viewpoint can see it")
    return lines
