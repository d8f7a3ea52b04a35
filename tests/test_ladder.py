"""The four rungs from one deck, held to each other and to theory: static loads, degrees of
freedom, the 0.3 g steady state, straight running, symmetry, and the K&C rig."""

import numpy as np
import pytest

from conftest import steady_turn
from fidelity import analytic as A
from fidelity.kc import analytic_summary, run_kc
from fidelity.simulate import simulate
from manoeuvres.step_steer import StepSteer

G = 9.81
RUNGS = ("roll_stiffness", "lumped_mass", "swing_arm", "linkage")
HANDWHEEL_03G = 17.0     # deg: 0.31 g at 100 km/h on the sedan


def steady(result, key, after=4.6):
    return float(np.mean(result[key][result.time > after]))


@pytest.mark.parametrize("rung", RUNGS)
def test_static_loads_sum_to_weight(rung, derived):
    _, r = steady_turn(rung, HANDWHEEL_03G)
    total = sum(r[f"fz_{w}"][0] for w in ("fl", "fr", "rl", "rr"))
    assert total == pytest.approx(derived.total_mass * G, rel=5e-4)
    front = r["fz_fl"][0] + r["fz_fr"][0]
    assert front / total == pytest.approx(derived.b / (derived.a + derived.b), rel=5e-3)


@pytest.mark.parametrize("rung,dof", [("roll_stiffness", 12), ("lumped_mass", 14),
                                      ("swing_arm", 14), ("linkage", 14)])
def test_degrees_of_freedom_and_no_redundant_constraints(rung, dof):
    # Body 6 + 4 spins + (2 axle rolls | 4 wheel travels); steering and drive are coupled.
    _, r = steady_turn(rung, HANDWHEEL_03G)
    assert r.meta["dof"] == dof
    assert r.meta["redundant_constraints"] == 0


def test_steady_state_at_03g_agrees_with_the_linkage(deck, derived):
    results = {rung: steady_turn(rung, HANDWHEEL_03G)[1] for rung in RUNGS}
    ref = results["linkage"]
    assert steady(ref, "ay") == pytest.approx(0.3 * G, rel=0.1)
    for rung, r in results.items():
        assert r.ok, r.meta["message"]
        assert steady(r, "yaw_rate") == pytest.approx(steady(ref, "yaw_rate"), rel=0.10), rung
        assert steady(r, "roll") == pytest.approx(steady(ref, "roll"), rel=0.15), rung


def test_roll_differences_are_the_roll_centres(deck, derived):
    """The lumped-mass rung rolls more because its roll centres are on the ground: the
    extended roll-stiffness analysis with h_rc = 0 against the linkage's roll centres
    predicts the ratio of the two rungs' roll angles."""
    lm = steady_turn("lumped_mass", HANDWHEEL_03G)[1]
    sa = steady_turn("swing_arm", HANDWHEEL_03G)[1]
    a_s = -derived.sprung_cg[0]

    def roll(h_f, h_r, ay):
        return A.sprung_weight_transfer(
            derived.sprung_mass, ay, a_s, deck.wheelbase - a_s, derived.sprung_cg[2], h_f, h_r,
            derived.front.track, derived.rear.track, derived.front.roll_stiffness,
            derived.rear.roll_stiffness, 2 * deck.front.unsprung_mass, 2 * deck.rear.unsprung_mass,
            deck.front.wheel_centre[2], deck.rear.wheel_centre[2],
            deck.tyre.vertical_stiffness, deck.tyre.vertical_stiffness)[2]

    predicted = roll(0.0, 0.0, steady(lm, "ay")) / roll(derived.front.roll_centre_height,
                                                      derived.rear.roll_centre_height, steady(sa, "ay"))
    assert steady(lm, "roll") / steady(sa, "roll") == pytest.approx(predicted, rel=0.03)
    assert predicted > 1.08


