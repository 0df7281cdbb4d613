"""How exactly float64 points can show a jerk limit held: the allowance per span length (interpolation.py)."""
import numpy as np
import pytest

from vcpp_arm.interpolation import worst_ratios
from vcpp_arm.timing import Limits

JERK_LIMIT = 61.09  # rad/s^3, the bundled arm's joints 1-3 (20 x 175 deg/s)
LIMITS = Limits(velocity=np.array([3.05]), acceleration=np.array([6.11]), jerk=np.array([JERK_LIMIT]))
LOWER, UPPER = np.array([-3.0]), np.array([3.0])


def _constant_jerk_points(jerk: float, span_s: float, spans: int = 3):
    """Exact points of q = 2 + j t^3 / 6 (|q| ~ 2 rad) every ``span_s``: one cubic per span."""
    t = np.arange(spans + 1) * span_s
    q, v, a = 2.0 + jerk * t**3 / 6.0, jerk * t**2 / 2.0, jerk * t
    return t, q[:, None], v[:, None], a[:, None]


@pytest.mark.parametrize("method", ["cubic", "quintic"])
def test_on_1_ms_spans_the_points_show_the_jerk_limit_and_catch_a_jerk_over_it(method):
    within = worst_ratios(*_constant_jerk_points(0.9 * JERK_LIMIT, 1e-3), LOWER, UPPER, LIMITS)[method]
    over = worst_ratios(*_constant_jerk_points(1.01 * JERK_LIMIT, 1e-3), LOWER, UPPER, LIMITS)[method]
    assert within["held"] and within["jerk_allowance"] < 1e-5
    assert not over["held"]          # 1 % over the limit is seen


def test_on_a_12_us_span_the_jerk_cannot_be_checked():
    """The documented blind spot: on a 12 us span float64 points fix the jerk only to a few times
    its limit (quintic), so a jerk 50 % over the limit passes; acceleration is still exact there."""
    for method, least in (("cubic", 0.3), ("quintic", 1.5)):
        r = worst_ratios(*_constant_jerk_points(1.5 * JERK_LIMIT, 12e-6), LOWER, UPPER, LIMITS)[method]
        assert r["jerk_allowance"] > least, r
        assert r["jerk"] > 1.4  # the interpolated jerk is over the limit ...
    quintic = worst_ratios(*_constant_jerk_points(1.5 * JERK_LIMIT, 12e-6), LOWER, UPPER, LIMITS)["quintic"]
    assert quintic["held"]      # ... and the check cannot tell
    fast = worst_ratios(*_constant_jerk_points(1.5 * JERK_LIMIT, 12e-6), LOWER, UPPER,
                        Limits(velocity=LIMITS.velocity, acceleration=np.array([1e-4]), jerk=np.array([1e3])))
    assert not fast["quintic"]["held"]  # an acceleration over its limit is still caught on that span
