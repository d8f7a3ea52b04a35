"""Paths and ISO 3888 layouts, each against geometry worked out here rather than by the code."""
import math
import time

import numpy as np
import pytest

from manoeuvres.paths import (arc, circle, concatenate, from_table, iso3888_1, iso3888_2,
                              line, vehicle_corners)

W = 1.85          # vehicle width [m]
TOL = 1e-3        # chords of a 0.1 m polyline stand off a 33 m arc by 4e-5 m


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_line_nearest_signs_heading_curvature():
    h = math.radians(30.0)
    p = line(20.0, start=(1.0, 2.0), heading=h)
    t, n = np.array([math.cos(h), math.sin(h)]), np.array([-math.sin(h), math.cos(h)])
    assert p.length == pytest.approx(20.0)
    for along, off in [(5.0, 1.5), (12.0, -0.7), (19.9, 0.0)]:
        q = np.array([1.0, 2.0]) + along * t + off * n      # n points left of the line
        s, e, heading, k = p.nearest(*q)
        assert (s, e, heading, k) == pytest.approx((along, off, h, 0.0), abs=1e-9)
        assert all(type(v) is float for v in (s, e, heading, k))
    assert p.point_at(5.0) == pytest.approx(tuple(np.array([1.0, 2.0]) + 5.0 * t))


@pytest.mark.parametrize("radius", [33.0, -33.0])
def test_circle_nearest_heading_curvature_length(radius):
    R, turn = abs(radius), math.copysign(1.0, radius)
    p = circle(radius)
    assert p.length == pytest.approx(2 * math.pi * R, abs=TOL)
    centre = np.array([0.0, radius])                         # left of the start for a left turn
    for phi in np.linspace(0.1, 2 * math.pi - 0.1, 25):      # in order: the search stays local
        on = centre + R * np.array([math.sin(phi), -turn * math.cos(phi)])
        assert p.point_at(R * phi) == pytest.approx(tuple(on), abs=TOL)
        inward = (centre - on) / R
        for d in (3.0, -3.0):                                # inside the circle, then outside
            s, e, heading, k = p.nearest(*(on + d * inward))
            assert s == pytest.approx(R * phi, abs=TOL)
            # the centre is on the left of a left turn, on the right of a right turn
            assert e == pytest.approx(turn * d, abs=TOL)
            assert wrap(heading - turn * phi) == pytest.approx(0.0, abs=1e-3)
            assert k == pytest.approx(turn / R, rel=1e-6)
        assert -math.pi <= p.heading_at(R * phi) < math.pi


def test_two_laps_are_followed_lap_by_lap():
    R = 33.0
    p = circle(R, laps=2)
    assert p.length == pytest.approx(4 * math.pi * R, abs=TOL)
    s_prev = -1.0
    for s_true in np.arange(1.0, 4 * math.pi * R - 1.0, 2.0):
        phi = s_true / R
        r = R - 0.5                                          # just inside: 0.5 m left
        s, e, _, _ = p.nearest(r * math.sin(phi), R - r * math.cos(phi))
        assert s == pytest.approx(s_true, abs=TOL) and e == pytest.approx(0.5, abs=TOL)
        assert s > s_prev                                    # never jumps back to the first lap
        s_prev = s
    assert s_prev > 2 * math.pi * R + 100.0
    # a second query point keeps its own search local through s_guess; reset() starts afresh
    q = (R * math.sin(1.0), R - R * math.cos(1.0))           # on the circle at s = R
    assert p.nearest(*q, s_guess=2 * math.pi * R + R - 2.0)[0] == pytest.approx(
        2 * math.pi * R + R, abs=TOL)
    assert p.nearest(*q)[0] == pytest.approx(2 * math.pi * R + R, abs=TOL)  # the hint kept
    assert p.nearest(*q, s_guess=R + 2.0)[0] == pytest.approx(R, abs=TOL)
    p.reset()
    assert p.nearest(*q)[0] == pytest.approx(R, abs=TOL)


