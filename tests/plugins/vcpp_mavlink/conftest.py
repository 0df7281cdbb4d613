"""Real MAVLink peers on 127.0.0.1: a MAVSDK autopilot with MissionRawServer, and a lossy relay."""

from __future__ import annotations

import heapq
import socket
import threading
import time

import numpy as np
import pytest


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Autopilot:
    """MAVSDK as an autopilot component; ``missions`` collects what its mission server accepted."""

    def __init__(self, port: int, scheme: str = "udpin"):
        from mavsdk import ComponentType, Configuration, Mavsdk
        from mavsdk.plugins.mission_raw_server import MissionRawServer

        self.port = port
        self.mavsdk = Mavsdk(Configuration.create_with_component_type(ComponentType.AUTOPILOT))
        result = self.mavsdk.add_any_connection(f"{scheme}://127.0.0.1:{port}")
        assert int(result) == 0, result
        self.server = MissionRawServer(self.mavsdk.server_component())
        self.missions = []
        self.server.subscribe_incoming_mission(lambda result, plan, _ud=None: self.missions.append((result, plan)))

    def close(self):
        self.server.destroy()
        self.mavsdk.destroy()


class LossyRelay:
    """UDP relay client <-> autopilot dropping ``drop`` of the datagrams and delaying ``delay`` of
    them by up to ``max_delay_s``; stops on close() or after ``lifetime_s`` by itself."""

    def __init__(self, target_port: int, rng: np.random.Generator, drop: float = 0.2, delay: float = 0.2,
                 max_delay_s: float = 0.2, lifetime_s: float = 60.0):
        self.port = free_udp_port()
        self.front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.front.bind(("127.0.0.1", self.port))
        self.back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.back.bind(("127.0.0.1", 0))
        self.target = ("127.0.0.1", target_port)
        self.client = None
        self.rng, self.drop, self.delay, self.max_delay_s = rng, drop, delay, max_delay_s
        self.stats = {"forwarded": 0, "dropped": 0, "delayed": 0}
        self._queue, self._count = [], 0
        self._stop = threading.Event()
        self._deadline = time.monotonic() + lifetime_s
        self._lock = threading.Lock()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _schedule(self, sock, data, addr):
        r = self.rng.random()
        with self._lock:
            if r < self.drop:
                self.stats["dropped"] += 1
                return
            due = time.monotonic()
            if self.rng.random() < self.delay:
                due += self.rng.uniform(0, self.max_delay_s)
                self.stats["delayed"] += 1
            self._count += 1
            heapq.heappush(self._queue, (due, self._count, sock, data, addr))

    def _run(self):
        import select

        while not self._stop.is_set() and time.monotonic() < self._deadline:
            with self._lock:
                wait = min(0.005, max(0.0, self._queue[0][0] - time.monotonic())) if self._queue else 0.005
            ready, _, _ = select.select([self.front, self.back], [], [], wait)
            for sock in ready:
                try:
                    data, addr = sock.recvfrom(65536)
                except OSError:
                    continue
                if sock is self.front:
                    self.client = addr
                    self._schedule(self.back, data, self.target)
                elif self.client is not None:
                    self._schedule(self.front, data, self.client)
            now = time.monotonic()
            with self._lock:
                while self._queue and self._queue[0][0] <= now:
                    _, _, sock, data, addr = heapq.heappop(self._queue)
                    sock.sendto(data, addr)
                    self.stats["forwarded"] += 1

    def close(self):
        self._stop.set()
        self.thread.join(timeout=2)
        self.front.close()
        self.back.close()


@pytest.fixture
def autopilot():
    ap = Autopilot(free_udp_port())
    yield ap
    ap.close()


@pytest.fixture
def tcp_autopilot():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    ap = Autopilot(port, scheme="tcpin")
    yield ap
    ap.close()


