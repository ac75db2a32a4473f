"""What a world reports back: table observations and the outcome of each action."""

from __future__ import annotations

from dataclasses import dataclass

Point = tuple[float, float, float]


@dataclass(frozen=True)
class TableObservation:
    """One look at the table: a noisy 3-D centroid (m) for every blob lying on it."""

    centroids: tuple[tuple[str, Point], ...]


@dataclass(frozen=True)
class Outcome:
    """What came of one executed action.

    ``success``: the action did what it should (the grasp held, the piece fitted);
    ``table``: the observation of observe_table; ``rotation_deg`` and ``similarity``
    (shape id -> value, the held blob's fresh row) come with show_blob; ``answer`` is
    the user's reply to receive_feedback. ``pose_error``: a failed insert met its
    cavity off pose (the shape was right; the position or rotation was not). ``dropped``:
    the held piece is no longer in the hand (the fingers felt it go); it lies on the table
    again and both arms are back at neutral, where the world went to look for it. ``lost``:
    the robot looked for the blob after a miss or a drop and could not find a piece it can
    grasp (not in sight, or grasps keep closing on nothing where it lies): the kit cannot be
    finished, and the episode ends with the message as its failure.

    Diagnostics, which only a world can know because only it holds the truth, and which
    the executive counts but never acts on: ``wrong_answer``, the user named a shape other
    than the true one; ``rotation_miss``, a piece went in with the rotation estimate off
    by more than alpha.
    """

    success: bool
    table: TableObservation | None = None
    rotation_deg: float | None = None
    similarity: tuple[tuple[str, float], ...] = ()
    answer: str | None = None
    message: str = ""
    pose_error: bool = False
    dropped: bool = False
    lost: bool = False
    wrong_answer: bool = False
    rotation_miss: bool = False
