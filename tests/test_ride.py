"""Ride: with the dampers taken out, the body bounces and pitches at the natural frequencies
of the two-mass theory (sprung mass on wheel rate in series with the tyre), on every rung."""
from dataclasses import replace

import numpy as np
import pytest

import exudyn as exu

from fidelity.deck import Damper, load_deck
from fidelity.derive import derive
from fidelity.simulate import build, solver_settings, start_moving, static_equilibrium

# Why 3 %: the theory is quasi-static in the unsprung masses (wheel hop near 11 Hz), and the
# spectrum of an 8 s record resolves 0.125 Hz before zero padding.


def undamped(deck):
    tyre = replace(deck.tyre, vertical_damping=0.0, rolling_resistance=0.0)
    none = Damper(coefficient=0.0)
    return replace(deck, tyre=tyre, front=replace(deck.front, damper=none),
                   rear=replace(deck.rear, damper=none))


def theory(deck, rung):
    """Bounce and pitch frequencies [Hz] of the body on its ride rates (2 DOF)."""
    d = derive(deck)
    kz = deck.tyre.vertical_stiffness
    if rung == "roll_stiffness":       # no suspension travel: the whole car on its tyres
        m, cg = d.total_mass, d.cg
        k_f = k_r = 2 * kz
        iyy = d.sprung_inertia[1, 1] + sum(
            axle.unsprung_mass * 2 * ((axle.wheel_centre[0] - cg[0]) ** 2) for axle in (deck.front, deck.rear))
    else:
        m, cg = d.sprung_mass, d.sprung_cg
        k_f = 2 / (1 / d.front.wheel_rate + 1 / kz)
        k_r = 2 / (1 / d.rear.wheel_rate + 1 / kz)
        iyy = d.sprung_inertia[1, 1]
    a, b = -cg[0], deck.wheelbase + cg[0]
    K = np.array([[k_f + k_r, -k_f * a + k_r * b], [-k_f * a + k_r * b, k_f * a ** 2 + k_r * b ** 2]])
    M = np.diag([m, iyy])
    w2 = np.linalg.eigvals(np.linalg.solve(M, K))
    return np.sort(np.sqrt(w2.real)) / (2 * np.pi)


def bounce(deck, rung, kick=0.05, end=8.0, step=0.005):
    SC, mbs, vehicle = build(rung, deck)
    coords = static_equilibrium(mbs, vehicle)
    start_moving(mbs, vehicle, coords, 20.0)
    node = mbs.GetObject(vehicle.bChassis)["nodeNumber"]
    vel = np.array(mbs.systemData.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial))
    vel[mbs.GetNodeODE2Index(node) + 2] += kick            # body heave velocity
    mbs.systemData.SetODE2Coordinates_t(vel.tolist(), configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(vel.tolist(), configuration=exu.ConfigurationType.Current)
    z = []

    def pre_step(mbs, t):
        z.append(float(mbs.GetNodeOutput(node, exu.OutputVariableType.Position)[2]))
        vehicle.inputs.drive_torque = 0.0
        vehicle.step(mbs, step)
        return True

    vehicle.step(mbs, step)
    mbs.SetPreStepUserFunction(pre_step)
    mbs.SolveDynamic(solver_settings(end, step))
    return np.array(z), step


def dominant_frequency(signal, step):
    x = signal - signal.mean()
    n = 16 * len(x)                                 # zero-padded for a fine frequency grid
    spectrum = np.abs(np.fft.rfft(x * np.hanning(len(x)), n))
    return np.fft.rfftfreq(n, step)[np.argmax(spectrum)]


@pytest.mark.parametrize("rung", ["roll_stiffness", "lumped_mass", "swing_arm", "linkage"])
def test_body_bounces_at_the_ride_frequency(rung):
    deck = undamped(load_deck("sedan"))
    z, step = bounce(deck, rung)
    f = dominant_frequency(z, step)
    expected = theory(deck, rung)
    nearest = expected[np.argmin(np.abs(expected - f))]
    assert f == pytest.approx(nearest, rel=0.03), (f, expected)
