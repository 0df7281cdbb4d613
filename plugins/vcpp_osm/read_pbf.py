"""OSM PBF reader: only buildings and the ways of multipolygons reach Python, through pyosmium filters.

Nodes never cross into Python: libosmium keeps their locations (``with_locations``) and its
filters drop everything that is not a building way or a multipolygon relation, so a 17k-building
extract costs a few C++ passes instead of a Python loop over every node. The rest of the import
(assembly, repair, parts) is the same code as for the other formats, so every guarantee holds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import osmium
import shapely
from osmium.filter import EntityFilter, TagFilter

from vcpp import progress
from vcpp.errors import InputFileError
from vcpp_osm.records import ImportLog, Member, OsmData, Relation, Way
from vcpp_osm.store import Store

_KINDS = {"n": "node", "w": "way", "r": "relation"}
BUILDING_KEYS = ("building", "building:part")


def read_osm_pbf(path: Path, log: ImportLog) -> OsmData:
    """Building ways (with coordinates), multipolygon relations and their member ways of a
    .osm.pbf; an unreadable file raises InputFileError."""
    store = Store(log)
    try:
        _read(str(path), store)
    except RuntimeError as exc:
        raise InputFileError(f"{path}: not a readable OSM PBF file (truncated or corrupt? {exc})") from None
    return store.data


def _read(path: str, store: Store) -> None:
    rels = osmium.FileProcessor(path, osmium.osm.RELATION).with_filter(TagFilter(("type", "multipolygon")))
    for r in rels:
        members = tuple(Member(_KINDS.get(m.type, m.type), m.ref, m.role) for m in r.members)
        store.add_relation(r.id, Relation(members, dict(r.tags)), r.version)
    wanted = {m.ref for rel in store.data.relations.values() for m in rel.members if m.type == "way"}
    # nodes only feed the location cache: the entity filter drops them before Python sees them
    ways = (osmium.FileProcessor(path, osmium.osm.NODE | osmium.osm.WAY).with_locations()
            .with_filter(EntityFilter(osmium.osm.WAY)))
    kept, wkbs = [], []
    for w in progress.current().iterate(ways, f"osm: reading ways of {Path(path).name}", unit=" ways"):
        tags = w.tags
        if w.id in wanted or any(k in tags for k in BUILDING_KEYS):
            # node ids only where they matter: joining member rings, or telling an unclosed way;
            # a closed building way is keyed by its coordinates (Way.refs == ()), same verdicts
            ids = w.id in wanted or not w.ends_have_same_id()
            kept.append((w.id, tuple(n.ref for n in w.nodes) if ids else (), dict(tags), w.version))
            wkbs.append(_wkb(w))
    for (ident, refs, tags, version), coords in zip(kept, _coords(wkbs)):
        store.add_way(ident, Way(refs, tags, coords), version)


_WKB = osmium.geom.WKBFactory()


def _wkb(w) -> str | tuple:
    """The way's line as WKB (built in C++), or its per-node (lat, lon) / None when a node is missing."""
    try:
        return _WKB.create_linestring(w, osmium.geom.ALL)
    except (osmium.InvalidLocationError, RuntimeError):  # also "need at least two points"
        return tuple((n.lat, n.lon) if n.location.valid() else None for n in w.nodes)


def _coords(wkbs: list) -> list[tuple]:
    """(lat, lon) per node for every way, the WKB ones decoded by shapely in one call."""
    which = [i for i, g in enumerate(wkbs) if isinstance(g, str)]
    lines = shapely.from_wkb([wkbs[i] for i in which])
    xy, index = shapely.get_coordinates(lines, return_index=True)
    cuts = np.flatnonzero(np.diff(index)) + 1
    out = list(wkbs)
    for i, chunk in zip(which, np.split(xy[:, ::-1], cuts) if len(xy) else []):
        out[i] = tuple(map(tuple, chunk.tolist()))
    return out