def test_straight_continuation_past_both_ends():
    p = line(10.0)
    assert p.point_at(12.0) == pytest.approx((12.0, 0.0))
    assert p.point_at(-3.0) == pytest.approx((-3.0, 0.0))
    assert p.nearest(15.0, 1.0) == pytest.approx((15.0, 1.0, 0.0, 0.0))
    assert p.nearest(-4.0, -2.0) == pytest.approx((-4.0, -2.0, 0.0, 0.0))
    # a quarter left turn of radius 10 ends at (10, 10) heading +y
    q = arc(10.0, math.pi / 2)
    L = 5 * math.pi
    assert q.point_at(L + 5.0) == pytest.approx((10.0, 15.0), abs=TOL)
    assert q.heading_at(L + 5.0) == pytest.approx(math.pi / 2)
    assert q.curvature_at(L + 5.0) == 0.0 and q.curvature_at(L / 2) == pytest.approx(0.1)
    s, e, heading, k = q.nearest(9.0, 14.0)                  # x = 9 is left of a path heading +y
    assert (s, e, heading, k) == pytest.approx((L + 4.0, 1.0, math.pi / 2, 0.0), abs=TOL)


def test_arc_direction_rule():
    assert arc(20.0, math.pi / 2).point_at(10 * math.pi) == pytest.approx((20.0, 20.0), abs=TOL)
    for right in (arc(-20.0, math.pi / 2), arc(20.0, -math.pi / 2)):
        assert right.point_at(10 * math.pi) == pytest.approx((20.0, -20.0), abs=TOL)
        assert right.curvature_at(1.0) == pytest.approx(-0.05)


def test_concatenation_keeps_tangent_continuity():
    # a line, a left quarter circle of R 20 built somewhere else, a line: placed end to start
    p = concatenate(line(10.0), arc(20.0, math.pi / 2, start=(100.0, -50.0), heading=1.0),
                    line(5.0, heading=-2.0))
    assert p.length == pytest.approx(15.0 + 10 * math.pi, abs=TOL)
    assert p.point_at(p.length) == pytest.approx((30.0, 25.0), abs=TOL)   # centre (10, 20)
    assert p.point_at(10.0 + 5 * math.pi) == pytest.approx(
        (10 + 20 * math.sin(math.pi / 4), 20 - 20 * math.cos(math.pi / 4)), abs=TOL)
    for joint in (10.0, 10.0 + 10 * math.pi):
        assert p.heading_at(joint - 1e-6) == pytest.approx(p.heading_at(joint + 1e-6), abs=1e-6)
    # no kink anywhere: consecutive segments turn by at most ds / R
    seg_heading = np.unwrap(np.arctan2(np.diff(p.y), np.diff(p.x)))
    assert np.max(np.abs(np.diff(seg_heading))) < 0.1 / 20.0 + 1e-9
    assert p.curvature_at(5.0) == 0.0 and p.curvature_at(20.0) == pytest.approx(0.05)


def test_csv_table_round_trip(tmp_path):
    # a hand-written table: a left circle of radius 50 m, a point every half degree
    phi = np.radians(np.arange(0.0, 90.01, 0.5))
    xy = np.column_stack([50 * np.sin(phi), 50 * (1 - np.cos(phi))])
    f = tmp_path / "arc.csv"
    f.write_text("x,y,z\n" + "".join(f"{a:.9f},{b:.9f},0\n" for a, b in xy))
    p = from_table(f)
    np.testing.assert_allclose(np.column_stack([p.x, p.y]), xy, atol=1e-9)
    assert p.length == pytest.approx(25 * math.pi, abs=1e-3)
    assert p.curvature_at(20.0) == pytest.approx(1 / 50, rel=1e-3)
    s, e, heading, _ = p.nearest(48 * math.sin(0.5), 50 - 48 * math.cos(0.5))  # 2 m inside
    assert (s, e, heading) == pytest.approx((25.0, 2.0, 0.5), abs=2e-3)
    # Path -> CSV -> Path, and the same from an array
    g = tmp_path / "again.csv"
    p.to_csv(g)
    assert g.read_text().splitlines()[0] == "x,y"
    for q in (from_table(g), from_table(xy)):
        np.testing.assert_allclose(q.s, p.s, atol=1e-8)
        np.testing.assert_allclose(np.column_stack([q.x, q.y]), xy, atol=1e-8)


def path_y(layout, x):
    """y of the layout's centreline at x, where the path is straight (along +-x)."""
    s, e, _, _ = layout.path.nearest(x, 0.0)
    return -e


