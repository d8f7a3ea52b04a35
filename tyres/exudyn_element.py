"""A wheel and its Fiala tyre in an Exudyn system.

How the tyre enters the equations (measured choices; figures in benchmarks/ and the issue notes):

* A wheel is its carrier body (knuckle, axle or upright, which carries the wheel's mass and
  transverse inertia) plus a one-coordinate spin node with the wheel's spin inertia; the
  gyroscopic moment of the spin is applied to the carrier. The spin node makes drive and brake
  couplers plain coordinate constraints and keeps spinning rigid bodies (and the numerical
  damping they need) out of the system; in a prototype it ran 1.6 times faster than a wheel
  body on a revolute joint (76x against 47x real time, car without tyre arithmetic).
* Tyre forces are evaluated once per step, before it (pre-step function), in plain floats, and
  applied as loads: cheap, and accurate for the heavy body degrees of freedom.
* Two couplings are too stiff for that. The wheel spin (dFx/domega = Cs r^2 / |vx|, large at
  low speed and when a brake locks) and the radial load on a light unsprung mass. Each goes
  into the solver as its linearisation, a spring-damper to ground that Newton treats
  implicitly, with what it applies at the step's start taken off the explicit load, so the
  total is the tyre's force to first order at the step's end. The slopes are re-set only when
  they drift (any slope is consistent), which keeps the Jacobian valid between steps.
  benchmarks/bench_tyre_element.py shows the fully explicit alternative failing at 3 m/s and
  never stopping a braked wheel, at a 5 ms step.
"""
from __future__ import annotations

import math

import exudyn as exu
from exudyn.itemInterface import (LoadCoordinate, LoadForceVector, LoadTorqueVector,
                                  MarkerBodyRigid, MarkerNodeCoordinate, Node1D,
                                  NodePointGround, ObjectConnectorCartesianSpringDamper,
                                  ObjectConnectorCoordinateSpringDamper, ObjectRotationalMass1D,
                                  MarkerNodePosition,
                                  VObjectConnectorCartesianSpringDamper,
                                  VObjectConnectorCoordinateSpringDamper)

from tyres.contact import (LOW_SPEED, FlatRoad, Road, contact_kinematics, normal_load,
                           rolling_resistance_moment, wheel_wrench)
from tyres.fiala import FialaParameters, fiala_point
from tyres.transient import relax

_OUT = exu.OutputVariableType


def _matvec(a, v):
    return (a[0] * v[0] + a[1] * v[1] + a[2] * v[2],
            a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
            a[6] * v[0] + a[7] * v[1] + a[8] * v[2])


