"""Mission files: what is read, and bad files named precisely."""

from pathlib import Path

import pytest

from vcpp.errors import InputFileError, MissionError
from vcpp.model.mission import load_mission

GOOD = """
seed = 4
[target]
name = "box"
size_m = [10, 10, 10]
[camera]
width_px = 640
height_px = 480
hfov_deg = 70
depth_min_m = 1
depth_max_m = 20
[requirement]
multiplicity = 2
ratio = 0.9
[sampler]
name = "offset"
distance_m = 5
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "m.toml"
    p.write_text(text)
    return p


def test_good_mission(tmp_path):
    m = load_mission(write(tmp_path, GOOD))
    assert m.seed == 4 and m.requirement.multiplicity == 2 and m.requirement.ratio == 0.9
    assert m.stages["sampler"].name == "offset" and m.stages["sampler"].options == {"distance_m": 5}
    assert m.stages["solver"].name == "greedy"  # default
    assert [o.name for o in m.outputs] == ["plan-json", "viewpoints-csv", "coverage-ply"]
    assert m.raw["target"]["size_m"] == [10, 10, 10]


@pytest.mark.parametrize("edit, fragment", [
    (("ratio = 0.9", "ratio = 1.5"), "requirement.ratio: must be in (0, 1], got 1.5"),
    (("ratio = 0.9", "ratio = 0"), "requirement.ratio: must be in (0, 1], got 0"),
    (("depth_min_m = 1", "depth_min_m = 30"), "camera.depth_min_m: must be below depth_max_m"),
    (("hfov_deg = 70", "fx_px = -1\nfy_px = 1\ncx_px = 1\ncy_px = 1"), "camera.fx_px: must be > 0 px, got -1.0"),
    (("hfov_deg = 70", "hfov = 70"), "camera: unknown key 'hfov' (did you mean 'hfov_deg'?)"),
    (("hfov_deg = 70", "hfov_deg = 180"), "camera.hfov_deg: must be in (0, 180) deg, got 180.0"),
    (("ratio = 0.9", "ratio = 0.9\ngama = 2"), "requirement: unknown key 'gama' (allowed: multiplicity, ratio)"),
    (("seed = 4", "seed = 4\nsede = 3"), "sede: unknown top-level key"),
    (("multiplicity = 2", "multiplicity = 'two'"), "requirement.multiplicity: expected an integer, got 'two'"),
    (("multiplicity = 2", "multiplicity = 0"), "requirement.multiplicity: must be >= 1, got 0"),
    (("[sampler]\nname = \"offset\"", "[sampler]"), ""),
    (("seed = 4", "seed = 4\n[origin]\nlon_deg = 24.9"), "origin: missing required key 'lat_deg'"),
    (("seed = 4", "seed = 4\n[origin]\nlat_deg = 95\nlon_deg = 24.9"), "origin.lat_deg: must be in [-90, 90] deg, got 95.0"),
])
def test_bad_missions(tmp_path, edit, fragment):
    text = GOOD.replace(*edit)
    if not fragment:  # sampler without a name has no default
        with pytest.raises(MissionError, match="sampler.name"):
            load_mission(write(tmp_path, text))
        return
    with pytest.raises(MissionError) as err:
        load_mission(write(tmp_path, text))
    assert fragment in str(err.value)


def test_missing_and_invalid_files(tmp_path):
    with pytest.raises(InputFileError, match="mission file not found"):
        load_mission(tmp_path / "nope.toml")
    with pytest.raises(InputFileError, match="not valid TOML"):
        load_mission(write(tmp_path, "[target\nname="))
