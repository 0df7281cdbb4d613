"""ArduPilot SITL on loopback: start the shared binary, fly the uploaded mission in AUTO, record it."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pymavlink.dialects.v20 import common as mav

from vcpp_mavlink.link import LinkError, VehicleLink
from vcpp_mavlink.params import set_params

COPTER_AUTO_MODE, COPTER_GUIDED_MODE = 3, 4
AUTO_OPTIONS_ARM_AND_TAKEOFF = 3  # bit 0: allow arming in AUTO, bit 1: take off without throttle
STREAMS_HZ = {mav.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 10.0, mav.MAVLINK_MSG_ID_MISSION_CURRENT: 20.0,
              mav.MAVLINK_MSG_ID_SYSTEM_TIME: 10.0}


def sitl_dir(checkout: Path) -> Path:
    """Where CI and the benchmarks find the binary: $VCPP_SITL_DIR, else ../shared/sitl beside the
    checkout (or beside the folder of worktrees holding it)."""
    if os.environ.get("VCPP_SITL_DIR"):
        return Path(os.environ["VCPP_SITL_DIR"])
    here = Path(checkout).resolve()
    for base in (here.parent, here.parent.parent):
        if (base / "shared" / "sitl" / "arducopter").is_file():
            return base / "shared" / "sitl"
    return here.parent / "shared" / "sitl"


@dataclass
class Sitl:
    """One arducopter process (``start.sh``), its working files in ``run_dir``."""

    pid: int
    port: int
    run_dir: Path

    @property
    def url(self) -> str:
        return f"tcp:127.0.0.1:{self.port}"

    def stop(self) -> None:
        try:
            os.kill(self.pid, signal.SIGTERM)
        except ProcessLookupError:
            return
        for _ in range(50):
            try:
                os.kill(self.pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.1)
        os.kill(self.pid, signal.SIGKILL)


def free_instance(first: int = 0, count: int = 30) -> int:
    """An instance number whose TCP ports (5760 + 10 i .. 5763 + 10 i) nothing listens on."""
    for i in range(first, first + count):
        try:
            for port in range(5760 + 10 * i, 5764 + 10 * i):
                with socket.socket() as s:
                    s.bind(("127.0.0.1", port))
            return i
        except OSError:
            continue
    raise LinkError(f"no free SITL instance among {first}..{first + count - 1}")


def start_sitl(directory: Path, home: tuple[float, float, float, float], run_dir: Path,
               speedup: float = 10.0, instance: int | None = None) -> Sitl:
    """``home`` = (lat, lon, alt AMSL m, heading deg). The vehicle boots on the first connection.
    ``instance`` None: the first one with free ports (tests and benchmarks may run at once)."""
    instance = free_instance() if instance is None else instance
    loc = ",".join(f"{v:.8f}" for v in home)
    out = subprocess.run([str(Path(directory) / "start.sh"), loc, f"{speedup:g}", str(instance)],
                         env={**os.environ, "SITL_RUN_DIR": str(run_dir)}, capture_output=True,
                         text=True, check=True, timeout=30)
    return Sitl(pid=int(out.stdout.split()[-1]), port=5760 + 10 * instance, run_dir=Path(run_dir))


@dataclass
class FlightLog:
    """What the vehicle reported during one AUTO flight; times in the vehicle's (simulated) seconds."""

    time_s: list[float] = field(default_factory=list)
    lat_deg: list[float] = field(default_factory=list)
    lon_deg: list[float] = field(default_factory=list)
    rel_alt_m: list[float] = field(default_factory=list)
    current: list[int] = field(default_factory=list)   # MISSION_CURRENT seq, in order of change
    reached: list[int] = field(default_factory=list)   # MISSION_ITEM_REACHED seqs
    armed_s: float | None = None
    disarmed_s: float | None = None
    texts: list[str] = field(default_factory=list)

    @property
    def flown_s(self) -> float:
        return float("nan") if self.armed_s is None or self.disarmed_s is None else self.disarmed_s - self.armed_s

    def executed(self) -> set[int]:
        return set(self.current) | set(self.reached)

    def track(self) -> np.ndarray:
        return np.column_stack([self.lat_deg, self.lon_deg, self.rel_alt_m])


