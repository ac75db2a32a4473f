"""Insertion by touch: a force-limited push along the cavity's axis, judged from the arm's own
joint encoders, and the search along the pads that it guides.

The catcher holds the cavity facing up; the picker's INSERT pose holds the piece's bottom
face ``INSERT_STANDOFF`` (10 mm) above the cavity's flat collar. A push drives the TCP down
its approach axis at ``PUSH_SPEED`` towards ``PUSH_DEPTH`` below the collar, and feels through
its own servo: the joint PD's spring, seen along the axis (``axial_stiffness``), turns the lag
between the commanded and the measured progress (forward kinematics of the measured joints)
into a force. When the lag reaches ``FORCE_LIMIT`` the push stops and holds there, so it never
presses harder than that. The outcome is read from the progress alone:

* **in**: the piece's bottom got ``PASS_DEPTH`` past the collar (through the shell's wall at
  the hole's centre; the push aims at ``PUSH_DEPTH``);
* **jam**: it stopped at the force limit short of that; **partial** when it got
  ``PARTIAL_DEPTH`` past the collar before it stuck (the outline nearly fits the hole, but
  turned or tilted it wedges: the shape is right, the pose is not). Measured in
  bench/results/insertion.md: passes end at 8.8 to 8.9 mm, wedged pieces at 4 to 7.6 mm,
  pieces on the rim within 3 mm.

The search (``search_shifts``) repeats the push at small shifts along the pads, the one
direction in which the fingers do not fix the piece, until one goes in or it has felt
``SEARCH_REACH`` either way. Nothing here reads the simulator's truth: only
``SimStation.arm_positions`` and the robot's own model and gains.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from tamp.arrays import Array
from tamp.motion.model import ArmModel
from tamp.motion.poses import INSERT_STANDOFF
from tamp.sim.simulation import SimStation

PUSH_DEPTH = 0.009
"""m below the collar the push aims the piece's bottom at (the finger tips stay 3 mm above
the collar when it gets there)."""
PASS_DEPTH = 0.008
"""m past the collar that counts as in."""
PARTIAL_DEPTH = 0.002
PUSH_SPEED = 0.08
"""m/s along the axis."""
FORCE_LIMIT = 2.5
"""N: the push presses no harder (five times the piece's weight; the grip holds 20 N). 5 N
squeezed triangles 0.3 mm off the oracle's fit through their holes (bench/results/insertion.md)."""
STALL = 2e-4
"""m: less progress than this in one check (20 ms) is standing still."""
PUSH_SETTLE = 0.06
"""s the push holds at its end before the progress is read."""
SEARCH_STEP = 0.0005
SEARCH_REACH = 0.003
"""m: the search's step along the pads and how far it feels either way (the smallest cavity
forgives 0.6 mm, so a 0.5 mm step cannot step over the fit)."""
PROBE_MOVE_TIME = 0.12
"""s of each short move between probes (back up to the standoff, then along the pads)."""


@dataclass(frozen=True)
class Push:
    """One push as the robot felt it."""

    shift: float
    """m along the pads from the planned insertion pose."""
    depth: float
    """m the piece's bottom got past the collar (negative: it stopped above it)."""
    stopped: bool
    """The force limit stopped it (otherwise it ran to PUSH_DEPTH)."""
    sim_time: float

    @property
    def went_in(self) -> bool:
        return self.depth >= PASS_DEPTH

    @property
    def partial(self) -> bool:
        return not self.went_in and self.depth >= PARTIAL_DEPTH


@dataclass
class Search:
    """The pushes of one insertion, in order; the last one went in if any did."""

    pushes: list[Push] = field(default_factory=list)

    @property
    def went_in(self) -> bool:
        return bool(self.pushes) and self.pushes[-1].went_in

    @property
    def partial(self) -> bool:
        return any(p.partial for p in self.pushes)

    @property
    def jams(self) -> int:
        return sum(not p.went_in for p in self.pushes)

    @property
    def deepest(self) -> float:
        return max((p.depth for p in self.pushes), default=0.0)


def search_shifts() -> list[float]:
    """0, +s, -s, +2s, -2s, ... up to SEARCH_REACH (m along the TCP's x, the pads)."""
    n = round(SEARCH_REACH / SEARCH_STEP)
    return [0.0, *(sign * k * SEARCH_STEP for k in range(1, n + 1) for sign in (1, -1))]


def axial_stiffness(model: ArmModel, gains: Array, q: Array) -> float:
    """N/m: the joint servo's spring seen along the TCP's approach axis at ``q``: for a 1 mm
    shift dq along it, the spring's energy dq' K dq equals k dx^2."""
    dx = 1e-3
    dq = model.nudged(q, (0.0, 0.0, dx)) - q
    return float(dq @ (gains * dq)) / dx**2


class Toucher:
    """Pushes and searches with the picker (module docstring). ``command`` maps planned
    joints to the command that reaches them under load (the world's servo bias)."""

    def __init__(
        self, sim: SimStation, model: ArmModel, arm: str, command: Callable[[Array], Array]
    ) -> None:
        self.sim = sim
        self.model = model
        self.arm = arm
        self.command = command

    def push(self, q_start: Array, shift: float) -> Push:
        """Push from ``q_start`` (the standoff) along the approach axis (module docstring)."""
        t0 = self.sim.time
        travel = INSERT_STANDOFF + PUSH_DEPTH
        q_end = self.model.nudged(q_start, (0.0, 0.0, travel))
        X0 = self.model.tcp_pose(self.sim.arm_positions(self.arm))
        axis = X0.rotation().matrix()[:, 2]
        p0 = np.asarray(X0.translation())
        k = axial_stiffness(self.model, self.sim.arm_stiffness(self.arm), q_start)
        max_lag = FORCE_LIMIT / k
        duration = 1.5 * travel / PUSH_SPEED  # a rest-to-rest cubic peaks at 1.5x its mean
        c0, c1 = self.command(q_start), self.command(q_end)
        move = _rest_to_rest(c0, c1, duration)
        stopped = False
        last = 0.0

        def progress(q: Array) -> float:
            return float((np.asarray(self.model.tcp_pose(q).translation()) - p0) @ axis)

        def guard(q: Array, t: float) -> Array | None:
            # A jam is no progress at the force limit: the servo's lag behind the command
            # (its spring's force) over the limit while the hand stands still. Lag alone
            # also comes from the arm's own inertia as it speeds up.
            nonlocal stopped, last
            done = progress(q)
            moved, last = done - last, done
            wanted = progress(np.asarray(move.value(min(t, duration)))[:, 0] - (c0 - q_start))
            if wanted - done <= max_lag or moved > STALL:
                return None
            stopped = True
            s = min(1.0, (done + max_lag) / travel)
            return np.asarray(c0 + s * (c1 - c0))

        self.sim.follow(self.arm, move, settle=PUSH_SETTLE, until=guard)
        depth = progress(self.sim.arm_positions(self.arm)) - INSERT_STANDOFF
        return Push(shift, depth, stopped, self.sim.time - t0)

    def search(self, q_insert: Array) -> Search:
        """Push at each of ``search_shifts`` until one goes in (module docstring)."""
        found = Search()
        q_last: Array | None = None
        for shift in search_shifts():
            q_start = self.model.nudged(q_insert, (shift, 0.0, 0.0)) if shift else q_insert
            if q_last is not None:
                self._step(q_last)  # back up to the standoff before moving sideways
                self._step(q_start)
            push = self.push(q_start, shift)
            found.pushes.append(push)
            if push.went_in:
                break
            q_last = q_start
        return found

    def back_out(self, q_standoff: Array) -> None:
        self._step(q_standoff)

    def _step(self, q: Array) -> None:
        q_now = self.sim.arm_positions(self.arm)
        move = _rest_to_rest(q_now, self.command(q), PROBE_MOVE_TIME)
        self.sim.follow(self.arm, move, settle=0.0)


def _rest_to_rest(q0: Array, q1: Array, duration: float) -> PiecewisePolynomial:
    zero: Any = np.zeros(len(q0))
    knots: Any = np.column_stack([q0, q1])  # pydrake's stubs mistype a numpy matrix
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        [0.0, duration], knots, zero, zero
    )