def test_iso3888_1_layout():
    lay = iso3888_1(W)
    g = {gate.name: gate for gate in lay.gates}
    assert list(g) == ["lane 1", "lane 3", "lane 5", "lane 6"]
    assert [round(gate.width, 9) for gate in lay.gates] == [2.285, 2.47, 2.655, 2.655]
    assert [(gate.x_start, gate.x_end) for gate in lay.gates] == [
        (0, 15), (15 + 30, 15 + 30 + 25), (70 + 25, 110), (110, 125)]
    assert lay.length == 125.0
    assert g["lane 1"].centre == pytest.approx(0.0)
    # documented edge: 3.5 m between the right-hand edges of lanes 1 and 3
    assert g["lane 3"].y_min - g["lane 1"].y_min == pytest.approx(3.5)
    assert g["lane 3"].centre == pytest.approx(3.5 + 0.05 * W)           # 3.5925 m
    for name in ("lane 5", "lane 6"):                                     # exit shares that edge
        assert g[name].y_min == pytest.approx(g["lane 1"].y_min)
        assert g[name].centre == pytest.approx(0.1 * W)
    assert path_y(lay, 7.5) == pytest.approx(0.0, abs=1e-9)
    assert path_y(lay, 57.5) == pytest.approx(3.5925, abs=1e-9)
    assert path_y(lay, 117.5) == pytest.approx(0.185, abs=1e-9)
    assert lay.path.point_at(0.0) == pytest.approx((-50.0, 0.0))          # 50 m run-up
    assert lay.path.point_at(lay.path.length)[0] == pytest.approx(175.0)  # 50 m run-out
    check_cones(lay)


def test_iso3888_2_layout():
    lay = iso3888_2(W)
    g = {gate.name: gate for gate in lay.gates}
    assert list(g) == ["lane 1", "lane 3", "lane 5"]
    assert [round(gate.width, 9) for gate in lay.gates] == [2.285, 2.85, 3.0]
    assert [(gate.x_start, gate.x_end) for gate in lay.gates] == [
        (0, 12), (12 + 13.5, 12 + 13.5 + 11), (36.5 + 12.5, 61)]
    assert lay.length == 61.0
    assert g["lane 3"].y_min - g["lane 1"].y_max == pytest.approx(1.0)    # the 1 m gap
    assert g["lane 3"].centre - g["lane 1"].centre == pytest.approx(3.5675)
    assert g["lane 5"].y_min == pytest.approx(g["lane 1"].y_min)
    assert path_y(lay, 30.0) == pytest.approx(3.5675, abs=1e-9)
    assert path_y(lay, 55.0) == pytest.approx(-2.285 / 2 + 1.5, abs=1e-9)
    # a wide vehicle: lane 5 is 1.3 w + 0.25 once that exceeds 3 m
    assert iso3888_2(2.5).gates[2].width == pytest.approx(3.5)
    check_cones(lay)


def check_cones(lay):
    """Cones on the lane limits at start, middle and end of each gate, and apart."""
    for gate in lay.gates:
        for x in (gate.x_start, 0.5 * (gate.x_start + gate.x_end), gate.x_end):
            for y in (gate.y_min, gate.y_max):
                assert np.min(np.hypot(*(lay.cones - [x, y]).T)) < 1e-9
    d = np.hypot(*(lay.cones[:, None] - lay.cones[None]).transpose(2, 0, 1))
    assert np.min(d[~np.eye(len(d), dtype=bool)]) >= 0.5


def run_along(path, shift=None, step=0.05):
    """Reference point exactly on the path (optionally pushed sideways in y) and its heading."""
    s = np.arange(0.0, path.length, step)
    xy = np.array([path.point_at(v) for v in s])
    yaw = np.array([path.heading_at(v) for v in s])
    if shift is not None:
        xy[:, 1] += shift(xy[:, 0])
    return xy[:, 0], xy[:, 1], yaw


