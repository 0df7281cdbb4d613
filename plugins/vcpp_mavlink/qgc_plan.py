"""QGroundControl ``.plan`` files (JSON, SimpleItems only), written and read."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from pymavlink.dialects.v20 import common as mav

from vcpp.errors import InputFileError
from vcpp_mavlink.dialects import FIRMWARE_ID
from vcpp_mavlink.items import FRAME_RELATIVE_ALT, MissionItem, carries_position, e7

ALTITUDE_MODE_RELATIVE = 1
ALTITUDE_FRAMES = {"plannedHomePosition": "metres above mean sea level (AMSL, EGM96 geoid)",
                   "items": "metres above home (MAV_FRAME_GLOBAL_RELATIVE_ALT, frame 3)",
                   "max_altitude_m": "metres above the ground at home"}
FIRMWARE_NAME = {v: k for k, v in FIRMWARE_ID.items()}


def plan_document(items: list[MissionItem], *, firmware: str, home: tuple[float, float, float],
                  cruise_speed_m_s: float, fence_lat_lon: list[tuple[float, float]] | None = None,
                  max_altitude_m: float | None = None) -> dict:
    """The .plan JSON object for mission ``items`` (no home item: QGC keeps home apart). The
    ``vcpp`` table (ignored by QGroundControl) states each altitude's frame and the ceiling that
    `vcpp upload --set-fence-params` makes FENCE_ALT_MAX."""
    fence = []
    if fence_lat_lon:
        fence = [{"inclusion": True, "polygon": [[lat, lon] for lat, lon in fence_lat_lon], "version": 1}]
    return {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": FIRMWARE_ID[firmware],
            "vehicleType": mav.MAV_TYPE_QUADROTOR,
            "cruiseSpeed": cruise_speed_m_s,
            "hoverSpeed": cruise_speed_m_s,
            "plannedHomePosition": [home[0], home[1], home[2]],
            "items": [_simple_item(item, i + 1) for i, item in enumerate(items)],
        },
        "geoFence": {"version": 2, "circles": [], "polygons": fence},
        "rallyPoints": {"version": 2, "points": []},
        "vcpp": {"altitude_frames": ALTITUDE_FRAMES, "max_altitude_m": max_altitude_m},
    }


def _simple_item(item: MissionItem, jump_id: int) -> dict:
    if item.has_position:
        p5, p6 = item.lat_deg, item.lon_deg
    else:
        p5, p6 = float(item.x), float(item.y)
    params = [_json_float(v) for v in (*item.params, p5, p6, item.z)]
    return {
        "AMSLAltAboveTerrain": None,
        "Altitude": _json_float(item.z),
        "AltitudeMode": ALTITUDE_MODE_RELATIVE,
        "autoContinue": bool(item.autocontinue),
        "command": item.command,
        "doJumpId": jump_id,
        "frame": item.frame,
        "params": params,
        "type": "SimpleItem",
    }


def _json_float(v: float) -> float | None:
    return None if math.isnan(v) else float(v)


def write_plan(path: Path, document: dict) -> Path:
    path.write_text(json.dumps(document, indent=4, allow_nan=False) + "\n")
    return path


def read_plan(path: Path) -> tuple[list[MissionItem], dict[str, Any]]:
    """Mission items and the document from a .plan file (SimpleItems only)."""
    try:
        doc = json.loads(Path(path).read_text())
        mission = doc["mission"]
        raw_items = mission["items"]
        if not isinstance(mission, dict):
            raise TypeError("mission is not an object")
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputFileError(f"{path}: not a QGroundControl .plan file ({exc})") from None
    if not isinstance(raw_items, list):
        raise InputFileError(f"{path}: mission.items is not a list")
    out = [_item(path, i, raw) for i, raw in enumerate(raw_items)]
    return out, doc


def _item(path: Path, i: int, raw: Any) -> MissionItem:
    """One SimpleItem; anything malformed is one InputFileError naming the item and the field."""
    where = f"{path}: item {i + 1}"
    if not isinstance(raw, dict):
        raise InputFileError(f"{where} is not a JSON object")
    if raw.get("type") != "SimpleItem":
        raise InputFileError(f"{where} is a {raw.get('type')!r}; only SimpleItems are supported")
    params = raw.get("params")
    if not isinstance(params, list) or len(params) != 7:
        raise InputFileError(f"{where}: params must be a list of 7 numbers (null for unused), got {params!r}")
    try:
        p = [math.nan if v is None else _number(v) for v in params]
        frame, command = _integer(raw.get("frame")), _integer(raw.get("command"))
    except (TypeError, ValueError) as exc:
        raise InputFileError(f"{where}: {exc}") from None
    positional = frame in (0, FRAME_RELATIVE_ALT, 5, 6, 10, 11) and carries_position(command)
    if positional and not all(math.isfinite(v) for v in p[4:7]):
        raise InputFileError(f"{where}: latitude, longitude and altitude must be numbers, got {params[4:7]}")
    x, y = (e7(p[4]), e7(p[5])) if positional else (int(round(_finite(p[4]))), int(round(_finite(p[5]))))
    return MissionItem(command=command, frame=frame, param1=p[0], param2=p[1], param3=p[2], param4=p[3],
                       x=x, y=y, z=p[6], autocontinue=int(bool(raw.get("autoContinue", True))))


def _number(v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"param {v!r} is not a number")
    return float(v)


def _integer(v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError(f"frame and command must be integers, got {v!r}")
    return v


def _finite(v: float) -> float:
    return 0.0 if math.isnan(v) else v


def plan_fence(doc: dict, path: Path | str = ".plan") -> list[tuple[float, float]] | None:
    try:
        polygons = (doc.get("geoFence") or {}).get("polygons") or []
        if not polygons:
            return None
        return [(_number(a), _number(b)) for a, b in polygons[0]["polygon"]]
    except (AttributeError, KeyError, TypeError, ValueError) as exc:
        raise InputFileError(f"{path}: geoFence.polygons[0] is not a list of [lat, lon] numbers ({exc})") from None
