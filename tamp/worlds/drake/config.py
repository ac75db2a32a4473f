"""How a Drake world is built: the task, its seeded table layout, the user, the sensor, the
simulation and the disturbances; and the figures an episode reports."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tamp.domain.params import Params
from tamp.domain.shapes import SHAPES, get_shape
from tamp.errors import TampError
from tamp.motion.cache import DEFAULT_CACHE_DIR
from tamp.perception.camera import KinectNoise
from tamp.sim.scenario import PiecePose
from tamp.worlds.disturbances import Disturbances

LAYOUT_XS = (0.70, 0.85)
LAYOUT_YS = (-0.20, -0.05, 0.10, 0.25, 0.40)
"""The table slots (m): two rows of five inside the picker's top-down reach, as the default
scenario's; a seeded episode puts its pieces on seeded slots with a seeded jitter and yaw."""
LAYOUT_JITTER = 0.015


@dataclass(frozen=True)
class DrakeConfig:
    """How a Drake world is built: the task (``pieces`` of the kit, laid out by ``seed``),
    the user, the sensor, the simulation and the disturbances."""

    pieces: int = 10
    seed: int = 0
    wrong_answer_rate: float = 0.0
    frames: int = 3
    """Noisy Kinect frames per look (the perception's temporal window)."""
    noise: KinectNoise = field(default_factory=KinectNoise)
    time_step: float = 0.004
    motion_budget_s: float = 10.0
    cache_dir: Path | None = DEFAULT_CACHE_DIR
    meshcat: bool = False
    """Serve Drake's Meshcat live on localhost."""
    record: Path | None = None
    """Write the self-contained HTML replay of the episode here (at ``close``)."""
    realtime_rate: float = 0.0
    params: Params = field(default_factory=Params)
    disturbances: Disturbances = field(default_factory=Disturbances)

    def __post_init__(self) -> None:
        if not 1 <= self.pieces <= len(SHAPES):
            raise TampError(f"pieces must lie in 1..{len(SHAPES)}, got {self.pieces}")
        if not 0.0 <= self.wrong_answer_rate <= 1.0:
            raise TampError(f"wrong_answer_rate must lie in [0, 1], got {self.wrong_answer_rate}")
        if self.frames < 1:
            raise TampError(f"frames must be >= 1, got {self.frames}")


@dataclass
class DrakeStats:
    """Where the world's wall time went, and what happened physically, as the robot sensed
    it (the ``true_*`` figures come from the simulator's truth, for the report only)."""

    motion_s: float = 0.0
    perception_s: float = 0.0
    render_s: float = 0.0
    motions: int = 0
    motion_failures: int = 0
    grasp_failures: int = 0
    slips: int = 0
    """Grasps that held at the close and were empty after the lift (the fingers closed on)."""
    shifts_in_hand: int = 0
    """Times the fingers closed on by ``SLIP_CLOSE`` with the piece still between them."""
    insertions: int = 0
    insert_failures: int = 0
    jams: int = 0
    """Pushes that stopped at the force limit (a search probe each)."""
    search_steps: int = 0
    drops: int = 0
    """Pieces the robot lost from the hand (sensed by the finger opening)."""
    set_downs: int = 0
    """Pieces put back on the table after a partial jam, to be grasped again."""
    lost: int = 0
    """Pieces given up: not in sight after a miss or a drop, or missed again and again."""
    disturbances: int = 0
    diverged: int = 0
    """1 when the physics diverged (``DivergedError``) and ended the episode."""
    actions: int = 0
    true_wrong_insertions: int = 0
    """Pieces that went into another shape's cavity (truth, for the report)."""

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in vars(self).items()}


def kit_and_layout(pieces: int, seed: int) -> tuple[tuple[str, ...], tuple[PiecePose, ...]]:
    """The kit (shape ids, in the contract's order) and its seeded table layout."""
    rng = np.random.default_rng(seed)
    ids = [s.id for s in SHAPES]
    chosen = sorted(rng.choice(len(ids), size=pieces, replace=False))
    kit = tuple(ids[i] for i in chosen)
    slots = [(x, y) for x in LAYOUT_XS for y in LAYOUT_YS]
    order = rng.permutation(len(slots))[:pieces]
    layout = []
    for shape, slot in zip(rng.permutation(np.array(kit)), order, strict=True):
        x, y = slots[int(slot)]
        dx, dy = rng.uniform(-LAYOUT_JITTER, LAYOUT_JITTER, 2)
        yaw = float(rng.uniform(0.0, get_shape(str(shape)).period_deg))
        layout.append(PiecePose(str(shape), round(x + dx, 4), round(y + dy, 4), round(yaw, 2)))
    return kit, tuple(layout)
