"""What `vcpp upload` sends: items from a .plan file, a plan folder, or a mission planned now."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from vcpp.errors import InputFileError, MissionError
from vcpp_mavlink.dialects import with_home
from vcpp_mavlink.items import FRAME_GLOBAL, MissionItem
from vcpp_mavlink.qgc_plan import FIRMWARE_NAME, plan_fence, read_plan
from vcpp_mavlink.wpl import read_wpl

NAME = re.compile(r"^(?P<stem>.+)_(?P<fw>ardupilot|px4)(?:_sortie(?P<k>\d+))?\.plan$")


@dataclass(frozen=True)
class UploadSource:
    label: str
    firmware: str
    mission: list[MissionItem]  # as the vehicle stores it (ArduPilot: home at item 0)
    fence_lat_lon: list[tuple[float, float]] | None
    max_altitude_m: float | None = None  # the plan's ceiling above home, when the source states it


def load_source(path: Path, firmware: str | None, sortie: int) -> UploadSource:
    path = Path(path)
    if path.is_dir():
        return from_plan_file(pick_plan_file(path, firmware, sortie))
    if path.suffix == ".plan":
        return from_plan_file(path)
    if path.suffix == ".waypoints":
        return from_wpl_file(path, firmware)
    if path.suffix == ".toml":
        return from_mission(path, firmware or "ardupilot", sortie)
    raise InputFileError(f"{path}: expected a .plan or .waypoints file, a plan folder or a mission .toml")


def pick_plan_file(folder: Path, firmware: str | None, sortie: int) -> Path:
    found = []
    for p in sorted(folder.glob("*.plan")):
        m = NAME.match(p.name)
        if m and (firmware is None or m["fw"] == firmware) and int(m["k"] or 1) == sortie:
            found.append(p)
    if not found:
        raise InputFileError(f"{folder}: no .plan file for sortie {sortie}"
                             + (f" and firmware {firmware}" if firmware else "") + " (add a qgc-plan output)")
    if len(found) > 1:
        names = ", ".join(p.name for p in found)
        raise InputFileError(f"{folder}: several .plan files match ({names}); choose with --firmware")
    return found[0]


def from_plan_file(path: Path) -> UploadSource:
    items, doc = read_plan(path)
    mission = doc["mission"]
    firmware = FIRMWARE_NAME.get(mission.get("firmwareType"))
    if firmware is None:
        raise InputFileError(f"{path}: firmwareType {mission.get('firmwareType')} is neither ArduPilot (3) nor PX4 (12)")
    if firmware == "ardupilot":
        home = mission.get("plannedHomePosition")
        if not isinstance(home, list) or len(home) != 3 or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in home):
            raise InputFileError(f"{path}: ArduPilot missions need plannedHomePosition [lat, lon, alt], got {home!r}")
        items = with_home(items, _HomeOnly(tuple(float(v) for v in home)))
    ceiling = (doc.get("vcpp") or {}).get("max_altitude_m") if isinstance(doc.get("vcpp"), dict) else None
    return UploadSource(label=str(path), firmware=firmware, mission=items, fence_lat_lon=plan_fence(doc, path),
                        max_altitude_m=float(ceiling) if isinstance(ceiling, (int, float)) else None)


def from_wpl_file(path: Path, firmware: str | None) -> UploadSource:
    """A QGC WPL 110 file holds no dialect: ArduPilot's (home at seq 0, in frame 0) unless
    ``--firmware px4``; uploaded as it is, item for item."""
    items = read_wpl(path)
    if not items:
        raise InputFileError(f"{path}: no mission items")
    fw = firmware or "ardupilot"
    if fw == "ardupilot" and items[0].frame != FRAME_GLOBAL:
        raise InputFileError(f"{path}: an ArduPilot .waypoints file starts with the home item (frame 0) at "
                             f"seq 0, this one with frame {items[0].frame}; for PX4 add --firmware px4")
    return UploadSource(label=str(path), firmware=fw, mission=items, fence_lat_lon=None)


def from_mission(path: Path, firmware: str, sortie: int) -> UploadSource:
    """Plan the mission now (nothing written) and take the sortie's items from the exporters' code,
    so the same safety check applies."""
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run
    from vcpp_mavlink.bundle import FlightOptions, flight_bundle

    plan = run(load_mission(path))
    bundle = flight_bundle(plan, FlightOptions(firmware=firmware))
    if not 1 <= sortie <= len(bundle.sorties):
        raise MissionError("--sortie", f"the plan has {len(bundle.sorties)} sortie(s), not {sortie}")
    s, items = bundle.sorties[sortie - 1], bundle.items[sortie - 1]
    items = with_home(items, s) if firmware == "ardupilot" else items
    return UploadSource(label=f"{path} (sortie {sortie})", firmware=firmware, mission=items,
                        fence_lat_lon=bundle.fence_lat_lon(), max_altitude_m=bundle.ceiling_m())


@dataclass(frozen=True)
class _HomeOnly:
    home_lat_lon_alt: tuple[float, float, float]
