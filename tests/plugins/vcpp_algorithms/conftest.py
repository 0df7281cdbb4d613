"""Fixtures: the shipped IRB 4400 nominal model (the calibration plugin's robot table)."""
import pytest

from vcpp_calib.robots import ROBOTS, load_arm


@pytest.fixture(scope="session")
def irb4400():
    return load_arm(ROBOTS["irb4400"], "tool0")
