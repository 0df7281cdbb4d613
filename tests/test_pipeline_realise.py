"""Platforms that adjust poses (Platform.realise): the pipeline and conformance use the adjusted poses."""

import types
from pathlib import Path

import numpy as np
import pytest

import vcpp
from vcpp import testing
from vcpp.model.mission import load_mission
from vcpp.model.viewpoints import Viewpoints, rotations_looking
from vcpp.pipeline import run
from vcpp.plugins import load_plugins
from vcpp.stages import realisable, visibility_matrix

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
QUARTER = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90 deg about the optical axis


def _variant(base: type, name: str, adjust) -> type:
    """The multirotor, renamed, whose realise() returns the filter subset adjusted by ``adjust``."""

    def realise(self, scene, candidates, ctx):
        kept = candidates.subset(np.flatnonzero(self.filter(scene, candidates, ctx)))
        return adjust(kept)

    return type(name, (base,), {"name": name, "realise": realise})


def _rolled(vps: Viewpoints) -> Viewpoints:
    """Each view a quarter turn from its no-roll pose (so realising twice changes nothing)."""
    return Viewpoints(positions_m=vps.positions_m.copy(), rotations=rotations_looking(vps.directions) @ QUARTER)


@pytest.fixture(scope="module")
def rolling():
    base = load_plugins().platforms.get("multirotor")
    cls = _variant(base, "rolling-multirotor", _rolled)
    hooks = types.SimpleNamespace(vcpp_register_platforms=vcpp.hookimpl(lambda register: register.add(cls)))
    return cls, load_plugins(extra=[("rolling", hooks)])


def test_pipeline_plans_on_the_realised_poses(rolling, tmp_path):
    cls, plugins = rolling
    plain = run(load_mission(MISSIONS / "01_box_inspection.toml"), plugins)
    text = (MISSIONS / "01_box_inspection.toml").read_text().replace('name = "multirotor"', 'name = "rolling-multirotor"')
    (tmp_path / "rolling.toml").write_text(text)
    rolled = run(load_mission(tmp_path / "rolling.toml"), plugins)
    assert np.allclose(rolled.candidates.positions_m, plain.candidates.positions_m)
    assert np.allclose(rolled.candidates.rotations, plain.candidates.rotations @ QUARTER)
    pinhole = plugins.visibility_models.get("pinhole")()
    direct = visibility_matrix(pinhole, rolled.scene, rolled.patches, rolled.camera, rolled.candidates, testing.context())
    assert np.array_equal(rolled.visibility.toarray(), direct.toarray())
    assert not np.array_equal(rolled.visibility.toarray(), plain.visibility.toarray())  # 3:2 image, turned
    assert rolled.coverage.met


def test_realisable_without_realise_is_the_filter_subset(small):
    ctx = testing.context()
    keep = small.platform.filter(small.scene, small.candidates, ctx)
    got = realisable(small.platform, small.scene, small.candidates, ctx)
    assert np.array_equal(got.rotations, small.candidates.rotations[keep])


def test_conformance_accepts_a_roll_and_refuses_other_changes(rolling, small, plugins):
    cls, _ = rolling
    testing.check_platform(cls, small)
    testing.check_platform(plugins.platforms.get("multirotor"), small)
    base = plugins.platforms.get("multirotor")
    moved = _variant(base, "moved", lambda v: Viewpoints(positions_m=v.positions_m + 0.1, rotations=v.rotations))
    with pytest.raises(testing.ConformanceError, match="R6.4"):
        testing.check_platform(moved, small)
    tilt = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    tilted = _variant(base, "tilted", lambda v: Viewpoints(positions_m=v.positions_m, rotations=v.rotations @ tilt))
    with pytest.raises(testing.ConformanceError, match="R6.5"):
        testing.check_platform(tilted, small)
    twice = _variant(base, "twice", lambda v: Viewpoints(positions_m=v.positions_m, rotations=v.rotations @ QUARTER))
    with pytest.raises(testing.ConformanceError, match="R6.6"):
        testing.check_platform(twice, small)
