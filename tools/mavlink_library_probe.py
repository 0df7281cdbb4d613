"""What pymavlink's mavwp and MAVSDK's MissionRaw offer where vcpp_mavlink writes WPL files and
runs the mission protocol by hand (#12 item 5).

Usage: nice python tools/mavlink_library_probe.py > tools/results/mavlink_library_probe.txt
"""

from __future__ import annotations

import inspect
import tempfile
from pathlib import Path

from pymavlink import mavwp
from pymavlink.dialects.v20 import common as mav

from vcpp_mavlink.items import MissionItem, e7
from vcpp_mavlink.wpl import read_wpl, wpl_text

LAT, LON = 60.16952612, 24.93545411  # Helsinki, 1e-8 degree digits (MISSION_ITEM_INT carries 1e-7)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        loader = mavwp.MAVWPLoader()
        loader.add(mav.MAVLink_mission_item_message(0, 0, 0, 3, 16, 0, 1, 0, 0, 0, 0, LAT, LON, 30.0))
        theirs = Path(tmp) / "mavwp.waypoints"
        loader.save(str(theirs))
        line = theirs.read_text().splitlines()[1]
        back = mavwp.MAVWPLoader()
        back.load(str(theirs))
        print("mavwp.save line:", line.replace("\t", " "))
        print(f"mavwp round trip latitude error: {abs(back.wp(0).x - LAT):.2e} deg "
              f"({abs(back.wp(0).x - LAT) * 111_320 * 1000:.1f} mm)")
        ours = Path(tmp) / "vcpp.waypoints"
        ours.write_text(wpl_text([MissionItem(command=16, frame=3, x=e7(LAT), y=e7(LON), z=30.0)]))
        print("vcpp wpl line:", ours.read_text().splitlines()[1].replace("\t", " "))
        print(f"vcpp round trip latitude error: {abs(read_wpl(ours)[0].x / 1e7 - LAT):.2e} deg")
        print("mavwp.save writes to the named path directly:", "open(filename, mode='w')" in inspect.getsource(mavwp.MAVWPLoader.save))
    try:
        from mavsdk.plugins.mission_raw import MissionRaw
    except ImportError as exc:  # the [uav] extra
        print("MAVSDK not installed:", exc)
        return
    print("MissionRaw.upload_mission", inspect.signature(MissionRaw.upload_mission),
          "->", (MissionRaw.upload_mission.__doc__ or "").strip().splitlines()[0])


if __name__ == "__main__":
    main()
