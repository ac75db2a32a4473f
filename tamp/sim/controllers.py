"""Joint-level control of the two WAMs: a reference trajectory per arm, tracked either by PD
actuators inside the plant plus an inverse-dynamics feed-forward (``Control.PD``, the
default) or by Drake's ``InverseDynamicsController`` (``Control.INVERSE_DYNAMICS``).

Both need a model of the arm: ``ArmDynamics`` is a continuous plant of one WAM with its end
effector lumped into one rigid body (the gripper with its fingers open, or the sphere), the
same URDF as the station, plus a point mass at the TCP set to what the gripper holds
(``set_payload``), so the feed-forward is exact up to the fingers' travel. Every joint gets
the same closed-loop bandwidth ``BANDWIDTH``: with ``m`` the joint's diagonal mass-matrix
entry at the neutral pose (rotor inertia included), kp = m w^2 (at least
``MIN_STIFFNESS``) and kd = 2 zeta sqrt(kp m) (``Control.PD``: N m/rad; the
inverse-dynamics controller takes the acceleration-level w^2 and 2 zeta w, and its own
copy of the model knows no payload).

Why PD plus feed-forward is the default: the PD actuators are integrated implicitly by the
SAP solver, so they stay stable at a 4 ms step even on the light wrist (joint 7's mass-matrix
entry is 4e-4 kg m^2), while ``InverseDynamicsController`` is an explicit torque law; with the
exact feed-forward both track to a fraction of a milliradian (``bench/results/sim.md``).

A reference is any Drake ``Trajectory`` of 7 rows (a B-spline from trajectory optimisation,
a TOPPRA-retimed path, a PiecewisePolynomial). ``Reference.sample`` turns it into a cubic
Hermite spline through knots every ``KNOT_PERIOD`` s (positions and velocities exact at the
knots) shifted to start at the current simulation time, plus first-order holds of its
accelerations and feed-forward torques, so the sources the plant reads are C++
``TrajectorySource`` systems and no Python runs inside a simulation step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    ModelInstanceIndex,
    MultibodyForces,
    PdControllerGains,
    SpatialInertia,
)
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial, Trajectory

from tamp.arrays import Array, vec
from tamp.errors import TampError
from tamp.sim.models import MODELS_DIR, add_wam, make_parser

ARM_JOINTS = 7
BANDWIDTH = 30.0
"""rad/s: the closed-loop natural frequency of every arm joint."""
DAMPING_RATIO = 1.0
MIN_STIFFNESS = 300.0
"""N m/rad: the least kp of a PD joint. Equal bandwidth alone leaves the wrist (a 0.01 kg m^2
joint) at 9 N m/rad, which an unmodelled load of 0.1 N m bends by 10 mrad."""
TCP_OFFSET = 0.115
"""m beyond the tool plate: where a held payload sits."""
KNOT_PERIOD = 0.01
"""s: a reference is resampled at this spacing (cubic Hermite between knots)."""
GRIPPER_OPEN_FINGERS = (0.035, 0.035)
"""Finger positions at which the gripper is lumped into one body (the neutral opening)."""
END_EFFECTORS = {"gripper": "gripper.urdf", "sphere": "sphere.sdf"}
_END_EFFECTOR_BASE = {"gripper": "gripper_base", "sphere": "sphere"}


class Control(StrEnum):
    """How the arms track their references."""

    PD = "pd"
    """PD actuators in the plant (implicit) plus an inverse-dynamics feed-forward."""
    INVERSE_DYNAMICS = "inverse_dynamics"
    """Drake's InverseDynamicsController (explicit computed torque)."""


