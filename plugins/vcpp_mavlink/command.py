"""`vcpp upload`: send a plan's mission and geofence to a vehicle over MAVLink, then verify them."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import ClassVar

from vcpp.stages import StageBase
from vcpp_mavlink.link import VehicleLink
from vcpp_mavlink.source import load_source
from vcpp_mavlink.transfer import Timing
from vcpp_mavlink.uploader import check_autopilot, fence_items, send_and_verify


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
        parser.add_argument("--sortie", type=int, default=1, help="which sortie (battery) to upload")
        parser.add_argument("--timeout-s", type=float, default=1.5, help="per-message timeout")
        parser.add_argument("--retries", type=int, default=5, help="resends per message before giving up")
        parser.add_argument("--wait-s", type=float, default=10.0, help="how long to wait for the vehicle's heartbeat")
        parser.add_argument("--no-fence", action="store_true", help="do not upload the geofence")

    def run(self, args: argparse.Namespace) -> int:
        source = load_source(args.source, args.firmware, args.sortie)
        fence = None if args.no_fence or not source.fence_lat_lon else fence_items(source.fence_lat_lon)
        link = VehicleLink(args.connect, baud=args.baud, wait_s=args.wait_s)
        try:
            dialect_note = check_autopilot(link, source.firmware)
            report = send_and_verify(link, source.mission, source.firmware, fence,
                                     Timing(timeout_s=args.timeout_s, retries=args.retries))
        finally:
            link.close()
        fence_text = f" and {report.fence_items} fence vertices" if report.fence_items else ""
        print(f"uploaded {report.mission_items} {source.firmware} mission items{fence_text} from {source.label} "
              f"to system {report.target[0]} component {report.target[1]}; read-back matches")
        for note in ((dialect_note,) if dialect_note else ()) + report.notes:
            print(f"  note: {note}")
        return 0
