"""The driver's controllers: speed (the lecture's PI on the transmission), throttle map (wide
open, lift-off), brake for a target deceleration, slip-based ABS, and a path follower.

Each is a small object with one method called every step in plain floats; a manoeuvre
combines them into its driver. Gains are fixed here, with the reason, so that no rung and no
speed needs its own tuning.
"""
from __future__ import annotations

import math

from fidelity.deck import WHEELS


class SpeedController:
    """PI speed control on the yaw-aligned forward speed, acting through the transmission.

    Parameters
    ----------
    mass : float
        Vehicle mass [kg].
    radius : float
        Driven wheels' rolling radius [m].
    bandwidth : float
        Proportional gain as a speed-error time constant's inverse [1/s].
    integral : float
        Integral gain [1/s^2].
    max_accel : float
        Torque limit as an acceleration [m/s^2] (both signs: the controller may brake the
        transmission, as an engine's drag does).
    """

    def __init__(self, mass: float, radius: float, bandwidth: float = 2.0,
                 integral: float = 1.0, max_accel: float = 4.0):
        self.scale = mass * radius
        self.kp = bandwidth
        self.ki = integral
        self.limit = max_accel
        self.integral_state = 0.0
        self.t_last = None

    def torque(self, t: float, target: float, speed: float) -> float:
        """Drive torque [N m] for this step."""
        error = target - speed
        dt = 0.0 if self.t_last is None else t - self.t_last
        self.t_last = t
        accel = self.kp * error + self.ki * self.integral_state
        if abs(accel) < self.limit:     # anti-windup: integrate only while not saturated
            self.integral_state += error * dt
        accel = max(-self.limit, min(self.limit, accel))
        return self.scale * accel


class Throttle:
    """The engine's torque at the driven wheels from the deck's driveline: wide open it is
    ``min(max_drive_torque, max_power / wheel speed)`` (the gearbox keeps the power up), lifted
    off it is the engine's overrun drag, ``-overrun_torque``.

    Parameters
    ----------
    max_drive_torque : float
        [N m], all driven wheels together.
    max_power : float
        [W] at the wheels.
    overrun_torque : float
        Engine braking with the throttle closed [N m] at the wheels, >= 0.
    radius : float
        Rolling radius [m].
    """

    def __init__(self, max_drive_torque: float, max_power: float, overrun_torque: float,
                 radius: float):
        self.max_torque = max_drive_torque
        self.max_power = max_power
        self.overrun = overrun_torque
        self.radius = radius

    @classmethod
    def of(cls, deck) -> "Throttle":
        return cls(deck.max_drive_torque, deck.max_power, deck.overrun_torque,
                   deck.tyre.unloaded_radius)

    def wide_open(self, speed: float) -> float:
        """Drive torque [N m] with the throttle wide open at `speed` [m/s]."""
        omega = max(abs(speed), 1.0) / self.radius
        return min(self.max_torque, self.max_power / omega)

    def lifted(self, speed: float) -> float:
        """Drive torque [N m] with the throttle closed: the engine's drag against the motion,
        fading to none at rest (below 1 m/s) so that it never drives the car backwards."""
        return -self.overrun * max(-1.0, min(1.0, speed / 1.0))


class BrakeController:
    """Brake pedal for a target deceleration: the pedal that gives it on the brakes' torque
    (feed-forward), corrected by a PI loop on the measured deceleration.

    Parameters
    ----------
    mass : float
        Vehicle mass [kg].
    radius : float
        Rolling radius [m].
    torque_per_pedal : float
        Total brake torque at full pedal [N m] (the deck's; it splits front/rear itself).
    kp, ki : float
        Pedal per m/s^2 of deceleration error [s^2/m], and per m/s [s/m] of its integral.
    """

    def __init__(self, mass: float, radius: float, torque_per_pedal: float,
                 kp: float = 0.02, ki: float = 0.2):
        self.feed = mass * radius / torque_per_pedal if torque_per_pedal > 0 else 0.0
        self.kp, self.ki = kp, ki
        self.integral_state = 0.0
        self.t_last = None

    def pedal(self, t: float, target_decel: float, decel: float) -> float:
        """Pedal [0..1] for a target deceleration [m/s^2, > 0 slowing] at the measured one."""
        error = target_decel - decel
        dt = 0.0 if self.t_last is None else t - self.t_last
        self.t_last = t
        raw = self.feed * target_decel + self.kp * error + self.ki * self.integral_state
        if 0.0 < raw < 1.0:             # anti-windup
            self.integral_state += error * dt
        return max(0.0, min(1.0, raw))


