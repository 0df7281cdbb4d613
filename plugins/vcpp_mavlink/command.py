"""`vcpp upload`: send a plan's mission and geofence to a vehicle over MAVLink, then verify them."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import ClassVar

from vcpp.stages import CommandProblem, StageBase, StageContext
from vcpp_mavlink.link import VehicleLink
from vcpp_mavlink.source import load_source
from vcpp_mavlink.transfer import Timing
from vcpp_mavlink.uploader import check_autopilot, fence_items, send_and_verify
from vcpp_mavlink.vehicle_setup import fence_ceiling_m, prepare_vehicle


class UploadCommand(StageBase):
    name: ClassVar[str] = "upload"
    help: ClassVar[str] = "upload a plan's mission (and geofence) over MAVLink and verify the read-back"

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("source", type=Path, help="a .plan file, a plan folder, or a mission .toml")
        parser.add_argument("--connect", required=True,
                            help="pymavlink connection: tcp:127.0.0.1:5760, udpin:0.0.0.0:14550, udpout:HOST:PORT, /dev/ttyUSB0")
        parser.add_argument("--baud", type=int, default=57600, help="serial baud rate")
        parser.add_argument("--firmware", choices=("ardupilot", "px4"), default=None,
                            help="which plan file of a folder (a mission .toml: the dialect; default ardupilot)")
        parser.add_argument("--vehicle", type=int, default=None,
                            help="which vehicle's mission of a fleet plan (from 1); needed when the plan has several")
        parser.add_argument("--sortie", type=int, default=None,
                            help="which sortie (battery) of that vehicle (from 1); needed when it flies several")
        parser.add_argument("--timeout-s", type=float, default=1.5, help="per-message timeout")
        parser.add_argument("--retries", type=int, default=5, help="resends per message before giving up")
        parser.add_argument("--wait-s", type=float, default=10.0, help="how long to wait for the vehicle's heartbeat")
        parser.add_argument("--no-fence", action="store_true", help="do not upload the geofence")
        parser.add_argument("--set-fence-params", action="store_true",
                            help="ArduPilot: enable the uploaded fence (FENCE_ENABLE=1, FENCE_TYPE with polygon and "
                                 "ceiling, FENCE_ALT_MAX = the plan's max_altitude_m); without it a warning lists them")

    def run(self, problem: CommandProblem, ctx: StageContext) -> int:
        args = problem.args
        source = load_source(args.source, args.firmware, args.sortie, args.vehicle, problem.plugins)
        fence = None if args.no_fence or not source.fence_lat_lon else fence_items(source.fence_lat_lon)
        link = VehicleLink(args.connect, baud=args.baud, wait_s=args.wait_s)
        try:
            dialect_note = check_autopilot(link, source.firmware)
            report = send_and_verify(link, source.mission, source.firmware, fence,
                                     Timing(timeout_s=args.timeout_s, retries=args.retries))
            setup = []
            if source.firmware == "ardupilot":
                ceiling = fence_ceiling_m(source.mission, source.max_altitude_m)
                setup = prepare_vehicle(link, source.mission, bool(fence), ceiling, args.set_fence_params)
        finally:
            link.close()
        fence_text = f" and {report.fence_items} fence vertices" if report.fence_items else ""
        print(f"uploaded {report.mission_items} {source.firmware} mission items{fence_text} from {source.label} "
              f"to system {report.target[0]} component {report.target[1]}; read-back matches")
        for note in ((dialect_note,) if dialect_note else ()) + report.notes:
            print(f"  note: {note}")
        for line in setup:
            print(line, file=sys.stderr if line.startswith("WARNING") else sys.stdout)
        return 0
