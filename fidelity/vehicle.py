"""The `Vehicle` handle: the contract between the rungs (builders) and the runner and driver.

Every builder returns one, whatever it modelled; the runner and the driver use nothing else.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from fidelity.deck import Deck
from fidelity.derive import Derived

WHEELS = ("fl", "fr", "rl", "rr")


@dataclass
class Inputs:
    """Driver inputs for one step."""

    handwheel: float = 0.0      # [rad], > 0 left
    drive_torque: float = 0.0   # [N m] at the transmission part, > 0 forward
    brake_pedal: float = 0.0    # [-], 0..1 of the deck's brake torque per pedal
    brake_scale: dict = field(default_factory=dict)   # per wheel multiplier (ABS), default 1


@dataclass
class Vehicle:
    """What a builder hands back.

    Attributes
    ----------
    rung : str
        Builder name.
    deck : Deck
    derived : Derived
    bChassis : exudyn.ObjectIndex
        The body (sprung mass); its node sits at the sprung CG.
    wheels, tyres : dict
        By wheel name (fl, fr, rl, rr).
    steering : object
        Has ``set(mbs, handwheel)`` and ``lock``/``road_wheel_ratio``.
    driveline : object
        Has ``apply(mbs, torque)`` and ``initial_rates(speed, radius)``.
    brake_capacity : dict
        Brake torque per wheel at full pedal [N m].
    rigid_nodes : list
        Nodes of all rigid bodies (given the initial forward speed).
    notes : list of str
        What this rung leaves out, for the report.
    items : dict
        Rung-specific items a rig may read (e.g. ``coil_overs`` by wheel name).
    step_parts : list
        Parts with an ``apply(mbs)`` to call every step (e.g. damper tables).
    """

    rung: str
    deck: Deck
    derived: Derived
    bChassis: object
    wheels: dict
    tyres: dict
    steering: object
    driveline: object
    brake_capacity: dict
    rigid_nodes: list
    notes: list = field(default_factory=list)
    items: dict = field(default_factory=dict)
    step_parts: list = field(default_factory=list)
    inputs: Inputs = field(default_factory=Inputs)

    def step(self, mbs, step: float):
        """Apply the current inputs and evaluate the tyres for one step of `step` seconds."""
        inputs = self.inputs
        self.steering.set(mbs, inputs.handwheel)
        for part in self.step_parts:
            part.apply(mbs)
        for name in WHEELS:
            self.wheels[name].begin_step()
        for name in WHEELS:
            self.tyres[name].update(mbs, step)
        self.driveline.apply(mbs, inputs.drive_torque, self.wheels)
        pedal = inputs.brake_pedal
        for name in WHEELS:
            if pedal > 0.0:
                scale = inputs.brake_scale.get(name, 1.0)
                self.wheels[name].add_friction_torque(pedal * scale * self.brake_capacity[name], step)
            self.wheels[name].apply(mbs)