BOX_MISSION = """
seed = 3
[origin]
lat_deg = 47.3977
lon_deg = 8.5456
alt_m = 488.0
alt_ref = "amsl"
[target]
name = "box"
size_m = [10.0, 12.0, 8.0]
[camera]
width_px = 1200
height_px = 800
hfov_deg = 70.0
depth_min_m = 1.0
depth_max_m = 25.0
max_incidence_deg = 75.0
[requirement]
multiplicity = 1
[patches]
name = "uniform"
target_patches = 150
[sampler]
name = "offset"
distance_m = 7.0
[visibility]
name = "pinhole"
[solver]
name = "greedy"
[platform]
name = "multirotor"
clearance_m = 2.0
hover_s = 1.5
cruise_speed_m_s = 4.0
{platform_extra}
"""


def plan_box(tmp_dir, platform_extra: str = ""):
    """The pipeline's plan of a small box with a geodetic origin (real stages, no mocks)."""
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    path = tmp_dir / "box.toml"
    path.write_text(BOX_MISSION.format(platform_extra=platform_extra))
    return run(load_mission(path))


@pytest.fixture(scope="session")
def box_plan(tmp_path_factory):
    return plan_box(tmp_path_factory.mktemp("box"))


ARDUPILOT_PARAMS = {"FENCE_ENABLE": 0.0, "FENCE_TYPE": 7.0, "FENCE_ALT_MAX": 100.0, "FENCE_ACTION": 1.0,
                    "CAM1_TYPE": 0.0, "MNT1_TYPE": 0.0, "RTL_ALT": 1500.0, "WPNAV_SPEED": 1000.0}
"""ArduPilot Copter 4.7 SITL's defaults for the parameters the upload reads (measured)."""