class ABS:
    """Slip-based anti-lock control per wheel: a brake-pressure factor in [0, 1] that drops
    while the wheel's slip ratio is beyond `release_slip` and rises again below `apply_slip`,
    as a two-threshold ABS cycles. Off (``enabled=False``) it passes the pedal through.

    Parameters
    ----------
    release_slip, apply_slip : float
        Slip-ratio magnitudes [-] (the Fiala tyre peaks near its critical slip, 0.1-0.2).
    release_rate, apply_rate : float
        Change of the pressure factor per second [1/s] when releasing and re-applying.
    """

    def __init__(self, enabled: bool = True, release_slip: float = 0.15, apply_slip: float = 0.08,
                 release_rate: float = 20.0, apply_rate: float = 8.0):
        self.enabled = enabled
        self.release_slip, self.apply_slip = release_slip, apply_slip
        self.release_rate, self.apply_rate = release_rate, apply_rate
        self.factor = {name: 1.0 for name in WHEELS}
        self.t_last = None

    def scales(self, t: float, tyres: dict, speed: float) -> dict:
        """Brake scale per wheel for this step from each tyre's last slip ratio."""
        dt = 0.0 if self.t_last is None else t - self.t_last
        self.t_last = t
        if not self.enabled or abs(speed) < 2.0:       # ABS hands over below walking pace
            return {name: 1.0 for name in WHEELS}
        for name in WHEELS:
            slip = -tyres[name].kappa                  # braking slip, > 0
            f = self.factor[name]
            if slip > self.release_slip:
                f -= self.release_rate * dt
            elif slip < self.apply_slip:
                f += self.apply_rate * dt
            self.factor[name] = max(0.0, min(1.0, f))
        return dict(self.factor)


class PathFollower:
    """Steering that holds the car on a path: the path's own curvature a little ahead (feed
    forward, so it does not cut corners as pure pursuit does), corrected by the lateral and
    course errors so that they die out like a critically damped system of time constant
    `time_constant`, turned into a road-wheel angle by the deck's bicycle model
    (delta = L kappa + K v^2 kappa) and into a hand-wheel angle by the rung's ratio.

    Errors are measured at the CG along the path: e the lateral offset (> 0 left of it),
    e_chi the course (the direction of travel, yaw + sideslip) less the path's heading. In
    distance s along the path, e'' = -k1 e - k2 e' with k1 = 1/(v T)^2 and k2 = 2/(v T):
    the same decay in time at every speed, so one set of gains serves every rung and every
    speed from 50 to 120 km/h.

    Parameters
    ----------
    path : manoeuvres.paths.Path
    wheelbase : float
        L [m].
    understeer_gradient : float
        K [rad per m/s^2] (the deck's with the tyres' trail,
        `Derived.understeer_gradient_trail`).
    steering_ratio : float
        Hand-wheel per road-wheel angle [-] (`Vehicle.steering_ratio`).
    time_constant : float
        T [s] of the error's decay.
    preview_time : float
        How far ahead the path's curvature is taken [s]: the car's yaw lags its steer by
        about this much.
    integral_time : float
        The lateral error's integral acts as the error after this long [s]: it takes out what
        the feed-forward misses in a long turn (the understeer growing towards the limit).
    max_rate : float
        Hand-wheel rate limit [rad/s] (a driver's hands).
    """

    def __init__(self, path, wheelbase: float, understeer_gradient: float,
                 steering_ratio: float, time_constant: float = 0.5, preview_time: float = 0.2,
                 integral_time: float = 2.0, max_rate: float = math.radians(1000.0)):
        self.path = path
        path.reset()
        self.L = wheelbase
        self.K = understeer_gradient
        self.ratio = steering_ratio
        self.T, self.preview_time = time_constant, preview_time
        self.integral_time = integral_time
        self.error_integral = 0.0
        self.max_rate = max_rate
        self.angle = 0.0
        self.t_last = None
        self.lateral_error = 0.0

    def handwheel(self, t: float, ch: dict) -> float:
        """Hand-wheel angle [rad] for this step from the body channels (x, y, yaw, sideslip, vx)."""
        v = max(abs(ch["vx"]), 5.0)        # below walking pace the gains would run away
        s, e, heading, _ = self.path.nearest(ch["x"], ch["y"])
        self.lateral_error = e
        course = ch["yaw"] + ch["sideslip"] - heading
        course = (course + math.pi) % (2.0 * math.pi) - math.pi
        dt = 0.0 if self.t_last is None else t - self.t_last
        self.t_last = t
        self.error_integral += e * dt
        reach = v * self.T
        kappa = (self.path.curvature_at(s + self.preview_time * v)
                 - (e + self.error_integral / self.integral_time) / reach ** 2
                 - 2.0 * math.sin(course) / reach)
        road = math.atan(self.L * kappa) + self.K * v * v * kappa
        target = road * self.ratio
        if dt <= 0.0:
            self.angle = target
        else:
            step = self.max_rate * dt
            self.angle = min(self.angle + step, max(self.angle - step, target))
        return self.angle