def prepare_auto(link: VehicleLink) -> None:
    """Let the vehicle arm and take off in AUTO (a test set-up, like a pilot's switch)."""
    set_params(link, {"AUTO_OPTIONS": AUTO_OPTIONS_ARM_AND_TAKEOFF})
    for msg_id, hz in STREAMS_HZ.items():
        link.mav.command_long_send(link.target_system, link.target_component, mav.MAV_CMD_SET_MESSAGE_INTERVAL,
                                   0, msg_id, 1e6 / hz, 0, 0, 0, 0, 0)


def fly_auto(link: VehicleLink, arm_within_s: float = 120.0, flight_timeout_s: float = 300.0) -> FlightLog:
    """Switch to AUTO, arm (retrying while the EKF settles), record until disarmed. Wall-clock
    limits: ``arm_within_s`` to get armed, ``flight_timeout_s`` for the flight."""
    log, now_s = FlightLog(), 0.0
    prepare_auto(link)
    conn = link.conn
    deadline = time.monotonic() + arm_within_s
    _set_mode(link, COPTER_GUIDED_MODE, deadline)  # entering AUTO from another mode starts the mission afresh
    clock = link.receive(("SYSTEM_TIME", "GLOBAL_POSITION_INT"), 10.0)
    if clock is None:
        raise LinkError("the vehicle sends no SYSTEM_TIME / GLOBAL_POSITION_INT")
    now_s = clock.time_boot_ms / 1000.0
    last_try = 0.0
    while log.armed_s is None:
        if time.monotonic() > deadline:
            raise LinkError(f"the vehicle did not arm within {arm_within_s:g} s: {log.texts[-3:]}")
        if time.monotonic() - last_try > 1.0:
            conn.mav.set_mode_send(link.target_system, mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, COPTER_AUTO_MODE)
            conn.mav.command_long_send(link.target_system, link.target_component,
                                       mav.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
            last_try = time.monotonic()
        now_s = _record(link, log, now_s)
    deadline = time.monotonic() + flight_timeout_s
    while log.disarmed_s is None:
        if time.monotonic() > deadline:
            raise LinkError(f"the flight did not end within {flight_timeout_s:g} s (wall): {log.texts[-3:]}")
        now_s = _record(link, log, now_s)
    return log


def _set_mode(link: VehicleLink, mode: int, deadline: float) -> None:
    while time.monotonic() < deadline:
        link.mav.set_mode_send(link.target_system, mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, mode)
        msg = link.receive(("HEARTBEAT",), 1.0)
        if msg is not None and msg.get_srcComponent() == link.target_component and msg.custom_mode == mode:
            return
    raise LinkError(f"the vehicle did not enter mode {mode}")


def _record(link: VehicleLink, log: FlightLog, now_s: float) -> float:
    link.heartbeat()
    msg = link.conn.recv_match(blocking=True, timeout=0.2)
    if msg is None or msg.get_srcSystem() != link.target_system:
        return now_s
    kind = msg.get_type()
    if hasattr(msg, "time_boot_ms"):
        now_s = max(now_s, msg.time_boot_ms / 1000.0)
    if kind == "GLOBAL_POSITION_INT" and log.armed_s is not None:
        log.time_s.append(msg.time_boot_ms / 1000.0)
        log.lat_deg.append(msg.lat / 1e7)
        log.lon_deg.append(msg.lon / 1e7)
        log.rel_alt_m.append(msg.relative_alt / 1000.0)
    elif kind == "MISSION_CURRENT" and log.armed_s is not None and (not log.current or log.current[-1] != msg.seq):
        log.current.append(int(msg.seq))
    elif kind == "MISSION_ITEM_REACHED":
        log.reached.append(int(msg.seq))
    elif kind == "STATUSTEXT":
        log.texts.append(msg.text)
    elif kind == "HEARTBEAT" and msg.get_srcComponent() == link.target_component:
        armed = bool(msg.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED)
        if armed and log.armed_s is None:
            log.armed_s = now_s
        elif not armed and log.armed_s is not None and log.disarmed_s is None:
            log.disarmed_s = now_s
    return now_s

