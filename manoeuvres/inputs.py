"""Hand-wheel input shapes: functions of time [s] returning the hand-wheel angle [rad].

Each is a small callable object, so that a manoeuvre builds its input once and the driver
calls it every step in plain floats.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path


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


@dataclass(frozen=True)
class RampStep:
    """`ramp_step` as an input: amplitude [rad], start, ramp and hold times [s]."""

    amplitude: float
    start: float
    ramp: float
    hold: float = math.inf

    def __call__(self, t: float) -> float:
        return ramp_step(t, self.start, self.ramp, self.hold, self.amplitude)


@dataclass(frozen=True)
class Sine:
    """``amplitude sin(2 pi f (t - start))`` for `cycles` whole periods from `start`, else 0.

    Parameters
    ----------
    amplitude : float
        [rad], > 0 turning left first.
    frequency : float
        [Hz].
    start : float
        [s].
    cycles : float
        Number of periods (inf: for ever).
    """

    amplitude: float
    frequency: float
    start: float = 0.0
    cycles: float = math.inf

    def __call__(self, t: float) -> float:
        tau = t - self.start
        if tau <= 0.0 or tau * self.frequency >= self.cycles:
            return 0.0
        return self.amplitude * math.sin(2.0 * math.pi * self.frequency * tau)


@dataclass(frozen=True)
class SweptSine:
    """A sine of constant amplitude whose frequency rises linearly from `f0` to `f1` [Hz] over
    `duration` [s] from `start` (phase the integral of 2 pi f), zero after it (choose a
    duration that ends on a zero of the sine, as `manoeuvres.sine_sweep` does)."""

    amplitude: float
    f0: float
    f1: float
    duration: float
    start: float = 0.0

    def frequency(self, t: float) -> float:
        """Instantaneous frequency [Hz] at time t."""
        tau = min(max(t - self.start, 0.0), self.duration)
        return self.f0 + (self.f1 - self.f0) * tau / self.duration

    def __call__(self, t: float) -> float:
        tau = t - self.start
        if tau <= 0.0:
            return 0.0
        rate = (self.f1 - self.f0) / self.duration
        if tau > self.duration:
            return 0.0
        phase = 2.0 * math.pi * (self.f0 * tau + 0.5 * rate * tau * tau)
        return self.amplitude * math.sin(phase)


@dataclass(frozen=True)
class SineWithDwell:
    """FMVSS 126 sine with dwell: ``A sin(2 pi f tau)`` to three quarters of a period, held at
    -A for `dwell` s, then the last quarter back to zero (f = 0.7 Hz, dwell 0.5 s)."""

    amplitude: float
    start: float
    frequency: float = 0.7
    dwell: float = 0.5

    @property
    def completion(self) -> float:
        """Completion of steer (COS) [s]: the hand wheel back at zero."""
        return self.start + 1.0 / self.frequency + self.dwell

    def __call__(self, t: float) -> float:
        tau = t - self.start
        three_quarters = 0.75 / self.frequency
        if tau <= 0.0:
            return 0.0
        w = 2.0 * math.pi * self.frequency
        if tau <= three_quarters:
            return self.amplitude * math.sin(w * tau)
        if tau <= three_quarters + self.dwell:
            return -self.amplitude
        tau -= self.dwell
        if tau <= 1.0 / self.frequency:
            return self.amplitude * math.sin(w * tau)
        return 0.0


class Table:
    """A hand-wheel history from a CSV file (header ``time_s,handwheel_deg``), interpolated
    linearly, held at its last value after its end.

    Raises
    ------
    ValueError
        Naming the file and what is wrong (columns, numbers, increasing time).
    """

    def __init__(self, path: str | Path):
        import csv

        path = Path(path)
        try:
            with path.open(newline="") as fh:
                rows = list(csv.reader(fh))
        except OSError as exc:
            raise ValueError(f"{path}: cannot read ({exc.strerror})") from None
        if not rows or [c.strip() for c in rows[0]] != ["time_s", "handwheel_deg"]:
            raise ValueError(f"{path}: expected the header time_s,handwheel_deg")
        times, angles = [], []
        for i, row in enumerate(rows[1:], start=2):
            try:
                t, a = (float(v) for v in row)
            except ValueError:
                raise ValueError(f"{path}: line {i}: expected two numbers, got {row!r}") from None
            if not (math.isfinite(t) and math.isfinite(a)) or (times and t <= times[-1]):
                raise ValueError(f"{path}: line {i}: expected finite numbers and increasing time")
            times.append(t)
            angles.append(math.radians(a))
        if len(times) < 2:
            raise ValueError(f"{path}: expected at least two rows")
        self.times, self.angles = times, angles
        self._i = 0

    def __call__(self, t: float) -> float:
        times, angles = self.times, self.angles
        if t <= times[0]:
            return angles[0]
        if t >= times[-1]:
            return angles[-1]
        i = self._i if times[self._i] <= t else 0       # runs go forward: search from the last
        while times[i + 1] < t:
            i += 1
        self._i = i
        f = (t - times[i]) / (times[i + 1] - times[i])
        return angles[i] + f * (angles[i + 1] - angles[i])
