"""The held piece in the fingers, action by action: the experimenter's trace of one Drake
episode (``bench/grip_trace.py``).

After every action, where the piece the picker last held truly sits in the TCP frame (along
the pads, across them, along the approach axis; its tilt from the grasp's axis) beside the
finger opening the robot measures. It shows how a grasp that held at the pick degrades: the
piece turns about the squeeze axis during the arm's motions and is pushed along the pads by
the insertion search, until it falls. The truth is read here only, through the fault hook
``DrakeWorld`` calls after each action; nothing of it reaches a decision.
"""

from __future__ import annotations

from dataclasses import dataclass

from tamp.domain.actions import Action
from tamp.executive.events import Episode
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.sim.insertion import tilt_deg
from tamp.worlds.drake import DrakeConfig, DrakeWorld


@dataclass(frozen=True)
class GripSample:
    """The held piece after one action (lengths in mm, angles in degrees)."""

    step: int
    action: str
    held: bool
    """Both pads touch the piece (the simulator's contact truth)."""
    opening_mm: float
    """The finger opening the encoders measure."""
    along_mm: float
    across_mm: float
    depth_mm: float
    """The piece centroid in the TCP frame: along the pads (x), across them (y), below the
    TCP along the approach axis (z)."""
    tilt_deg: float
    """The piece's axis from the TCP's approach axis (0: as grasped flat)."""
    sim_time_s: float

    def cells(self) -> list[str]:
        """The sample as a row of bench/results/grip-trace.md (``CELLS`` its header)."""
        return [
            str(self.step), self.action, "yes" if self.held else "no", f"{self.opening_mm:.2f}",
            f"{self.along_mm:.1f}", f"{self.across_mm:.1f}", f"{self.depth_mm:.1f}",
            f"{self.tilt_deg:.1f}", f"{self.sim_time_s:.1f}",
        ]  # fmt: skip


CELLS = ("step", "action", "held", "opening mm", "along mm", "across mm", "below TCP mm",
         "tilt deg", "sim s")  # fmt: skip


def trace_episode(
    pieces: int, seed: int, executive: ExecutiveConfig | None = None
) -> tuple[list[GripSample], Episode]:
    """Run one seeded Drake episode (tamp-htn on the htn encoding by default) and sample the
    held piece after every action, until the episode ends."""
    samples: list[GripSample] = []
    label: list[str] = []

    def sample(world: DrakeWorld, action: Action, phase: str) -> None:
        if phase != "done":
            return
        truth = world.sim.truth
        held = truth.held_piece()
        if held is not None and (not label or label[-1] != held):
            label.append(held)
        if not label:
            return
        X_TP = world.sim.tcp_pose().inverse().multiply(truth.piece_pose(label[-1]))
        p = 1000 * X_TP.translation()
        cos_tilt = abs(float(X_TP.rotation().matrix()[2, 2]))  # a flipped piece is flat too
        samples.append(
            GripSample(
                step=len(samples) + 1, action=str(action), held=held == label[-1],
                opening_mm=1000 * world.sim.gripper_opening(),
                along_mm=float(p[0]), across_mm=float(p[1]), depth_mm=float(p[2]),
                tilt_deg=tilt_deg(cos_tilt),
                sim_time_s=world.sim.time,
            )
        )  # fmt: skip

    config = executive or ExecutiveConfig(planner="tamp-htn", encoding="htn")
    with DrakeWorld(DrakeConfig(pieces=pieces, seed=seed), fault=sample) as world:
        episode = run_episode(world, config)
    return samples, episode
