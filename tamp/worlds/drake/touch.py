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

The search (``Toucher.search``) repeats the push at small shifts of the hand along and across
the pads and small turns of the wrist about the cavity's axis, nearest the plan first (a step
along the pads counting least), until one goes in or ``MAX_PUSHES`` were felt. Measured on
held pieces (``SimStation.truth``, by the experimenter): between the shows and the insertion
the piece slides in the fingers, 0 to 2 mm along the pads and 1 to 2 mm along the approach
axis (the world aims at the mean, ``SHOW_TO_INSERT_DRIFT``), and its turn is known to 1 to 3
degrees, while a star's cavity forgives about half a millimetre and 2 degrees; where the
errors add up past the search's reach the insertion fails as a pose miss. Nothing here
reads the simulator's truth: only ``SimStation.arm_positions`` and the robot's own model and
gains.
"""

from __future__ import annotations

import math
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
SEARCH_REACH = (0.003, 0.001)
"""m: the search's step and how far it feels either way along the pads and across them (the
smallest cavity forgives 0.6 mm, so a 0.5 mm step cannot step over the fit)."""
TURN_STEP = math.radians(1.5)
TURN_REACH = math.radians(3.0)
"""rad: the search's turn step about the cavity's axis and how far it turns either way."""
STEP_COST = (1, 2, 2)
"""What a step along the pads, across them and turned counts in the search's distance: the
piece's place along the pads is the least certain (the shows put a trapezoid 1.5 mm off),
across them the fingers centre it and its turn comes from the table view."""
MAX_PUSHES = 40
"""Pushes before the search gives up (a push costs 0.7 s simulated, 0.2 s of CPU): every move
within four cost units of the plan (along the pads to 2 mm), and some of the next."""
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
    turn: float = 0.0
    """rad about the approach axis from the planned insertion pose."""
    across: float = 0.0
    """m across the pads from the planned insertion pose."""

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


Step = tuple[int, int, int]
"""A search move in steps: (along the pads, across them, turned)."""


def _reach() -> Step:
    nx, ny = (round(r / SEARCH_STEP) for r in SEARCH_REACH)
    return nx, ny, round(TURN_REACH / TURN_STEP)


def search_order(centre: Step = (0, 0, 0)) -> list[Step]:
    """Every move within the reaches, nearest ``centre`` first (steps weighted by STEP_COST;
    at equal distance shifts before turns, then a fixed order)."""
    nx, ny, nt = _reach()
    grid = [
        (i, j, k)
        for i in range(-nx, nx + 1)
        for j in range(-ny, ny + 1)
        for k in range(-nt, nt + 1)
    ]

    def key(g: Step) -> tuple[int, int, int, list[int]]:
        d = [a - c for a, c in zip(g, centre, strict=True)]
        cost = sum(w * abs(v) for w, v in zip(STEP_COST, d, strict=True))
        return cost, abs(d[2]), abs(d[1]), [-v for v in d]

    return sorted(grid, key=key)


def as_move(step: Step) -> tuple[float, float, float]:
    """(m along the pads, m across them, rad about the approach axis)."""
    i, j, k = step
    return i * SEARCH_STEP, j * SEARCH_STEP, k * TURN_STEP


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

    def push(self, q_start: Array, shift: float, turn: float = 0.0, across: float = 0.0) -> Push:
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
        return Push(shift, depth, stopped, self.sim.time - t0, turn, across)

    def search(self, q_insert: Array) -> Search:
        """Push at each of the first MAX_PUSHES moves of ``search_order`` until one goes in
        (module docstring). Depth does not guide it: a wedged piece stops at the same depth
        wherever it is off (measured: 4.4 to 4.7 mm over 40 moves of a star)."""
        found = Search()
        q_last: Array | None = None
        for step in search_order()[:MAX_PUSHES]:
            along, across, turn = as_move(step)
            q_start = (
                self.model.nudged(q_insert, (along, across, 0.0), turn=turn)
                if any(step)
                else q_insert
            )
            if q_last is not None:
                self._step(q_last)  # back up to the standoff before moving sideways
                self._step(q_start)
            push = self.push(q_start, along, turn, across)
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
