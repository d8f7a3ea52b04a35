"""The transient slip states: exact first-order lag with time constant L / |vx|."""
import math

import pytest

from tyres.transient import relax


def integrate(drive, speed, length, step, end):
    y = 0.0
    for _ in range(int(round(end / step))):
        y, _ = relax(y, drive, speed, length, step)
    return y


@pytest.mark.parametrize("step", [0.01, 0.005, 0.001])
def test_step_response_is_the_exact_exponential(step):
    # Constant vy = 0.5 m/s at 20 m/s on Ly = 0.45 m: tan(alpha') = (vy / vx) (1 - exp(-vx t / Ly)).
    for t in (0.01, 0.02, 0.05, 0.2):
        y = integrate(0.5, 20.0, 0.45, step, t)
        assert y == pytest.approx(0.5 / 20.0 * (1 - math.exp(-20.0 * t / 0.45)), rel=1e-9)


def test_time_constant_is_relaxation_length_over_speed():
    # After one time constant L / V the state has covered 1 - 1/e of the way.
    y = integrate(1.0, 10.0, 0.3, 0.001, 0.03)
    assert y / (1.0 / 10.0) == pytest.approx(1 - math.exp(-1), rel=1e-9)


def test_standstill_integrates_the_slip_velocity():
    # At rest the state is the slip displacement over the relaxation length: a spring.
    y = integrate(0.02, 0.0, 0.15, 0.005, 1.0)
    assert y == pytest.approx(0.02 * 1.0 / 0.15, rel=1e-9)


def test_gain_is_the_derivative():
    y0, gain = relax(0.01, 0.3, 15.0, 0.4, 0.005)
    y1, _ = relax(0.01, 0.3 + 1e-6, 15.0, 0.4, 0.005)
    assert (y1 - y0) / 1e-6 == pytest.approx(gain, rel=1e-6)
