"""A real pipeline plan whose tour is split into sorties by the battery budget."""

from __future__ import annotations

import pytest

MISSION = """
seed = 2
[origin]
lat_deg = 60.17
lon_deg = 24.94
alt_m = 12.0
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
hover_s = 5.0
battery_s = 150.0
"""


@pytest.fixture(scope="session")
def box_plan_split(tmp_path_factory):
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    path = tmp_path_factory.mktemp("battery") / "box.toml"
    path.write_text(MISSION)
    return run(load_mission(path))