class ArmDynamics:
    """A continuous plant of one WAM, base welded at the origin, its end effector lumped."""

    def __init__(self, end_effector: str) -> None:
        if end_effector not in END_EFFECTORS:
            raise TampError(f"unknown end effector {end_effector!r} (known: gripper, sphere)")
        plant = MultibodyPlant(0.0)
        arm = add_wam(plant)
        body = plant.AddRigidBody(f"{end_effector}_lumped", arm, _lumped_inertia(end_effector))
        plant.WeldFrames(plant.GetFrameByName("wam_tool_plate", arm), body.body_frame())
        # A point mass at the TCP whose mass is a parameter: what the gripper holds.
        self._payload = plant.AddRigidBody("payload", arm, SpatialInertia.Zero())
        plant.WeldFrames(
            plant.GetFrameByName("wam_tool_plate", arm),
            self._payload.body_frame(),
            RigidTransform(vec([0.0, 0.0, TCP_OFFSET])),
        )
        plant.Finalize()
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self._forces = MultibodyForces(plant)
        self.set_payload(0.0)

    def set_payload(self, mass: float) -> None:
        """The mass (kg) held at the TCP, for the feed-forward of what follows."""
        self._payload.SetMass(self.context, mass)
        self.payload = mass

    def inverse_dynamics(self, q: Array, v: Array, a: Array) -> Array:
        """Joint torques that give accelerations ``a`` at (q, v) against gravity."""
        self.plant.SetPositions(self.context, vec(q))
        self.plant.SetVelocities(self.context, vec(v))
        self._forces.SetZero()
        self.plant.CalcForceElementsContribution(self.context, self._forces)
        return np.asarray(self.plant.CalcInverseDynamics(self.context, vec(a), self._forces))

    def mass_diagonal(self, q: Array) -> Array:
        self.plant.SetPositions(self.context, vec(q))
        return np.diag(self.plant.CalcMassMatrix(self.context)).copy()


def _lumped_inertia(end_effector: str) -> Any:
    """The end effector's spatial inertia about its base frame (fingers at the neutral
    opening), from its own model file."""
    plant = MultibodyPlant(0.0)
    (instance,) = make_parser(plant).AddModels(MODELS_DIR / END_EFFECTORS[end_effector])
    base = plant.GetFrameByName(_END_EFFECTOR_BASE[end_effector], instance)
    plant.WeldFrames(plant.world_frame(), base, RigidTransform())
    plant.Finalize()
    context = plant.CreateDefaultContext()
    if plant.num_positions() == len(GRIPPER_OPEN_FINGERS):
        plant.SetPositions(context, vec(GRIPPER_OPEN_FINGERS))
    return plant.CalcSpatialInertia(context, base, plant.GetBodyIndices(instance))


@dataclass(frozen=True)
class Gains:
    """Per-joint gains: kp, kd (PD: torque per rad and per rad/s; IDC: per unit mass)."""

    kp: tuple[float, ...]
    kd: tuple[float, ...]


def arm_gains(model: ArmDynamics, q_nominal: Array, control: Control) -> Gains:
    """Equal bandwidth on every joint (module docstring)."""
    w, z = BANDWIDTH, DAMPING_RATIO
    if control is Control.INVERSE_DYNAMICS:
        return Gains((w * w,) * ARM_JOINTS, (2 * z * w,) * ARM_JOINTS)
    m = model.mass_diagonal(q_nominal)
    kp = np.maximum(m * w * w, MIN_STIFFNESS)
    kd = 2 * z * np.sqrt(kp * m)
    return Gains(tuple(float(x) for x in kp), tuple(float(x) for x in kd))


def set_pd_gains(plant: MultibodyPlant, arm: ModelInstanceIndex, gains: Gains) -> None:
    """Make the arm's actuators PD-controlled (call before the plant is finalised)."""
    for j in range(ARM_JOINTS):
        actuator = plant.GetJointActuatorByName(f"wam_m{j + 1}", arm)
        actuator.set_controller_gains(PdControllerGains(p=gains.kp[j], d=gains.kd[j]))


