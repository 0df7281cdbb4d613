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
    for w in progress.current().iterate(ways, f"osm: reading ways of {Path(path).name}", unit=" ways"):
        tags = w.tags
        if w.id in wanted or any(k in tags for k in BUILDING_KEYS):
            # node ids only where they matter: joining member rings, or telling an unclosed way;
            # a closed building way is keyed by its coordinates (Way.refs == ()), same verdicts
            ids = w.id in wanted or not w.ends_have_same_id()
            refs = tuple(n.ref for n in w.nodes) if ids else ()
            store.add_way(w.id, PbfWay(refs, dict(tags), _line(w)), w.version)


class PbfWay(Way):
    """A way whose coordinates stay in the array libosmium's WKB gave until someone reads them
    as (lat, lon) tuples: the zone needs only ``bbox``, so the ways outside it are never converted."""

    def __init__(self, refs: tuple[int, ...], tags: dict[str, str], line):
        self.refs, self.tags = refs, tags
        self._line = line  # (n, 2) lon/lat array, or per-node (lat, lon) / None when a node is missing
        if isinstance(line, np.ndarray):
            lo, hi = line.min(axis=0), line.max(axis=0)
            self.bbox = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
        else:
            known = [p for p in line if p is not None]
            self.bbox = None if not known else (min(p[1] for p in known), min(p[0] for p in known),
                                                 max(p[1] for p in known), max(p[0] for p in known))

    @property
    def coords(self):
        if isinstance(self._line, np.ndarray):
            self._line = tuple(map(tuple, self._line[:, ::-1].tolist()))
        return self._line


_WKB = osmium.geom.WKBFactory()


def _line(w) -> np.ndarray | tuple:
    """(n, 2) lon/lat of every node from the WKB line libosmium builds (little-endian: 1 byte
    order, 4 type, 4 count, then doubles), or per-node (lat, lon) / None when a node is missing."""
    try:
        raw = bytes.fromhex(_WKB.create_linestring(w, osmium.geom.ALL))
    except (osmium.InvalidLocationError, RuntimeError):  # also "need at least two points"
        return tuple((n.lat, n.lon) if n.location.valid() else None for n in w.nodes)
    order = "<" if raw[0] == 1 else ">"
    if int.from_bytes(raw[1:5], "little" if order == "<" else "big") != 2:  # not a plain 2D LineString
        return shapely.get_coordinates(shapely.from_wkb(raw))
    return np.frombuffer(raw, dtype=f"{order}f8", offset=9).reshape(-1, 2)
