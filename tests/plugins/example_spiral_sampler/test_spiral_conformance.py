"""The example third-party sampler fits the sampler contract and passes its conformance checker,
run from the plugin's source folder the way the plugin's own tests would run it."""

import sys
from pathlib import Path

import pytest

from vcpp import testing
from vcpp.stages.protocol import check_stage_class

PLUGIN = Path(__file__).resolve().parents[3] / "plugins" / "example_spiral_sampler"


@pytest.fixture(scope="module")
def spiral():
    sys.path.insert(0, str(PLUGIN))
    try:
        from vcpp_spiral.helix import SpiralSampler

        yield SpiralSampler
    finally:
        sys.path.remove(str(PLUGIN))


def test_spiral_fits_the_sampler_protocol(spiral):
    check_stage_class(spiral, "samplers", "spiral")  # raises PluginError naming what is missing


def test_spiral_passes_the_sampler_conformance_checker(spiral, small):
    vps = testing.check_sampler(spiral, small)
    assert 50 < len(vps) <= spiral.Options().count