@dataclass(frozen=True)
class Reference:
    """A trajectory resampled for the sources (module docstring), on simulation time."""

    position: PiecewisePolynomial
    acceleration: PiecewisePolynomial
    torque: PiecewisePolynomial
    start_time: float
    end_time: float

    @staticmethod
    def sample(trajectory: Trajectory, model: ArmDynamics, start_time: float) -> Reference:
        if trajectory.rows() != ARM_JOINTS or trajectory.cols() != 1:
            raise TampError(
                f"an arm trajectory must have {ARM_JOINTS} rows and 1 column, got "
                f"{trajectory.rows()} x {trajectory.cols()}"
            )
        t0, t1 = trajectory.start_time(), trajectory.end_time()
        if not (math.isfinite(t0) and math.isfinite(t1)) or t1 < t0:
            raise TampError(f"an arm trajectory needs a finite time span, got [{t0}, {t1}]")
        n = max(2, math.ceil((t1 - t0) / KNOT_PERIOD) + 1)
        ts = np.linspace(t0, t1, n)
        q = np.column_stack([trajectory.value(t)[:, 0] for t in ts])
        if t1 - t0 < 1e-9:
            v, a = np.zeros_like(q), np.zeros_like(q)
            ts = np.array([t0, t0 + KNOT_PERIOD])
        else:
            v = np.column_stack([trajectory.EvalDerivative(t, 1)[:, 0] for t in ts])
            a = np.column_stack([trajectory.EvalDerivative(t, 2)[:, 0] for t in ts])
        tau = np.column_stack(
            [model.inverse_dynamics(q[:, k], v[:, k], a[:, k]) for k in range(len(ts))]
        )
        times = ts - ts[0] + start_time
        # One more knot at rest: beyond the end the sources hold their last value, which
        # must be the standstill (gravity) torque, not the trajectory's final acceleration.
        rest = np.append(times, times[-1] + KNOT_PERIOD)
        still = model.inverse_dynamics(q[:, -1], np.zeros(ARM_JOINTS), np.zeros(ARM_JOINTS))
        return Reference(
            position=PiecewisePolynomial.CubicHermite(times, q, v),
            acceleration=PiecewisePolynomial.FirstOrderHold(
                rest, np.column_stack([a, np.zeros(ARM_JOINTS)])
            ),
            torque=PiecewisePolynomial.FirstOrderHold(rest, np.column_stack([tau, still])),
            start_time=start_time,
            end_time=float(times[-1]),
        )

    @staticmethod
    def hold(q: Array, model: ArmDynamics, start_time: float) -> Reference:
        """Stand still at ``q`` from ``start_time`` on."""
        still = PiecewisePolynomial.ZeroOrderHold(
            vec([start_time, start_time + KNOT_PERIOD]), np.column_stack([q, q])
        )
        return Reference.sample(still, model, start_time)

    def desired(self, t: float) -> Array:
        """The reference position at simulation time ``t`` (held beyond the end)."""
        return np.asarray(self.position.value(min(max(t, self.start_time), self.end_time)))[:, 0]


class ArmController:
    """The sources (and, for ``Control.INVERSE_DYNAMICS``, the controller) that drive one
    arm of a plant in a builder. ``command`` swaps the reference in a running simulation."""

    def __init__(
        self,
        builder: DiagramBuilder,
        plant: MultibodyPlant,
        arm: ModelInstanceIndex,
        model: ArmDynamics,
        control: Control,
        gains: Gains,
        q0: Array,
    ) -> None:
        self.model = model
        self.control = control
        self.reference = Reference.hold(q0, model, 0.0)
        self._state = TrajectorySource(
            self.reference.position, output_derivative_order=1,
            zero_derivatives_beyond_limits=True,
        )  # fmt: skip
        builder.AddSystem(self._state)
        name = plant.GetModelInstanceName(arm)
        self._state.set_name(f"{name}_reference")
        if control is Control.PD:
            self._feed = TrajectorySource(self.reference.torque)
            builder.AddSystem(self._feed)
            builder.Connect(self._state.get_output_port(), plant.get_desired_state_input_port(arm))
            builder.Connect(self._feed.get_output_port(), plant.get_actuation_input_port(arm))
        else:
            self._feed = TrajectorySource(self.reference.acceleration)
            builder.AddSystem(self._feed)
            idc = InverseDynamicsController(
                model.plant, vec(gains.kp), vec(np.zeros(ARM_JOINTS)), vec(gains.kd),
                has_reference_acceleration=True,
            )  # fmt: skip
            builder.AddSystem(idc)
            idc.set_name(f"{name}_inverse_dynamics")
            builder.Connect(plant.get_state_output_port(arm), idc.get_input_port_estimated_state())
            builder.Connect(self._state.get_output_port(), idc.get_input_port_desired_state())
            builder.Connect(self._feed.get_output_port(), idc.get_input_port_desired_acceleration())
            builder.Connect(idc.get_output_port_control(), plant.get_actuation_input_port(arm))
        self._feed.set_name(f"{name}_feed_forward")

    def command(self, reference: Reference) -> None:
        """Track ``reference`` from now on (the simulator keeps running)."""
        self.reference = reference
        self._state.UpdateTrajectory(reference.position)
        feed = reference.torque if self.control is Control.PD else reference.acceleration
        self._feed.UpdateTrajectory(feed)