class ScriptedVehicle:
    """A pymavlink peer acting like ArduPilot Copter where it differs from the protocol's letter
    (each measured on the 4.7 SITL): it refuses uploads with MAV_MISSION_NO_SPACE for ``busy_s``
    after the first message, asks for items with the float-era MISSION_REQUEST, stores commands
    without a position in frame 0, drops NAV_WAYPOINT's param2, truncates altitudes to whole
    centimetres, replaces item 0 with its own home; ``float_readback`` answers downloads with
    MISSION_ITEM (degrees as floats, older firmware). It serves ``params`` (ArduPilot defaults).
    ``nack_at`` refuses that item with ``nack``."""

    def __init__(self, nack_at: int | None = None, nack: int = 0, lifetime_s: float = 30.0, busy_s: float = 1.0,
                 float_readback: bool = True, autopilot: int | None = None):
        from pymavlink import mavutil
        from pymavlink.dialects.v20 import common as mav

        self.port = free_udp_port()
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{self.port}", source_system=1, source_component=1)
        self.nack_at, self.nack = nack_at, nack
        self.busy_s, self.float_readback = busy_s, float_readback
        self.autopilot = mav.MAV_AUTOPILOT_ARDUPILOTMEGA if autopilot is None else autopilot
        self.params = dict(ARDUPILOT_PARAMS)
        self.stored, self.incoming, self.expected = [], [], 0
        self.refusals, self.first_contact = 0, None
        self._stop = threading.Event()
        self._deadline = time.monotonic() + lifetime_s
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _store(self, msg):
        """The item as ArduPilot's mission storage gives it back."""
        from types import SimpleNamespace

        positional = msg.frame in (0, 3, 5, 6, 10, 11)
        z = int(float(np.float32(msg.z) * np.float32(100.0))) / 100.0 if positional else msg.z
        return SimpleNamespace(seq=msg.seq, frame=msg.frame if positional else 0, command=msg.command,
                               autocontinue=msg.autocontinue, param1=msg.param1,
                               param2=0.0 if msg.command == 16 else msg.param2, param3=msg.param3,
                               param4=msg.param4, x=msg.x, y=msg.y, z=z, mission_type=getattr(msg, 'mission_type', 0),
                               positional=positional)

    def _run(self):
        from pymavlink.dialects.v20 import common as mav

        m, last_hb = self.conn.mav, 0.0
        while not self._stop.is_set() and time.monotonic() < self._deadline:
            if time.monotonic() - last_hb > 0.5:
                m.heartbeat_send(mav.MAV_TYPE_QUADROTOR, self.autopilot, 0, 0, 0)
                last_hb = time.monotonic()
            msg = self.conn.recv_match(blocking=True, timeout=0.05)
            if msg is None:
                continue
            if self.first_contact is None:
                self.first_contact = time.monotonic()
            t = msg.get_type()
            if t == "MISSION_COUNT":
                if time.monotonic() - self.first_contact < self.busy_s:
                    self.refusals += 1
                    m.mission_ack_send(255, 190, mav.MAV_MISSION_NO_SPACE, getattr(msg, 'mission_type', 0))
                    continue
                self.expected, self.incoming = msg.count, []
                m.mission_request_send(255, 190, 0, getattr(msg, 'mission_type', 0))
            elif t == "MISSION_ITEM_INT" and msg.seq == len(self.incoming):
                if msg.seq == self.nack_at:
                    m.mission_ack_send(255, 190, self.nack, getattr(msg, 'mission_type', 0))
                    continue
                self.incoming.append(self._store(msg))
                if len(self.incoming) < self.expected:
                    m.mission_request_send(255, 190, len(self.incoming), getattr(msg, 'mission_type', 0))
                else:
                    self.stored = list(self.incoming)
                    m.mission_ack_send(255, 190, mav.MAV_MISSION_ACCEPTED, getattr(msg, 'mission_type', 0))
            elif t == "MISSION_REQUEST_LIST":
                m.mission_count_send(255, 190, len(self.stored), getattr(msg, 'mission_type', 0))
            elif t in ("MISSION_REQUEST_INT", "MISSION_REQUEST") and msg.seq < len(self.stored):
                self._send_item(m, self.stored[msg.seq])
            elif t == "PARAM_REQUEST_READ":
                name = msg.param_id.rstrip("\x00") if isinstance(msg.param_id, str) else msg.param_id.decode().rstrip("\x00")
                if name in self.params:
                    m.param_value_send(name.encode(), self.params[name], mav.MAV_PARAM_TYPE_REAL32, len(self.params), 0)
            elif t == "PARAM_SET":
                name = msg.param_id.rstrip("\x00") if isinstance(msg.param_id, str) else msg.param_id.decode().rstrip("\x00")
                if name in self.params:
                    self.params[name] = float(msg.param_value)
                    m.param_value_send(name.encode(), self.params[name], mav.MAV_PARAM_TYPE_REAL32, len(self.params), 0)

    def _send_item(self, m, s):
        z = 431.27 if s.seq == 0 else s.z  # the vehicle's own home altitude
        if not self.float_readback:
            m.mission_item_int_send(255, 190, s.seq, s.frame, s.command, 0, s.autocontinue, s.param1, s.param2,
                                    s.param3, s.param4, s.x, s.y, z, s.mission_type)
            return
        x, y = (s.x / 1e7, s.y / 1e7) if s.positional else (float(s.x), float(s.y))
        m.mission_item_send(255, 190, s.seq, s.frame, s.command, 0, s.autocontinue, s.param1, s.param2,
                            s.param3, s.param4, x, y, z, s.mission_type)

    def close(self):
        self._stop.set()
        self.thread.join(timeout=2)
        self.conn.close()


@pytest.fixture(scope="session")
def peers():
    """The helpers above, for test modules (conftest is not importable under importlib mode)."""
    from types import SimpleNamespace

    return SimpleNamespace(LossyRelay=LossyRelay, ScriptedVehicle=ScriptedVehicle, plan_box=plan_box, BOX_MISSION=BOX_MISSION,
                           free_udp_port=free_udp_port)
