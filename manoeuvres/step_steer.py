"""Open-loop step steer at constant speed (ISO 7401; the lecture's "control response" test)."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np

from fidelity.constants import G
from manoeuvres.driver import SpeedController, kmh, ramp_step


@dataclass(frozen=True)
class StepSteer:
    """Hand-wheel step at constant speed, held, then returned.

    Parameters
    ----------
    speed_kmh : float
        Speed, held by the speed controller [km/h].
    handwheel_deg : float
        Step amplitude [deg], > 0 left.
    start_s : float
        Time the steer ramp begins [s].
    ramp_s : float
        Ramp duration [s] (ISO 7401: 0.1-0.2 s).
    hold_s : float
        Time at full input [s] (the lecture: 4.5 s).
    end_s : float
        Simulated time [s].
    """

    name = "step_steer"
    speed_kmh: float = 100.0
    handwheel_deg: float = 20.0
    start_s: float = 0.5
    ramp_s: float = 0.15
    hold_s: float = 4.5
    end_s: float = 6.0

    @classmethod
    def from_params(cls, params: dict) -> "StepSteer":
        known = {f.name for f in fields(cls)}
        for key, value in params.items():
            if key not in known:
                raise ValueError(f"step_steer: unknown parameter {key!r}; expected one of "
                                 f"{', '.join(sorted(known))}")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"step_steer: {key}: expected a number, got {value!r}")
        m = cls(**{k: float(v) for k, v in params.items()})
        if m.speed_kmh <= 0 or m.ramp_s <= 0 or m.hold_s <= 0 or m.end_s <= m.start_s + m.ramp_s:
            raise ValueError("step_steer: expected speed_kmh > 0, ramp_s > 0, hold_s > 0 and "
                             "end_s after the ramp")
        return m

    @property
    def params(self) -> dict:
        return asdict(self)

    @property
    def initial_speed(self) -> float:
        return kmh(self.speed_kmh)

    @property
    def end_time(self) -> float:
        return self.end_s

    def mirrored(self) -> "StepSteer":
        return StepSteer(**{**self.params, "handwheel_deg": -self.handwheel_deg})

    def driver(self, vehicle):
        d = vehicle.derived
        radius = vehicle.deck.tyre.unloaded_radius
        speed = SpeedController(d.total_mass, radius)
        target = self.initial_speed
        amplitude = math.radians(self.handwheel_deg)

        def drive(t, ch):
            vehicle.inputs.handwheel = ramp_step(t, self.start_s, self.ramp_s, self.hold_s, amplitude)
            vehicle.inputs.drive_torque = speed.torque(t, target, ch["vx"])
        return drive

    def metrics(self, result, deck=None, derived=None) -> dict:
        """ISO 7401 step-response metrics and the steady state of the hold.

        Parameters
        ----------
        result : fidelity.results.Result
        deck : fidelity.deck.Deck, optional
            Needed for the understeer gradient (steering ratio, wheelbase).
        derived : fidelity.derive.Derived, optional
            Unused here; every manoeuvre's metrics take the same arguments.

        Returns
        -------
        dict
            Metric name (with unit) -> value.
        """
        t = result.time
        r = result["yaw_rate"]
        hw = result["handwheel"]
        amp = math.radians(self.handwheel_deg)
        t_end_hold = self.start_s + self.ramp_s + self.hold_s
        window = (t > t_end_hold - 1.0) & (t <= t_end_hold)
        if window.sum() < 2:
            return {}
        sign = math.copysign(1.0, amp)
        r_ss = float(np.mean(r[window]))
        ay_ss = float(np.mean(result["ay"][window]))
        out = {
            "yaw_rate_ss_deg_s": math.degrees(r_ss),
            "yaw_rate_gain_per_s": r_ss / amp,
            "ay_ss_g": ay_ss / G,
            "roll_ss_deg": math.degrees(float(np.mean(result["roll"][window]))),
            "sideslip_ss_deg": math.degrees(float(np.mean(result["sideslip"][window]))),
            "speed_ss_kmh": 3.6 * float(np.mean(result["vx"][window])),
        }
        # ISO 7401 times are counted from the instant the hand wheel passes half its step.
        half = np.nonzero(np.abs(hw) >= 0.5 * abs(amp))[0]
        t50 = float(t[half[0]]) if len(half) else self.start_s + 0.5 * self.ramp_s
        in_hold = (t >= self.start_s) & (t <= t_end_hold)
        reached = np.nonzero(in_hold & (sign * r >= 0.9 * abs(r_ss)))[0]
        if len(reached):
            out["response_time_s"] = float(t[reached[0]] - t50)
        i_peak = np.argmax(np.where(in_hold, sign * r, -np.inf))
        out["peak_response_time_s"] = float(t[i_peak] - t50)
        out["overshoot_pct"] = 100.0 * (sign * r[i_peak] - abs(r_ss)) / abs(r_ss) if r_ss else 0.0
        if abs(ay_ss) > 1e-3 and deck is not None:
            # Road-wheel angle from the hand wheel; K = (delta - L r / V) / ay (ISO 4138 sense).
            v = float(np.mean(result["vx"][window]))
            delta = amp / deck.steering_ratio
            out["understeer_gradient_deg_per_g"] = math.degrees(
                (delta - deck.wheelbase * r_ss / v) / ay_ss) * G
            out["roll_gradient_deg_per_g"] = out["roll_ss_deg"] / out["ay_ss_g"]
        return out