@pytest.mark.parametrize("rung", RUNGS)
def test_straight_run_stays_in_lane(rung, deck):
    r = simulate(deck, rung, StepSteer(handwheel_deg=0.0, end_s=10.0, hold_s=1.0))
    assert r.ok
    assert np.max(np.abs(r["y"])) < 0.1
    assert steady(r, "vx", after=9.0) == pytest.approx(100 / 3.6, rel=0.01)


@pytest.mark.parametrize("rung", ("lumped_mass", "swing_arm", "linkage"))
def test_left_right_mirror(rung, deck):
    m = StepSteer(handwheel_deg=25.0, end_s=2.5)
    left = simulate(deck, rung, m)
    right = simulate(deck, rung, m.mirrored())
    for key in ("yaw_rate", "ay", "roll"):
        scale = np.max(np.abs(left[key]))
        np.testing.assert_allclose(right[key], -left[key], atol=1e-5 * scale)


@pytest.fixture(scope="module")
def rig(deck):
    return {rung: run_kc(deck, rung) for rung in ("swing_arm", "linkage")}


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_kc_rig_on_linkage_matches_analytic_geometry(rig, deck, axle):
    kc = rig["linkage"][axle].summary
    an = analytic_summary(deck, axle)
    for key in ("wheel_rate_N_per_m", "motion_ratio", "roll_stiffness_Nm_per_rad",
                "roll_centre_height_m", "camber_gain_deg_per_m"):
        assert kc[key] == pytest.approx(an[key], rel=0.02), key
    # Bump steer is near zero by design: compare in deg/m.
    assert kc["bump_steer_deg_per_m"] == pytest.approx(an["bump_steer_deg_per_m"], abs=0.05)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_swing_arm_camber_in_roll_matches_linkage(rig, axle):
    sa = rig["swing_arm"][axle].summary["camber_to_ground_in_2deg_roll_deg"]
    lk = rig["linkage"][axle].summary["camber_to_ground_in_2deg_roll_deg"]
    assert sa == pytest.approx(lk, rel=0.10)
    # And both compensate part of the body's roll, unlike a wheel fixed to the body (-2 deg).
    assert -2.0 < lk < -1.0


def test_spring_free_length_from_the_deck_lifts_every_rung_alike(deck, derived):
    """Springs 10 mm longer than the design preload needs lift the nose; the travel rungs
    agree on how much (the roll-stiffness rung has no suspension travel)."""
    from dataclasses import replace

    design = derived.front.spring_length_design + derived.front.spring_force_static / deck.front.spring_rate
    longer = replace(deck, front=replace(deck.front, spring_free_length=design + 0.010))
    pitch = {}
    for rung in ("lumped_mass", "swing_arm", "linkage"):
        r = simulate(longer, rung, StepSteer(handwheel_deg=0.0, end_s=0.2, hold_s=0.01))
        pitch[rung] = r["pitch"][0]
    # The loads stay (nearly) the same, so the spring settles at its old compression: 10 mm
    # longer, i.e. 10 mm / MR more wheel-to-body travel at the front, nose up (pitch < 0).
    lift = 0.010 / derived.front.motion_ratio
    for rung, value in pitch.items():
        assert -value * deck.wheelbase == pytest.approx(lift, rel=0.05), rung


@pytest.mark.parametrize("rung", RUNGS)
def test_low_friction_road_caps_lateral_acceleration(rung, deck):
    from tyres.contact import FlatRoad
    mu = 0.3
    r = simulate(deck, rung, StepSteer(speed_kmh=60.0, handwheel_deg=90.0, hold_s=3.0, end_s=3.5),
                 road=FlatRoad(mu_scale=mu))
    # Every tyre force is below U Fz <= mu UMAX Fz: the car cannot corner harder than that.
    ay_max = np.max(np.abs(r["ay"]))
    assert ay_max <= mu * deck.tyre.umax * G * 1.02
    assert ay_max >= 0.7 * mu * deck.tyre.umin * G      # and it does use the grip