class Wheel:
    """A wheel: a spin coordinate on a carrier body, with the loads the step function sets.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        System to add the wheel's node, markers and loads to.
    carrier : exudyn.ObjectIndex
        Rigid body that carries the wheel (its mass includes the wheel's).
    local_position : sequence of 3 float
        Wheel centre in the carrier's body frame [m].
    local_axis : sequence of 3 float
        Unit spin axis in the carrier's body frame, pointing to the vehicle's left.
    spin_inertia : float
        Polar moment of inertia of wheel and tyre about the spin axis [kg m^2].
    design_centre : sequence of 3 float
        Global wheel centre in the reference configuration [m].
    implicit : bool
        Treat the spin's linearised torque implicitly (default). False applies all torques
        explicitly, lagging one step, as a plain pre-step tyre does: kept to measure the
        difference (benchmarks/bench_tyre_element.py), unstable at low speed.
    name : str
        Label used in item names and messages.

    Notes
    -----
    Each step, contributors (tyre, brake) add to ``force``, ``torque`` (on the carrier, global
    frame), ``spin_torque`` [N m] and ``spin_damping`` [N m s/rad] after `begin_step`; the tyre
    sets ``spin_drift`` [rad/s], the change of spin rate over the step at which its slip would
    stay constant. `apply` hands them to Exudyn: the spin torque over the step is
    spin_torque - c_a (omega_end - omega - spin_drift), c_a the applied damping.
    """

    def __init__(self, mbs, carrier, local_position, local_axis, spin_inertia: float,
                 design_centre, name: str = "", implicit: bool = True):
        if spin_inertia <= 0.0:
            raise ValueError(f"wheel {name}: spin inertia must be positive, got {spin_inertia}")
        self.name = name
        self.carrier = carrier
        self.local_position = [float(v) for v in local_position]
        self.local_axis = [float(v) for v in local_axis]
        self.spin_inertia = float(spin_inertia)
        self.design_centre = tuple(float(v) for v in design_centre)
        self.implicit = implicit
        self.nSpin = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                        initialVelocities=[0.0], name=f"spin_{name}"))
        mbs.AddObject(ObjectRotationalMass1D(inertia=self.spin_inertia, nodeNumber=self.nSpin,
                                             name=f"wheel_{name}"))
        self.mCentre = mbs.AddMarker(MarkerBodyRigid(bodyNumber=carrier,
                                                     localPosition=self.local_position))
        self.mSpin = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=self.nSpin, coordinate=0))
        nGround = mbs.AddNode(NodePointGround())
        mGround = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nGround, coordinate=0))
        self.lForce = mbs.AddLoad(LoadForceVector(markerNumber=self.mCentre, loadVector=[0.0] * 3))
        self.lTorque = mbs.AddLoad(LoadTorqueVector(markerNumber=self.mCentre, loadVector=[0.0] * 3))
        self.lSpin = mbs.AddLoad(LoadCoordinate(markerNumber=self.mSpin, load=0.0))
        self.oSpinDamper = mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[mGround, self.mSpin], stiffness=0.0, damping=0.0,
            visualization=VObjectConnectorCoordinateSpringDamper(show=False)))
        self.begin_step()
        self._applied_damping = 0.0
        self.spin_rate_rel = 0.0
        self.spin_axis = tuple(self.local_axis)

    def read(self, mbs):
        """Kinematics at the start of the step.

        Returns
        -------
        centre, velocity, omega_wheel, spin_axis, omega_carrier : tuple of 3 float
            Global wheel centre [m], its velocity [m/s], angular velocity of the wheel including
            spin and of the carrier [rad/s], and the global unit spin axis.
        """
        b = self.carrier
        lp = self.local_position
        # Plain floats from here on: numpy scalars make the arithmetic below several times slower.
        centre = mbs.GetObjectOutputBody(b, _OUT.Position, lp).tolist()
        velocity = mbs.GetObjectOutputBody(b, _OUT.Velocity, lp).tolist()
        rot = mbs.GetObjectOutputBody(b, _OUT.RotationMatrix, lp).tolist()
        w = mbs.GetObjectOutputBody(b, _OUT.AngularVelocity, lp).tolist()
        s = _matvec(rot, self.local_axis)
        self.spin_axis = s
        rate = float(mbs.GetNodeOutput(self.nSpin, _OUT.Coordinates_t))   # a float for Node1D
        self.spin_rate_rel = rate
        omega_wheel = (w[0] + rate * s[0], w[1] + rate * s[1], w[2] + rate * s[2])
        return centre, velocity, omega_wheel, s, w

    def begin_step(self):
        """Clear this step's contributions."""
        self.force = [0.0, 0.0, 0.0]
        self.torque = [0.0, 0.0, 0.0]
        self.spin_torque = 0.0
        self.spin_damping = 0.0
        self.spin_drift = 0.0

    def apply(self, mbs):
        """Hand this step's contributions to Exudyn."""
        mbs.SetLoadParameter(self.lForce, "loadVector", self.force)
        mbs.SetLoadParameter(self.lTorque, "loadVector", self.torque)
        # The applied damping c_a need not equal the linearisation c: the explicit part is
        # corrected so that the torque over the step is T - c_a (omega_end - omega - drift),
        # exact in steady acceleration for any c_a, stable for c_a > c / 2. Keeping c_a fixed
        # keeps the solver's Jacobian valid (modified Newton then needs 1-2 iterations).
        c = self.spin_damping if self.implicit else 0.0
        c0 = self._applied_damping
        if c > 1.25 * c0 or c < 0.5 * c0:
            mbs.SetObjectParameter(self.oSpinDamper, "damping", c)
            self._applied_damping = c0 = c
        mbs.SetLoadParameter(self.lSpin, "load",
                             self.spin_torque + c0 * (self.spin_rate_rel + self.spin_drift))

    def add_friction_torque(self, capacity: float, step: float, lock_rate: float = 0.1):
        """Add a friction torque (a brake) between the wheel and its carrier for this step.

        Call it after the tyre's `FialaTyre.update`, so that the tyre's torque is known.

        Parameters
        ----------
        capacity : float
            Torque the friction can transmit [N m], >= 0.
        step : float
            Time step [s].
        lock_rate : float
            Relative spin rate [rad/s] per `capacity` of the stiff damper that holds a locked
            wheel.

        Notes
        -----
        A brake can stop the wheel within one step (3 kN m on 1 kg m^2 is 15 rad/s per 5 ms), so
        whether it sticks is decided on the rate the wheel would reach in this step without it:
        if the capacity can hold that, the wheel is locked by a stiff implicit damper; otherwise
        the full capacity acts against the direction of that rate, which cannot overshoot zero.
        """
        if capacity <= 0.0:
            return
        j = self.spin_inertia
        rate = self.spin_rate_rel
        free_rate = (j * rate + step * self.spin_torque) / (j + step * self.spin_damping)
        if abs(free_rate) * (j + step * self.spin_damping) <= capacity * step:
            damping = capacity / lock_rate
            torque = -damping * rate
            self.spin_damping += damping
        else:
            torque = -math.copysign(capacity, free_rate)
        self.spin_torque += torque
        # The reaction acts on the carrier about the spin axis.
        s = self.spin_axis
        self.torque[0] -= torque * s[0]
        self.torque[1] -= torque * s[1]
        self.torque[2] -= torque * s[2]

    def hold_spin(self, mbs, stiffness: float):
        """Tie the spin coordinate to ground by a torsional spring [N m/rad] (static solve) or free it (0)."""
        mbs.SetObjectParameter(self.oSpinDamper, "stiffness", float(stiffness))

    def set_spin_rate(self, mbs, rate: float):
        """Set the initial spin rate relative to the carrier [rad/s] (before assembly)."""
        mbs.SetNodeParameter(self.nSpin, "initialVelocities", [float(rate)])

    def put_spin_rate(self, mbs, velocities, rate: float):
        """Write the spin rate relative to the carrier [rad/s] into an assembled system's ODE2
        `velocities` (a start state the caller then sets)."""
        velocities[mbs.GetNodeODE2Index(self.nSpin)] = rate

    def centre(self, mbs) -> list:
        """Global wheel centre [m] at the current configuration."""
        return mbs.GetObjectOutputBody(self.carrier, _OUT.Position, self.local_position,
                                       configuration=exu.ConfigurationType.Current).tolist()


