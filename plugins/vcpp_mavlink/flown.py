"""Planned vs flown: upload each sortie of a plan folder to ArduPilot SITL, fly it, measure it."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import numpy as np

from vcpp.geo import LocalFrame
from vcpp.planfile import read_plan_dir
from vcpp_mavlink import items as it
from vcpp_mavlink.clearance import path_clearance
from vcpp_mavlink.link import LinkError, VehicleLink
from vcpp_mavlink.qgc_plan import read_plan
from vcpp_mavlink.sitl import FlightLog, Sitl, fly_auto, start_sitl
from vcpp_mavlink.source import pick_plan_file

NAV = (it.NAV_WAYPOINT, it.NAV_TAKEOFF, it.NAV_LAND, it.NAV_RTL)


def sortie_files(folder: Path) -> list[Path]:
    """The ArduPilot .plan of every sortie, in order."""
    out, k = [], 1
    while True:
        try:
            out.append(pick_plan_file(folder, "ardupilot", k))
        except Exception:
            return out
        k += 1


def fly_plan_folder(folder: Path, sitl_directory: Path, run_dir: Path, speedup: float = 10.0) -> list[dict]:
    """One record per sortie (see ``flight_record``); one SITL at the plan's home for all sorties.
    Each sortie is uploaded with ``vcpp upload --set-fence-params`` (a plan's geofence is flown
    enabled, its ceiling at the plan's max_altitude_m)."""
    from vcpp.cli import main as vcpp_main

    folder = Path(folder)
    files = sortie_files(folder)
    if not files:
        raise LinkError(f"{folder}: no ArduPilot .plan files")
    summary = _summary(folder)
    record = read_plan_dir(folder)
    home = json.loads(files[0].read_text())["mission"]["plannedHomePosition"]
    sitl = _booted_sitl(sitl_directory, (home[0], home[1], home[2], 0.0), Path(run_dir), speedup)
    rows = []
    try:
        for k, path in enumerate(files, start=1):
            out = io.StringIO()
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
                code = vcpp_main(["upload", str(path), "--connect", sitl.url, "--wait-s", "60", "--set-fence-params"])
            if code != 0:
                raise LinkError(f"{path.name}: vcpp upload exited {code}: {out.getvalue().strip()}")
            log = _fly(sitl)
            rows.append(flight_record(path, log, record, summary["sorties"][k - 1], summary["clearance_m"],
                                      upload_output=out.getvalue().strip()))
    finally:
        sitl.stop()
    return rows


def _booted_sitl(directory: Path, home: tuple, run_dir: Path, speedup: float, attempts: int = 2) -> Sitl:
    """A SITL that answered with a heartbeat. On a starved machine a booting SITL can exit before
    its first heartbeat (seen once under a load of ~25 on 2 cores); it is then started once more."""
    for attempt in range(attempts):
        sitl = start_sitl(directory, home, run_dir / f"try{attempt}", speedup)
        try:
            VehicleLink(sitl.url, wait_s=60.0).close()
            return sitl
        except LinkError:
            sitl.stop()
            if attempt == attempts - 1:
                raise
    raise AssertionError("unreachable")


def _fly(sitl: Sitl) -> FlightLog:
    link = VehicleLink(sitl.url, wait_s=60.0)
    try:
        return fly_auto(link)
    finally:
        link.close()


def flight_record(plan_path: Path, log: FlightLog, record, planned: dict, clearance_m: float,
                  upload_output: str = "") -> dict:
    """Planned and flown figures of one sortie: time, executed navigation items, clearance of the
    flown track (GLOBAL_POSITION_INT, exact segment distances to the scene)."""
    items, doc = read_plan(plan_path)
    nav = [seq for seq, item in enumerate(items, start=1) if item.command in NAV]  # seq 0 is home
    home = doc["mission"]["plannedHomePosition"]
    frame = LocalFrame(record.scene.origin)
    track = log.track()
    local = frame.to_local(track[:, 0], track[:, 1], track[:, 2] + home[2]) if len(track) else np.zeros((0, 3))
    res = path_clearance(record.scene.solids, local, clearance_m)
    return {
        "mission": record.raw.get("mission_file"), "plan": str(plan_path.name), "folder": str(plan_path.parent),
        "sortie": planned["sortie"],
        "planned_s": planned["time_s"], "flown_s": round(log.flown_s, 2),
        "planned_min_clearance_m": planned["min_clearance_m"],
        "planned_allowance_min_clearance_m": planned.get("min_clearance_with_allowance_m"),
        "flown_min_clearance_m": round(res.min_m, 4), "clearance_m": clearance_m,
        "battery_s": planned.get("battery_s"),
        "nav_items": nav, "executed": sorted(log.executed()), "missed": sorted(set(nav) - log.executed()),
        "landed_disarmed": bool(log.disarmed_s is not None and len(track) and track[-1, 2] < 0.5),
        "final_rel_alt_m": float(track[-1, 2]) if len(track) else None,
        "samples": len(track), "texts": log.texts[-20:], "upload": upload_output,
        "position_error_m": (record.raw.get("stages") or {}).get("platform", {}).get("position_error_m"),
        "planned_path_m": planned.get("path_m"), "planned_corner_cut_m": planned.get("corner_cut_m"),
        "track_time_s": [round(t - (log.armed_s or 0.0), 2) for t in log.time_s],
        "track": [[round(float(v), 3) for v in p] for p in local],
    }


def _summary(folder: Path) -> dict:
    found = sorted(Path(folder).glob("*_summary.json"))
    if not found:
        raise LinkError(f"{folder}: no mission summary (add a mission-summary output)")
    return json.loads(found[0].read_text())