@pytest.mark.parametrize("build", [iso3888_1, iso3888_2])
@pytest.mark.parametrize("blend", ["cosine", "quintic"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_centreline_clears_every_gate_by_the_vehicle_width(build, blend, side):
    lay = build(W, blend=blend, side=side)
    x, y, yaw = run_along(lay.path)
    # a vehicle of width w (points at +-w/2 across the path) following it exactly
    r = lay.check(*vehicle_corners(x, y, yaw, 0.0, W))
    assert r.passed and r.cones_hit == 0 and r.gates_violated == ()
    assert r.worst_excursion == pytest.approx(-(0.05 * W + 0.125), abs=1e-9)  # lane 1's margin
    # Chrono's check: wheel positions at +-w/2, a 2.7 m wheelbase, CG 1.2 m behind the front axle
    assert lay.check(*vehicle_corners(x, y, yaw, 2.7, W, front=1.2)).passed


def test_the_excursion_at_a_gate_end_does_not_depend_on_where_the_samples_fall():
    """A point crossing lane 1's exit on a slant: its worst excursion is where it leaves the
    gate (closed form: the line's y at the gate's end, less the lane's limit), whatever the
    sampling; taken at the last sample inside, it moved with the phase of the samples."""
    lay = iso3888_1(W)
    gate = lay.gates[0]
    slope, y0 = 0.08, gate.y_max - 0.3                       # rising across the lane's top
    expected = y0 + slope * (gate.x_end - gate.x_start) - gate.y_max
    for phase in (0.0, 0.037, 0.071, 0.11):
        x = np.arange(gate.x_start - 2.0 + phase, gate.x_end + 0.5, 0.139)
        y = y0 + slope * (x - gate.x_start)
        got = lay.check(x, y).worst_excursion
        assert got == pytest.approx(expected, abs=1e-12), phase


@pytest.mark.parametrize("side", ["left", "right"])
def test_path_pushed_sideways_in_lane_3_hits_cones(side):
    lay = iso3888_1(W, side=side)
    push = 1.0 if side == "left" else -1.0                  # away from lane 1, i.e. outwards
    x, y, yaw = run_along(lay.path, shift=lambda x: push * ((x > 40) & (x < 75)))
    r = lay.check(*vehicle_corners(x, y, yaw, 0.0, W))
    assert not r.passed
    assert r.cones_hit == 3                                  # lane 3's outer start, middle, end
    assert r.gates_violated == ("lane 3",)
    assert r.worst_excursion == pytest.approx(1.0 - (2.47 - W) / 2, abs=1e-9)


def test_judge_straight_run_through_3888_1():
    # a car driving straight on y = 0 never changes lane: it runs over lane 3's right-hand cones
    lay = iso3888_1(W)
    x = np.arange(-20.0, 140.0, 0.1)
    r = lay.check(*vehicle_corners(x, 0 * x, 0 * x, 4.6, W))
    lane3_right = -2.285 / 2 + 3.5                           # lane 3 right-hand limit, y
    assert r.cones_hit == 3 and r.gates_violated == ("lane 3",)
    assert r.worst_excursion == pytest.approx(lane3_right + W / 2)
    # a run seen only in lane 3 does not pass; one that never enters a gate is not judged
    r = lay.check(np.full((5, 4), 53.0), np.full((5, 4), 3.5925))
    assert not r.passed and r.cones_hit == 0 and r.gates_violated == ()
    assert math.isnan(lay.check(x - 300.0, 0 * x).worst_excursion)


def test_vehicle_corners_by_hand():
    # heading +y (yaw 90 deg): front-left corner is 1 m ahead and 1 m to the left -> (-1, 1)
    cx, cy = vehicle_corners([0.0], [0.0], [math.pi / 2], 4.0, 2.0, front=1.0)
    np.testing.assert_allclose(np.column_stack([cx[0], cy[0]]),
                               [[-1, 1], [1, 1], [1, -3], [-1, -3]], atol=1e-12)


def test_nearest_is_fast():
    p = iso3888_1(W).path
    s = np.linspace(0.0, p.length, 10_000)
    queries = [(x, y + 0.3 * math.sin(v)) for v, (x, y) in zip(s, map(p.point_at, s))]
    t0 = time.perf_counter()
    for q in queries:
        p.nearest(*q)
    dt = time.perf_counter() - t0
    print(f"\n10,000 nearest() calls on a {len(p.s)}-point path: {dt:.3f} s")
    assert p.nearest(*queries[-1])[0] == pytest.approx(p.length, abs=1e-6)