class FialaTyre:
    """A Fiala tyre on a `Wheel`, evaluated once per step.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        System the wheel belongs to.
    wheel : Wheel
        The wheel the tyre is mounted on.
    params : FialaParameters
        The tyre.
    road : Road
        Road under the tyre (height and friction by position).
    transient : bool
        Use first-order slip states with the relaxation lengths instead of steady-state slip.
    implicit : bool
        Treat the radial load's linearisation implicitly (default); False applies it
        explicitly, lagging one step (for comparison only).

    Notes
    -----
    After each `update` the attributes ``fx, fy, fz, mz, kappa, alpha, inclination`` hold the
    values applied in that step (for output channels).
    """

    def __init__(self, mbs, wheel: Wheel, params: FialaParameters, road: Road | None = None,
                 transient: bool = False, implicit: bool = True):
        self.wheel = wheel
        self.params = params
        self.road = road if road is not None else FlatRoad()
        self.transient = transient and params.relaxation_length_x > 0 and params.relaxation_length_y > 0
        self.kappa_state = 0.0
        self.alpha_state = 0.0
        self.fx = self.fy = self.fz = self.mz = 0.0
        self.kappa = self.alpha = self.inclination = 0.0
        self.loaded_radius = params.unloaded_radius
        # Radial load is stiff on light unsprung masses: its linearisation goes into the solver
        # as a spring-damper to ground (see module notes).
        self.implicit = implicit
        self.oRadial = self._add_radial_spring(mbs)
        self._vx_last = None
        self._radial = (0.0, 0.0)

    def update(self, mbs, step: float):
        """Evaluate the tyre at the start of a step of `step` seconds and add its wrench to the wheel."""
        p = self.params
        wheel = self.wheel
        centre, velocity, omega, s, omega_carrier = wheel.read(mbs)
        road = self.road
        state = contact_kinematics(centre, velocity, omega, s, p.unloaded_radius,
                                   road.height(centre[0], centre[1]))
        self.inclination = state.inclination
        spin = state.spin_rate
        # Gyroscopic reaction of the spinning wheel on its carrier: -J w (Omega x s).
        jw = wheel.spin_inertia * spin
        gyro = (-jw * (omega_carrier[1] * s[2] - omega_carrier[2] * s[1]),
                -jw * (omega_carrier[2] * s[0] - omega_carrier[0] * s[2]),
                -jw * (omega_carrier[0] * s[1] - omega_carrier[1] * s[0]))
        t = wheel.torque
        t[0] += gyro[0]
        t[1] += gyro[1]
        t[2] += gyro[2]
        if not state.in_contact:
            self._set_radial(mbs, 0.0, 0.0)
            self.fx = self.fy = self.fz = self.mz = 0.0
            self.kappa = self.alpha = 0.0
            self.kappa_state = 0.0
            self.alpha_state = 0.0
            self.loaded_radius = p.unloaded_radius
            return
        fz = normal_load(state, p.vertical_stiffness, p.vertical_damping)
        height = centre[2] - self._road_z
        if fz > 0.0 and self.implicit:
            # d(Fz)/dz = -kz / cos, d(Fz)/d(vz) = -cz / cos (cos of the radius from vertical).
            inv_cos = state.loaded_radius / height
            self._set_radial(mbs, p.vertical_stiffness * inv_cos, p.vertical_damping * inv_cos)
        else:
            self._set_radial(mbs, 0.0, 0.0)
        # What the radial spring-damper already applies at this state is taken off the load.
        k_lin, c_lin = self._radial
        fz_nz = k_lin * (height - self._radial_offset) + c_lin * velocity[2]
        r = state.loaded_radius
        speed = abs(state.vx)
        # The spin's implicit damper sees the end of the step; so must its slip: the body's
        # speed change over the step is taken from the last one (heavy, smooth), which keeps
        # wheel and body on the same slip in steady acceleration.
        dvx = state.vx - self._vx_last if self._vx_last is not None else 0.0
        self._vx_last = state.vx
        if self.transient:
            p_x, p_y = p.relaxation_length_x, p.relaxation_length_y
            self.kappa_state, gain = relax(self.kappa_state, spin * r - state.vx, speed, p_x, step)
            kappa, dkappa_domega = self.kappa_state, r * gain
            tan_alpha, _ = relax(math.tan(self.alpha_state), state.vy, speed, p_y, step)
            alpha = self.alpha_state = math.atan(tan_alpha)
        else:
            kappa, alpha = state.kappa, state.alpha
            dkappa_domega = r / max(speed, LOW_SPEED)
        mu = road.mu(state.point[0], state.point[1])
        fx, fy, mz, dfx = fiala_point(p, fz, kappa, alpha, mu)
        my = rolling_resistance_moment(state, p.rolling_resistance, fz)
        force, moment = wheel_wrench(state, centre, s, fx, fy, fz, mz, my)
        # The moment's spin component drives the spin node; the rest is borne by the carrier.
        m_spin = moment[0] * s[0] + moment[1] * s[1] + moment[2] * s[2]
        f = wheel.force
        f[0] += force[0]
        f[1] += force[1]
        f[2] += force[2] + fz_nz
        t[0] += moment[0] - m_spin * s[0]
        t[1] += moment[1] - m_spin * s[1]
        t[2] += moment[2] - m_spin * s[2]
        # d(m_spin)/d(omega) = -r dFx/dkappa dkappa/domega = -c, plus the rolling resistance fade.
        c = r * dfx * dkappa_domega
        wheel.spin_torque += m_spin
        # The spin change that keeps the slip constant while the body's speed changes by dvx:
        # omega r = (1 + kappa) vx, so (1 + kappa) dvx / r (nothing for a locked wheel; at
        # walking pace, where slip is taken against LOW_SPEED, the rolling wheel's dvx / r).
        wheel.spin_drift = (1.0 + kappa) * dvx / r if speed >= LOW_SPEED else dvx / r
        if abs(spin * r) < LOW_SPEED:
            c += p.rolling_resistance * fz * r / LOW_SPEED
        wheel.spin_damping += c
        self.fx, self.fy, self.fz, self.mz = fx, fy, fz, mz
        self.kappa, self.alpha = kappa, alpha
        self.loaded_radius = r

    def static_support(self, mbs, active: bool):
        """Make the radial spring stand in for the whole tyre in a static solve, or hand it back.

        Active, the spring gives the tyre's radial load kz (R0 - z / cos(inclination)) at the
        design inclination, with stiff horizontal terms that hold the contact point in place, so
        ``SolveStatic`` finds the equilibrium on the tyres without the step function. Inactive,
        `update` sets it to the linearisation of the radial load.
        """
        if active:
            sz = self.wheel.local_axis[2]
            cos = math.sqrt(max(1e-12, 1.0 - sz * sz))
            k = self.params.vertical_stiffness / cos
            mbs.SetObjectParameter(self.oRadial, "stiffness", [10.0 * k, 10.0 * k, k])
            mbs.SetObjectParameter(self.oRadial, "damping", [0.0, 0.0, 0.0])
            mbs.SetObjectParameter(self.oRadial, "offset", [0.0, 0.0, self.params.unloaded_radius * cos])
        else:
            mbs.SetObjectParameter(self.oRadial, "stiffness", [0.0, 0.0, 0.0])
            mbs.SetObjectParameter(self.oRadial, "offset", [0.0, 0.0, self._radial_offset])
        self._radial = (0.0, 0.0)

    def rolling_radius(self, mbs) -> float:
        """Radius the wheel rolls on without slip at its current height [m] (the loaded
        radius, the unloaded one off the ground)."""
        x, y, z = self.wheel.centre(mbs)
        return min(self.params.unloaded_radius, z - self.road.height(x, y))

    @property
    def road_height(self) -> float:
        """Height of the road under the wheel's design position [m]."""
        return self._road_z

    def stand_on_pad(self, mbs, stiffness: float):
        """Replace the tyre by a vertical pad spring of `stiffness` [N/m] under the wheel centre,
        free sideways so that the contact patch can scrub (a K&C rig's wheel pad)."""
        mbs.SetObjectParameter(self.oRadial, "stiffness", [0.0, 0.0, float(stiffness)])
        mbs.SetObjectParameter(self.oRadial, "damping", [0.0, 0.0, 0.0])

    def set_pad(self, mbs, lift: float):
        """Raise the pad so that the wheel centre sits `lift` [m] above its design height."""
        z = self.wheel.design_centre[2] + lift - self._road_z
        mbs.SetObjectParameter(self.oRadial, "offset", [0.0, 0.0, z])

    def pad_load(self, mbs) -> float:
        """Vertical load the pad carries [N], > 0 pushing the wheel up."""
        return -float(mbs.GetObjectOutput(self.oRadial, _OUT.Force)[2])

    def _add_radial_spring(self, mbs):
        x, y, z = self.wheel.design_centre
        self._road_z = self.road.height(x, y)
        self._radial_offset = z - self._road_z
        nGround = mbs.AddNode(NodePointGround(referenceCoordinates=[x, y, self._road_z]))
        mGround = mbs.AddMarker(MarkerNodePosition(nodeNumber=nGround))
        return mbs.AddObject(ObjectConnectorCartesianSpringDamper(
            markerNumbers=[mGround, self.wheel.mCentre], stiffness=[0.0] * 3,
            damping=[0.0] * 3, offset=[0.0, 0.0, self._radial_offset],
            visualization=VObjectConnectorCartesianSpringDamper(show=False)))

    def _set_radial(self, mbs, stiffness, damping):
        """Slopes of the radial spring-damper; re-set only when they move by more than 10 %.

        Any slopes are consistent (what the connector applies at the step's start is taken off
        the explicit load); they only decide how implicitly the radial load is integrated.
        """
        k0, c0 = self._radial
        if (abs(stiffness - k0) > 0.1 * k0 or abs(damping - c0) > 0.1 * c0
                or (stiffness == 0.0) != (k0 == 0.0)):
            mbs.SetObjectParameter(self.oRadial, "stiffness", [0.0, 0.0, stiffness])
            mbs.SetObjectParameter(self.oRadial, "damping", [0.0, 0.0, damping])
            self._radial = (stiffness, damping)
