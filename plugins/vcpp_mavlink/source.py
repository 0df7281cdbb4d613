"""What `vcpp upload` sends: items from a .plan file, a plan folder, or a mission planned now."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from vcpp.errors import InputFileError
from vcpp_mavlink.dialects import with_home
from vcpp_mavlink.items import FRAME_GLOBAL, MissionItem
from vcpp_mavlink.qgc_plan import FIRMWARE_NAME, plan_fence, read_plan
from vcpp_mavlink.wpl import read_wpl

NAME = re.compile(r"^(?P<stem>.+)_(?P<fw>ardupilot|px4)(?:_vehicle(?P<v>\d+))?(?:_sortie(?P<k>\d+))?"
                  r"\.(?:plan|waypoints)$")


@dataclass(frozen=True)
class UploadSource:
    label: str
    firmware: str
    mission: list[MissionItem]  # as the vehicle stores it (ArduPilot: home at item 0)
    fence_lat_lon: list[tuple[float, float]] | None
    max_altitude_m: float | None = None  # the plan's ceiling above home, when the source states it


def load_source(path: Path, firmware: str | None, sortie: int | None = None,
                vehicle: int | None = None, plugins=None) -> UploadSource:
    """The mission of ``vehicle`` (a fleet's, from 1) and its ``sortie`` (from 1). Either may be
    left out only where the source holds one choice; otherwise InputFileError names the choices.
    A mission .toml is planned with ``plugins`` (vcpp.plugins.Plugins; None: the pipeline loads them)."""
    path = Path(path)
    if path.is_dir():
        return from_plan_file(pick_plan_file(path, firmware, sortie, vehicle))
    if path.suffix in (".plan", ".waypoints"):
        _check_named(path, sortie, vehicle)
        return from_plan_file(path) if path.suffix == ".plan" else from_wpl_file(path, firmware)
    if path.suffix == ".toml":
        return from_mission(path, firmware or "ardupilot", sortie, vehicle, plugins)
    raise InputFileError(f"{path}: expected a .plan or .waypoints file, a plan folder or a mission .toml")


def pick_plan_file(folder: Path, firmware: str | None, sortie: int | None = None,
                   vehicle: int | None = None) -> Path:
    """The one .plan file of ``folder`` for the firmware, vehicle and sortie asked for; a file
    named without _vehicle<k> / _sortie<s> is vehicle 1 / sortie 1."""
    found = []
    for p in sorted(folder.glob("*.plan")):
        m = NAME.match(p.name)
        if m and (firmware is None or m["fw"] == firmware):
            found.append((p, m["fw"], int(m["v"] or 1), int(m["k"] or 1)))
    if not found:
        raise InputFileError(f"{folder}: no .plan file" + (f" for firmware {firmware}" if firmware else "")
                             + " (add a qgc-plan output)")
    firmwares = sorted({f[1] for f in found})
    if len(firmwares) > 1:
        raise InputFileError(f"{folder}: .plan files for {' and '.join(firmwares)}; choose one with --firmware")
    keys = [(v, k) for _, _, v, k in found]
    twice = [p.name for p, _, v, k in found if keys.count((v, k)) > 1]
    if twice:
        raise InputFileError(f"{folder}: {', '.join(twice)} are missions of the same vehicle and sortie; "
                             "give the file itself")
    return found[pick_sortie(keys, sortie, vehicle, str(folder))][0]


def _check_named(path: Path, sortie: int | None, vehicle: int | None) -> None:
    """A file given by name is uploaded as it is; --vehicle / --sortie may only confirm its name."""
    m = NAME.match(path.name)
    named = {"vehicle": int(m["v"] or 1), "sortie": int(m["k"] or 1)} if m else {}
    for key, want in (("vehicle", vehicle), ("sortie", sortie)):
        if want is not None and named.get(key, 1) != want:
            raise InputFileError(f"{path}: this file is {key} {named.get(key, 1)}'s mission, not {key} {want} "
                                 f"(give the plan folder to choose by --vehicle / --sortie)")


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


def from_mission(path: Path, firmware: str, sortie: int | None = None, vehicle: int | None = None,
                 plugins=None) -> UploadSource:
    """Plan the mission now (nothing written) and take the sortie's items from the exporters' code,
    so the same safety check applies."""
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run
    from vcpp_mavlink.bundle import FlightOptions, flight_bundle

    plan = run(load_mission(path), plugins)
    bundle = flight_bundle(plan, FlightOptions(firmware=firmware))
    k = pick_sortie([(s.vehicle, s.number) for s in bundle.sorties], sortie, vehicle, str(path))
    s, items = bundle.sorties[k], bundle.items[k]
    items = with_home(items, s) if firmware == "ardupilot" else items
    fleet = len({x.vehicle for x in bundle.sorties}) > 1
    return UploadSource(label=f"{path} ({f'vehicle {s.vehicle}, ' if fleet else ''}sortie {s.number})",
                        firmware=firmware, mission=items, fence_lat_lon=bundle.fence_lat_lon(),
                        max_altitude_m=bundle.ceiling_m())


def pick_sortie(keys: list[tuple[int, int]], sortie: int | None, vehicle: int | None, where: str) -> int:
    """Index of the one (vehicle, sortie) in ``keys`` matching the request (None: any)."""
    hits = [i for i, (v, k) in enumerate(keys) if vehicle in (None, v) and sortie in (None, k)]
    if not hits:
        vehicles = sorted({v for v, _ in keys})
        if vehicle is not None and vehicle not in vehicles:
            raise InputFileError(f"{where}: --vehicle {vehicle}: the plan has vehicle(s) {', '.join(map(str, vehicles))}")
        n = max(k for v, k in keys if vehicle in (None, v))
        raise InputFileError(f"{where}: --sortie {sortie}: " + (f"vehicle {vehicle} flies" if vehicle else "the plan has")
                             + f" {n} sortie(s)")
    for flag, j in (("--vehicle", 0), ("--sortie", 1)):
        values = sorted({keys[i][j] for i in hits})
        if len(values) > 1:
            raise InputFileError(f"{where}: the plan has {len(hits)} missions to choose from; choose one with "
                                 f"{flag} ({', '.join(map(str, values))})")
    return hits[0]


@dataclass(frozen=True)
class _HomeOnly:
    home_lat_lon_alt: tuple[float, float, float]
