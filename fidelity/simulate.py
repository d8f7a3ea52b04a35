"""The runner, the same for every rung: build, static equilibrium, driver in the step function,
solve, channels.

Static equilibrium: each tyre's radial spring stands in for the tyre (zero force at the
unloaded radius), wheel spins are held by weak springs, the steering is locked at zero, and
``SolveStatic`` settles the car on its tyres. The dynamic run then starts from that
configuration with every body moving forward at the manoeuvre's speed and the wheels rolling,
so a straight run has no settling transient.
"""
from __future__ import annotations

import math
import time as _time

import numpy as np

import exudyn as exu

from fidelity.deck import Deck
from fidelity.results import Recorder, Result
from fidelity.vehicle import WHEELS, Vehicle
from models import builder

_OUT = exu.OutputVariableType
DEFAULT_STEP = 0.005
# The run is called failed past these (the car has rolled over or spun).
ROLL_LIMIT = math.radians(45.0)
SIDESLIP_LIMIT = math.radians(60.0)


class SimulationFailed(RuntimeError):
    """A run that could not go on; the message says when and why."""


def build(rung: str, deck: Deck, road=None, transient_tyres: bool = False):
    """An assembled Exudyn system of `deck` at fidelity `rung`: (SystemContainer, mbs, Vehicle)."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    vehicle = builder(rung)(mbs, deck, road=road, transient_tyres=transient_tyres)
    mbs.Assemble()
    return SC, mbs, vehicle


def static_equilibrium(mbs, vehicle: Vehicle) -> np.ndarray:
    """Settle the car on its tyres at rest; returns the static ODE2 coordinates."""
    for name in WHEELS:
        vehicle.tyres[name].static_support(mbs, True)
        vehicle.wheels[name].hold_spin(mbs, 1e3)
    ss = exu.SimulationSettings()
    ss.staticSolver.verboseMode = 0
    ss.staticSolver.newton.relativeTolerance = 1e-10
    ss.staticSolver.newton.absoluteTolerance = 1e-8
    ss.staticSolver.newton.maxIterations = 50
    ss.staticSolver.numberOfLoadSteps = 1
    ss.staticSolver.useLoadFactor = False
    ss.solution.file.write = False
    try:
        ok = mbs.SolveStatic(ss)
    except Exception as exc:   # Exudyn raises on a singular or diverging Newton
        raise SimulationFailed(f"static equilibrium on the tyres failed ({str(exc).splitlines()[0]})") from None
    if not ok:
        raise SimulationFailed("static equilibrium on the tyres did not converge")
    for name in WHEELS:
        vehicle.tyres[name].static_support(mbs, False)
        vehicle.wheels[name].hold_spin(mbs, 0.0)
    return np.array(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Current))


def start_moving(mbs, vehicle: Vehicle, coords: np.ndarray, speed: float):
    """Initial state: static coordinates, all bodies at `speed` forward, wheels rolling."""
    vel = np.zeros_like(coords)
    for node in vehicle.rigid_nodes:
        i = mbs.GetNodeODE2Index(node)
        vel[i] = speed
    radii = {}
    for name in WHEELS:
        tyre = vehicle.tyres[name]
        centre = mbs.GetObjectOutputBody(tyre.wheel.carrier, _OUT.Position,
                                         tyre.wheel.local_position,
                                         configuration=exu.ConfigurationType.Current)
        # Rolling without slip on the statically loaded radius.
        radii[name] = min(tyre.params.unloaded_radius, float(centre[2]) - tyre.road.height(*centre[:2]))
        rate = speed / radii[name]
        vel[mbs.GetNodeODE2Index(vehicle.wheels[name].nSpin)] = rate
    rotor = vehicle.driveline.nRotor
    if rotor is not None:
        driven = vehicle.driveline.driven
        vel[mbs.GetNodeODE2Index(rotor)] = speed / np.mean([radii[n] for n in driven])
    for config in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
        mbs.systemData.SetODE2Coordinates(coords.tolist(), configuration=config)
        mbs.systemData.SetODE2Coordinates_t(vel.tolist(), configuration=config)


def _euler(rot):
    """Yaw, pitch, roll [rad] of a body rotation matrix (z-y-x sequence, ISO 8855)."""
    yaw = math.atan2(rot[3], rot[0])
    pitch = -math.asin(max(-1.0, min(1.0, rot[6])))
    roll = math.atan2(rot[7], rot[8])
    return yaw, pitch, roll


# Channel names per wheel, built once: the step function fills them thousands of times.
_TYRE_KEYS = tuple((name, f"fz_{name}", f"fy_{name}", f"fx_{name}", f"alpha_{name}",
                    f"kappa_{name}", f"camber_{name}", f"steer_{name}" if name[0] == "f" else None,
                    1.0 if name[1] == "l" else -1.0) for name in WHEELS)


def _read_body(mbs, vehicle: Vehicle, t: float) -> dict:
    """Body channels at the current state (what the driver sees)."""
    b = vehicle.bChassis
    origin = [0.0, 0.0, 0.0]
    p = mbs.GetObjectOutputBody(b, _OUT.Position, origin).tolist()
    v = mbs.GetObjectOutputBody(b, _OUT.Velocity, origin).tolist()
    a = mbs.GetObjectOutputBody(b, _OUT.Acceleration, origin).tolist()
    w = mbs.GetObjectOutputBody(b, _OUT.AngularVelocity, origin).tolist()
    rot = mbs.GetObjectOutputBody(b, _OUT.RotationMatrix, origin).tolist()
    yaw, pitch, roll = _euler(rot)
    c, s = math.cos(yaw), math.sin(yaw)
    vx = c * v[0] + s * v[1]
    vy = -s * v[0] + c * v[1]
    return {"time": t, "x": p[0], "y": p[1], "yaw": yaw, "vx": vx, "vy": vy, "yaw_rate": w[2],
            "ax": c * a[0] + s * a[1], "ay": -s * a[0] + c * a[1], "roll": roll, "pitch": pitch,
            "sideslip": math.atan2(vy, vx) if abs(vx) > 0.1 else 0.0}


def _add_tyres_and_inputs(out: dict, vehicle: Vehicle) -> dict:
    """Tyre and input channels of the step just evaluated (same instant as the body's)."""
    inputs = vehicle.inputs
    out["handwheel"] = inputs.handwheel
    out["drive_torque"] = inputs.drive_torque
    out["brake_pedal"] = inputs.brake_pedal
    yaw = out["yaw"]
    for name, fz, fy, fx, alpha, kappa, camber, steer, side in _TYRE_KEYS:
        tyre = vehicle.tyres[name]
        out[fz] = tyre.fz
        out[fy] = tyre.fy
        out[fx] = tyre.fx
        out[alpha] = tyre.alpha
        out[kappa] = tyre.kappa
        out[camber] = side * tyre.inclination
        if steer is not None:
            axis = tyre.wheel.spin_axis
            angle = math.atan2(-axis[0], axis[1]) - yaw
            out[steer] = (angle + math.pi) % (2 * math.pi) - math.pi
    return out


def simulate(deck: Deck, rung: str, manoeuvre, step: float = DEFAULT_STEP, road=None,
             transient_tyres: bool = False) -> Result:
    """Run one manoeuvre on one rung.

    Parameters
    ----------
    deck : Deck
        The vehicle.
    rung : str
        Fidelity name (see `models.rungs`).
    manoeuvre : object
        Has ``name``, ``params``, ``initial_speed`` [m/s], ``end_time`` [s] and
        ``driver(vehicle) -> callable(t, channels) -> None`` that sets ``vehicle.inputs``.
    step : float
        Time step [s].
    road : tyres.contact.Road, optional
        Road (flat, mu 1 by default).
    transient_tyres : bool
        Use the tyres' relaxation lengths.

    Returns
    -------
    Result
        Always; ``meta["status"]`` is ``failed`` with a message when the run stopped early
        (divergence, rollover, spin), with the channels computed until then.
    """
    wall0 = _time.perf_counter()
    meta = {"rung": rung, "deck": deck.name, "manoeuvre": manoeuvre.name,
            "params": dict(manoeuvre.params), "step_s": step, "status": "ok", "message": ""}
    SC, mbs, vehicle = build(rung, deck, road=road, transient_tyres=transient_tyres)
    meta["dof"], meta["redundant_constraints"] = degrees_of_freedom(mbs)
    n_steps = int(round(manoeuvre.end_time / step))
    recorder = Recorder(n_steps + 1)
    try:
        coords = static_equilibrium(mbs, vehicle)
    except SimulationFailed as exc:
        meta.update(status="failed", message=str(exc), wall_time_s=_time.perf_counter() - wall0,
                    real_time_factor=0.0)
        return Result(recorder.channels(), meta)
    start_moving(mbs, vehicle, coords, manoeuvre.initial_speed)
    drive = manoeuvre.driver(vehicle)
    failure = []

    def pre_step(mbs, t_end):
        t = t_end - step          # the state read here is the one at the start of the step
        channels = _read_body(mbs, vehicle, t)
        problem = _check(channels)
        if not problem:
            drive(t, channels)
        vehicle.step(mbs, step)   # tyres evaluated at this state: their channels belong to t
        recorder.append(_add_tyres_and_inputs(channels, vehicle))
        if problem:
            failure.append(f"t = {t:.3f} s: {problem}")
            return False
        return True

    # Loads at t = 0 for the solver's initial accelerations.
    drive(0.0, _read_body(mbs, vehicle, 0.0))
    vehicle.step(mbs, step)
    mbs.SetPreStepUserFunction(pre_step)
    ss = solver_settings(manoeuvre.end_time, step)
    solve0 = _time.perf_counter()
    try:
        mbs.SolveDynamic(ss)
    except Exception as exc:  # the solver raises on Newton failure or NaN
        t_fail = recorder.data["time"][recorder.n - 1] if recorder.n else 0.0
        failure.append(f"t = {t_fail:.3f} s: the solver diverged ({str(exc).splitlines()[0]})")
    solve_time = _time.perf_counter() - solve0
    if not failure:
        last = _read_body(mbs, vehicle, manoeuvre.end_time)
        problem = _check(last)
        if problem:
            failure.append(f"t = {manoeuvre.end_time:.3f} s: {problem}")
        vehicle.step(mbs, step)   # the tyres at the final state (nothing is solved after)
        recorder.append(_add_tyres_and_inputs(last, vehicle))
    wall = _time.perf_counter() - wall0
    simulated = recorder.data["time"][recorder.n - 1] if recorder.n else 0.0
    meta.update(wall_time_s=wall, solve_time_s=solve_time,
                real_time_factor=simulated / wall if wall > 0 else 0.0)
    if failure:
        meta.update(status="failed", message=failure[0])
    meta["notes"] = vehicle.notes
    return Result(recorder.channels(), meta)


def _check(ch: dict) -> str:
    if not all(math.isfinite(v) for v in (ch["x"], ch["y"], ch["vx"], ch["roll"])):
        return "the state is not finite (numerical divergence)"
    if abs(ch["roll"]) > ROLL_LIMIT:
        return f"roll angle {math.degrees(ch['roll']):.0f} deg: rollover"
    if abs(ch["vx"]) > 1.0 and abs(ch["sideslip"]) > SIDESLIP_LIMIT:
        return f"sideslip {math.degrees(ch['sideslip']):.0f} deg: the car has spun"
    return ""


def solver_settings(end_time: float, step: float) -> exu.SimulationSettings:
    """Generalized-alpha with modified Newton: the Jacobian is kept while it converges."""
    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = end_time
    ss.timeIntegration.numberOfSteps = int(round(end_time / step))
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.newton.useModifiedNewton = True
    # The chassis' Euler-parameter mass matrix turns with yaw, so a Jacobian from the straight
    # run slows convergence in a turn: renew it as soon as two iterations are not enough
    # (measured: 5.9 -> about 2 iterations per step, 22x -> 26x real time).
    ss.timeIntegration.newton.maxModifiedNewtonIterations = 2
    ss.timeIntegration.newton.relativeTolerance = 1e-6
    ss.timeIntegration.generalizedAlpha.spectralRadius = 0.8
    ss.timeIntegration.generalizedAlpha.computeInitialAccelerations = True
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.solution.file.write = False
    return ss


def degrees_of_freedom(mbs) -> tuple:
    """Degrees of freedom of the assembled system and its number of redundant constraints."""
    try:
        info = exu.ComputeSystemDegreeOfFreedom(mbs, verbose=False)
        return int(info["degreeOfFreedom"]), int(info["redundantConstraints"])
    except Exception:   # the count is a report, never a reason to lose the run
        return None, None
