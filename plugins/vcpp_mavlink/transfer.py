"""The MAVLink mission protocol (upload and download, any mission_type) with timeouts and retries.

Kept by hand beside MAVSDK's MissionRaw (the ``[uav]`` extra; the tests check both agree on
our files against MAVSDK's own MissionRawServer) because ``vcpp upload`` does the whole
conversation over one pymavlink link: the heartbeat's autopilot check, the fence parameters,
fence and mission transfers and their read-back, which MAVSDK could only do over a second
connection of its own (a serial port opens once); and because ``upload_mission(items)``
returns nothing but a result, where this reports resends, restarts and busy refusals
(``tools/mavlink_library_probe.py``; an API check, not a timed comparison).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mav

from vcpp_mavlink.items import MISSION, POSITION_FRAMES, MissionItem, carries_position, e7
from vcpp_mavlink.link import LinkError, VehicleLink

KIND = {mav.MAV_MISSION_TYPE_MISSION: "mission", mav.MAV_MISSION_TYPE_FENCE: "fence",
        mav.MAV_MISSION_TYPE_RALLY: "rally"}
REQUESTS = ("MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK")
BUSY = (mav.MAV_MISSION_NO_SPACE, mav.MAV_MISSION_DENIED)  # ArduPilot right after boot, or mid-transfer


@dataclass(frozen=True, kw_only=True)
class Timing:
    """Per-message timeout and how often a message is resent before giving up (the protocol's
    defaults: 1.5 s for items, 5 retries); ``busy_s``: how long a vehicle that refuses the
    transfer before any item (NO_SPACE while it boots, DENIED while busy) is asked again, with
    the pause doubling from ``backoff_s``."""

    timeout_s: float = 1.5
    retries: int = 5
    busy_s: float = 15.0
    backoff_s: float = 0.25


def result_name(code: int) -> str:
    entry = mav.enums["MAV_MISSION_RESULT"].get(code)
    return entry.name if entry else f"code {code}"


def upload(link: VehicleLink, items: list[MissionItem], mission_type: int = MISSION,
           timing: Timing = Timing(), restarts: int = 3) -> dict:
    """Send ``items``; returns {'acked': bool, 'resends': int, 'restarts': int}. Raises LinkError
    naming the item and the reason (NACK code, timeout, protocol error). A transfer that stalls
    (the vehicle stopped requesting) is started again with a new MISSION_COUNT, up to ``restarts``
    times; a NACK is final. ``acked`` is False only when every item was requested and the final
    ACK never arrived (the caller then relies on the read-back). A refusal before any item
    (``BUSY``) is retried with backoff for ``timing.busy_s``; 'busy' counts those refusals."""
    deadline, pause, busy, attempt = time.monotonic() + timing.busy_s, timing.backoff_s, 0, 0
    while True:
        try:
            result = _upload_once(link, items, mission_type, timing)
            return {**result, "restarts": attempt, "busy": busy}
        except _Stalled as exc:
            attempt += 1
            if attempt > restarts:
                raise LinkError(str(exc)) from None
        except _Busy as exc:
            busy += 1
            if time.monotonic() + pause > deadline:
                raise LinkError(f"{exc} (asked {busy} times over {timing.busy_s:g} s)") from None
            link.receive((), pause)  # wait, keeping our heartbeat going
            pause = min(2 * pause, 2.0)


class _Stalled(Exception):
    """The vehicle stopped answering mid-transfer (retryable, unlike a NACK)."""


class _Busy(Exception):
    """The vehicle refused the transfer before any item with a transient reason (retryable)."""


def _upload_once(link: VehicleLink, items: list[MissionItem], mission_type: int, timing: Timing) -> dict:
    kind, count = KIND.get(mission_type, str(mission_type)), len(items)
    send_count = lambda: link.mav.mission_count_send(link.target_system, link.target_component, count, mission_type)
    send_count()
    last, resends, misses, highest = None, 0, 0, -1
    while True:
        msg = link.receive(REQUESTS, timing.timeout_s)
        if msg is not None and getattr(msg, "mission_type", mission_type) != mission_type:
            continue
        if msg is None:
            misses += 1
            if misses > timing.retries:
                if highest == count - 1:
                    return {"acked": False, "resends": resends}
                what = "item 0 request" if highest < 0 else f"request for item {highest + 1}"
                raise _Stalled(f"{kind} upload: timeout waiting for the {what} of {count} "
                                f"({timing.retries} retries of {timing.timeout_s:g} s)")
            resends += 1
            send_count() if last is None else _send_item(link, items[last], last, mission_type)
            continue
        misses = 0
        if msg.get_type() == "MISSION_ACK":
            if msg.type in BUSY and last is None:
                raise _Busy(f"{kind} upload refused before any item: {result_name(msg.type)}")
            if msg.type != mav.MAV_MISSION_ACCEPTED:
                at = "before any item" if last is None else f"at item {last} ({items[last].name})"
                raise LinkError(f"{kind} upload refused {at}: {result_name(msg.type)}")
            if highest != count - 1:
                raise LinkError(f"{kind} upload: vehicle acknowledged after {highest + 1} of {count} items")
            return {"acked": True, "resends": resends}
        seq = int(msg.seq)
        if seq >= count:
            raise LinkError(f"{kind} upload: vehicle requested item {seq} but only {count} were announced")
        last, highest = seq, max(highest, seq)
        _send_item(link, items[seq], seq, mission_type)


def download(link: VehicleLink, mission_type: int = MISSION, timing: Timing = Timing(),
             restarts: int = 3) -> list[MissionItem]:
    """Read the vehicle's stored items (MISSION_REQUEST_LIST, then each MISSION_REQUEST_INT).
    A vehicle that gave up on a slow transfer stops answering, so a stalled download is started
    again with a new list request (up to ``restarts`` times; some vehicles only serve a transfer
    in order, so it restarts from item 0)."""
    kind = KIND.get(mission_type, str(mission_type))
    out: list[MissionItem] = []
    for attempt in range(restarts + 1):
        ask = lambda: link.mav.mission_request_list_send(link.target_system, link.target_component, mission_type)
        count = int(_ask(link, ask, ("MISSION_COUNT",), mission_type, timing, f"{kind} download: no MISSION_COUNT").count)
        out = []
        try:
            for seq in range(count):
                ask = lambda s=seq: link.mav.mission_request_int_send(link.target_system, link.target_component, s, mission_type)
                item = _ask(link, ask, ("MISSION_ITEM_INT", "MISSION_ITEM"), mission_type, timing,
                            f"{kind} download: item {seq} never arrived", seq=seq)
                out.append(_from_message(item))
        except LinkError:
            if attempt == restarts:
                raise
            continue
        link.mav.mission_ack_send(link.target_system, link.target_component, mav.MAV_MISSION_ACCEPTED, mission_type)
        return out
    raise AssertionError("unreachable")


def _ask(link, send, types, mission_type, timing: Timing, failure: str, seq: int | None = None):
    for _ in range(timing.retries + 1):
        send()
        while True:
            msg = link.receive(types + ("MISSION_ACK",), timing.timeout_s)
            if msg is None:
                break
            if getattr(msg, "mission_type", mission_type) != mission_type:
                continue
            if msg.get_type() == "MISSION_ACK":
                if msg.type != mav.MAV_MISSION_ACCEPTED:
                    raise LinkError(f"{failure}: vehicle answered {result_name(msg.type)}")
                continue
            if seq is None or int(msg.seq) == seq:
                return msg
    raise LinkError(f"{failure} ({timing.retries} retries of {timing.timeout_s:g} s)")


def _send_item(link: VehicleLink, item: MissionItem, seq: int, mission_type: int) -> None:
    link.mav.mission_item_int_send(
        link.target_system, link.target_component, seq, item.frame, item.command, 0, item.autocontinue,
        item.param1, item.param2, item.param3, item.param4, item.x, item.y, item.z, mission_type)


def _from_message(msg) -> MissionItem:
    x, y = msg.x, msg.y
    if msg.get_type() == "MISSION_ITEM":  # the float form: degrees in x/y for position frames
        positional = msg.frame in POSITION_FRAMES and carries_position(msg.command)
        x, y = (e7(x), e7(y)) if positional else (int(round(x)), int(round(y)))
    return MissionItem(command=msg.command, frame=msg.frame, param1=msg.param1, param2=msg.param2,
                       param3=msg.param3, param4=msg.param4, x=int(x), y=int(y), z=float(msg.z),
                       autocontinue=msg.autocontinue, mission_type=getattr(msg, "mission_type", MISSION),
                       via_float=msg.get_type() == "MISSION_ITEM")
