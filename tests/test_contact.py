"""Contact and slip kinematics for a wheel rolling, spinning, steered, cambered, airborne, at rest."""
import math

import pytest

from tyres.contact import (LOW_SPEED, MuSplitRoad, contact_kinematics, normal_load,
                           rolling_resistance_moment, wheel_wrench)

R0 = 0.3


def test_rolling_wheel():
    z = R0 - 0.01
    st = contact_kinematics((5.0, 1.0, z), (20.0, 0.0, 0.0), (0.0, 20.0 / z, 0.0), (0.0, 1.0, 0.0), R0)
    assert st.in_contact
    assert st.penetration == pytest.approx(0.01)
    assert st.loaded_radius == pytest.approx(z)
    assert st.point == pytest.approx((5.0, 1.0, 0.0))
    assert st.kappa == pytest.approx(0.0, abs=1e-12)
    assert st.alpha == pytest.approx(0.0, abs=1e-12)
    assert st.x_c == pytest.approx((1, 0, 0)) and st.y_c == pytest.approx((0, 1, 0))
    assert normal_load(st, 2e5, 0.0) == pytest.approx(2000.0)


def test_spinning_and_locked_wheel():
    z = R0 - 0.01
    st = contact_kinematics((0, 0, z), (20.0, 0, 0), (0, 1.1 * 20.0 / z, 0), (0, 1, 0), R0)
    assert st.kappa == pytest.approx(0.1)
    st = contact_kinematics((0, 0, z), (20.0, 0, 0), (0, 0, 0), (0, 1, 0), R0)
    assert st.kappa == pytest.approx(-1.0)


def test_steered_wheel_slip_angle():
    # Steered 3 deg to the left while the centre moves straight ahead: the contact patch slides
    # to the right in the wheel's frame, alpha = -3 deg, and Fiala pushes left (Fy > 0).
    d = math.radians(3.0)
    s = (-math.sin(d), math.cos(d), 0.0)
    st = contact_kinematics((0, 0, R0 - 0.01), (20.0, 0, 0), (0, 0, 0), s, R0)
    assert st.x_c == pytest.approx((math.cos(d), math.sin(d), 0.0))
    assert st.alpha == pytest.approx(-d)


def test_cambered_wheel():
    # Top leaning to +y by 4 deg: spin axis tilted down on its outer end.
    g = math.radians(4.0)
    s = (0.0, math.cos(g), -math.sin(g))
    z = 0.29
    st = contact_kinematics((0, 0, z), (10.0, 0, 0), (0, 10.0 / z, 0), s, R0)
    assert st.inclination == pytest.approx(g)
    assert st.loaded_radius == pytest.approx(z / math.cos(g))
    assert st.penetration == pytest.approx(R0 - z / math.cos(g))
    # The radius to the road lies in the wheel plane, r ~ (0, -sin g, -cos g): the contact
    # point moves to -y (the top leans to +y) by z tan g.
    assert st.point[1] == pytest.approx(-z * math.tan(g))
    assert st.point[2] == 0.0


def test_airborne_wheel_has_no_load():
    st = contact_kinematics((0, 0, R0 + 0.02), (20.0, 0, 1.0), (0, 50.0, 0), (0, 1, 0), R0)
    assert not st.in_contact
    assert normal_load(st, 2e5, 1e3) == 0.0
    assert st.kappa == 0.0 and st.alpha == 0.0


def test_damping_never_pulls():
    # Wheel rising quickly out of a small penetration: spring + damper would be negative.
    st = contact_kinematics((0, 0, R0 - 0.001), (10.0, 0, 2.0), (0, 0, 0), (0, 1, 0), R0)
    assert st.in_contact and st.penetration_rate < 0
    assert normal_load(st, 2e5, 1e3) == 0.0


def test_standstill_is_finite():
    st = contact_kinematics((0, 0, R0 - 0.01), (0.0, 0.0, 0.0), (0, 0, 0), (0, 1, 0), R0)
    assert st.kappa == 0.0 and st.alpha == 0.0
    st = contact_kinematics((0, 0, R0 - 0.01), (0.0, 0.3, 0.0), (0, 0.5, 0), (0, 1, 0), R0)
    assert math.isfinite(st.kappa) and st.alpha == pytest.approx(math.atan2(0.3, LOW_SPEED))
    assert rolling_resistance_moment(st, 0.003, 1000.0) == pytest.approx(-0.003 * 1000 * 0.5 * st.loaded_radius)


def test_wrench_about_wheel_centre():
    z = 0.29
    c = (1.0, 2.0, z)
    st = contact_kinematics(c, (20.0, 0, 0), (0, 20 / z, 0), (0, 1, 0), R0)
    force, moment = wheel_wrench(st, c, (0, 1, 0), 100.0, -50.0, 4000.0, 7.0, -12.0)
    assert force == pytest.approx((100.0, -50.0, 4000.0))
    # r = (0, 0, -z): r x F = (-z * -50 ... ) = (z * -50 * -1 ..): computed by hand,
    # r x F = (0 * 4000 - (-z)(-50), (-z)(100) - 0 * 4000, 0) = (-50 z, -100 z, 0).
    assert moment == pytest.approx((-50 * z, -100 * z - 12.0, 7.0))


def test_mu_split_road():
    road = MuSplitRoad(mu_left=1.0, mu_right=0.2)
    assert road.mu(10.0, 0.7) == 1.0 and road.mu(10.0, -0.7) == 0.2
