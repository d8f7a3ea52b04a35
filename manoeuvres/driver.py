"""Driver parts shared by the manoeuvres: the speed controller and input shapes."""
from __future__ import annotations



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


def ramp_step(t: float, start: float, ramp: float, hold: float, amplitude: float) -> float:
    """A step of `amplitude` reached over `ramp` s from `start`, held `hold` s, ramped back."""
    if t <= start:
        return 0.0
    if t < start + ramp:
        return amplitude * (t - start) / ramp
    end_hold = start + ramp + hold
    if t <= end_hold:
        return amplitude
    if t < end_hold + ramp:
        return amplitude * (1.0 - (t - end_hold) / ramp)
    return 0.0


def kmh(speed_kmh: float) -> float:
    return speed_kmh / 3.6



