"""A pymavlink connection to one vehicle: heartbeats both ways, filtered receive with a deadline."""

from __future__ import annotations

import contextlib
import io
import time

from pymavlink import mavutil
from pymavlink.dialects.v20 import common as mav

from vcpp.errors import VcppError

GCS_SYSTEM, GCS_COMPONENT = 255, mav.MAV_COMP_ID_MISSIONPLANNER
HEARTBEAT_PERIOD_S = 1.0


class LinkError(VcppError):
    """The vehicle could not be reached, refused, or answered wrongly (exit code 1)."""

    exit_code = 1


class VehicleLink:
    """``url`` is any pymavlink connection string (tcp:host:port, udpin:..., udpout:..., /dev/tty...,
    serial ports through pyserial). pymavlink's own console lines while connecting ('... sleeping'
    between TCP retries) are kept off the console; a failure is one LinkError line."""

    def __init__(self, url: str, *, baud: int = 57600, wait_s: float = 10.0):
        self.url = url
        chatter = io.StringIO()
        try:
            with contextlib.redirect_stdout(chatter):
                self.conn = mavutil.mavlink_connection(url, baud=baud, source_system=GCS_SYSTEM,
                                                       source_component=GCS_COMPONENT, autoreconnect=False)
        except Exception as exc:  # pymavlink raises OSError, SerialException, ValueError...
            raise LinkError(f"cannot open {url}: {exc}") from None
        self._last_heartbeat = 0.0
        self.autopilot = mav.MAV_AUTOPILOT_INVALID  # MAV_AUTOPILOT of the vehicle's heartbeat
        self.target_system, self.target_component = self._wait_autopilot(wait_s)

    @property
    def mav(self):
        return self.conn.mav

    def close(self) -> None:
        self.conn.close()

    def heartbeat(self, force: bool = False) -> None:
        now = time.monotonic()
        if force or now - self._last_heartbeat >= HEARTBEAT_PERIOD_S:
            self.conn.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            self._last_heartbeat = now

    def receive(self, types: tuple[str, ...], timeout_s: float):
        """The next message of ``types`` from the vehicle addressed to us (or to all), or None."""
        deadline = time.monotonic() + timeout_s
        while True:
            self.heartbeat()
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            msg = self.conn.recv_match(type=list(types), blocking=True, timeout=min(left, 0.1))
            if msg is None or msg.get_srcSystem() != self.target_system:
                continue
            if getattr(msg, "target_system", 0) not in (0, GCS_SYSTEM):
                continue
            if getattr(msg, "target_component", 0) not in (0, GCS_COMPONENT):
                continue
            return msg

    def _wait_autopilot(self, wait_s: float) -> tuple[int, int]:
        deadline = time.monotonic() + wait_s
        while time.monotonic() < deadline:
            self.heartbeat(force=True)
            msg = self.conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
            if msg is not None and msg.type != mav.MAV_TYPE_GCS and msg.autopilot != mav.MAV_AUTOPILOT_INVALID:
                self.autopilot = int(msg.autopilot)
                return msg.get_srcSystem(), msg.get_srcComponent()
        self.close()
        raise LinkError(f"no autopilot heartbeat on {self.url} within {wait_s:g} s")
