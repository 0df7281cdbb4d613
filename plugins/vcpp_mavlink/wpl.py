"""QGC WPL 110 text missions (``.waypoints``), written and read.

Kept by hand beside pymavlink's ``mavwp.MAVWPLoader`` because its ``save`` writes six decimals
(1e-6 degree, up to 5.6 cm of rounding where MISSION_ITEM_INT carries 1e-7 degree: one shipped
Helsinki waypoint moves 13.4 mm), straight to the named file (not all-or-nothing), and its
items are float MISSION_ITEMs; this writer keeps eight decimals and the e7 integers
(``tools/mavlink_library_probe.py``, ``tools/results/mavlink_library_probe.txt``).
"""

from __future__ import annotations

import math
from pathlib import Path

from vcpp.errors import InputFileError
from vcpp_mavlink.items import POSITION_FRAMES, MissionItem, carries_position, e7

HEADER = "QGC WPL 110"


def wpl_text(items: list[MissionItem]) -> str:
    """One line per item, tab separated; the caller includes ArduPilot's home item at seq 0."""
    lines = [HEADER]
    for seq, item in enumerate(items):
        if item.has_position:
            x, y = f"{item.lat_deg:.8f}", f"{item.lon_deg:.8f}"
        else:
            x, y = f"{float(item.x):.8f}", f"{float(item.y):.8f}"
        params = "\t".join(_num(v) for v in item.params)
        lines.append(f"{seq}\t{1 if seq == 0 else 0}\t{item.frame}\t{item.command}\t{params}\t"
                     f"{x}\t{y}\t{item.z:.6f}\t{item.autocontinue}")
    return "\n".join(lines) + "\n"


def _num(v: float) -> str:
    return "nan" if math.isnan(v) else f"{v:.8f}"


def read_wpl(path: Path) -> list[MissionItem]:
    """Items of a WPL 110 file (seq order checked)."""
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read ({exc.strerror})") from None
    if not lines or not lines[0].startswith("QGC WPL 110"):
        raise InputFileError(f"{path}: not a QGC WPL 110 file (first line {lines[:1]})")
    out = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        f = line.split("\t")
        try:
            if len(f) != 12 or int(f[0]) != len(out):
                raise ValueError
            frame, command, autocontinue = int(f[2]), int(f[3]), int(f[11])
            p = [float(v) for v in f[4:8]]
            lat, lon, z = float(f[8]), float(f[9]), float(f[10])
            x, y = (e7(lat), e7(lon)) if frame in POSITION_FRAMES and carries_position(command) else (int(round(lat)), int(round(lon)))
        except (ValueError, OverflowError):
            raise InputFileError(f"{path}: line {n} is not item {len(out)} with 12 tab-separated numeric fields "
                                 "(seq, current, frame, command, 4 params, lat, lon, alt, autocontinue)") from None
        out.append(MissionItem(command=command, frame=frame, param1=p[0], param2=p[1], param3=p[2],
                               param4=p[3], x=x, y=y, z=z, autocontinue=autocontinue))
    return out
