"""OSM XML reader (.osm, .osm.bz2, .osm.gz, .osm.xz) into OsmData, streaming with ElementTree.

Kept by hand beside pyosmium (which reads the PBF files, ``read_pbf``) because pyosmium lacks,
measured by ``tools/osm_library_probe.py`` (``tools/results/osm_library_probe.txt``): JOSM's
``action="delete"`` (it returns the deleted building as a live one), a bad element (a
non-integer node ref aborts the whole file, where this reader drops that ref with a warning
naming the way) and .osm.xz files (not detected). Its speed is no reason either way: both read
the shipped XML extracts in well under a second.
"""

from __future__ import annotations

import bz2
import gzip
import lzma
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import IO

from vcpp import progress
from vcpp.errors import InputFileError
from vcpp_osm.records import ImportLog, Member, OsmData, Relation, Way
from vcpp_osm.store import Store

_OPENERS = {".bz2": bz2.open, ".gz": gzip.open, ".xz": lzma.open}


def open_maybe_compressed(path: Path) -> IO[bytes]:
    return _OPENERS.get(path.suffix.lower(), open)(path, "rb")


def read_osm_xml(path: Path, log: ImportLog) -> OsmData:
    """Parse an OSM XML file; a file that is not well-formed OSM XML raises InputFileError."""
    store = Store(log)
    try:
        with open_maybe_compressed(path) as stream:
            _parse(stream, store, path)
    except ET.ParseError as exc:
        raise InputFileError(f"{path}: not readable OSM XML (truncated or corrupt? {exc})") from None
    except (OSError, EOFError, lzma.LZMAError) as exc:
        raise InputFileError(f"{path}: cannot decompress/read the file ({exc})") from None
    return store.data


def _parse(stream: IO[bytes], store: Store, path: Path) -> None:
    context = ET.iterparse(stream, events=("end",))
    with progress.current().bar(None, f"osm: reading {path.name}", unit=" elements") as bar:
        for _, elem in context:
            if elem.tag in ("node", "way", "relation"):
                _element(elem, store)
                elem.clear()  # keep memory flat: the tree keeps only empty shells
                bar.update(1)
    root = getattr(context, "root", None)
    if root is not None and root.tag != "osm":
        raise InputFileError(f"{path}: root element is <{root.tag}>, expected <osm> (not an OSM XML file)")


def _tags(elem: ET.Element) -> dict[str, str]:
    return {t.get("k", ""): t.get("v", "") for t in elem.iter("tag")}


def _element(elem: ET.Element, store: Store) -> None:
    kind = elem.tag
    try:
        ident = int(elem.get("id", ""))
    except ValueError:
        store.log.warn(f"{kind}/?", f"id '{elem.get('id')}' is not an integer; element ignored")
        return
    if elem.get("action") == "delete" or elem.get("visible") == "false":
        return
    version = elem.get("version")
    if kind == "node":
        store.add_node(ident, elem.get("lat"), elem.get("lon"), version)
    elif kind == "way":
        refs = []
        for nd in elem.iter("nd"):
            try:
                refs.append(int(nd.get("ref", "")))
            except ValueError:
                store.log.warn(f"way/{ident}", f"node ref '{nd.get('ref')}' is not an integer; ignored")
        store.add_way(ident, Way(tuple(refs), _tags(elem)), version)
    else:
        members = []
        for m in elem.iter("member"):
            try:
                members.append(Member(m.get("type", ""), int(m.get("ref", "")), m.get("role", "")))
            except ValueError:
                store.log.warn(f"relation/{ident}", f"member ref '{m.get('ref')}' is not an integer; ignored")
        store.add_relation(ident, Relation(tuple(members), _tags(elem)), version)
