"""The Drake world's own figures for an episode record: where the time went, what happened
physically as the robot sensed it, and each insertion beside what the belief predicted.

``predicted`` is the belief's chance that the insertion succeeds, from the belief just
before it (the executive's belief event): P(M) of the blob being the cavity's shape times
(1 - eps_xyz)(1 - eps_rot); ``sensed_in`` is what the robot felt, ``true_in`` what really
happened (the experimenter's record, ``tamp.worlds.drake.metrics``).
"""

from __future__ import annotations

from typing import Any

from tamp.domain.actions import Insert
from tamp.executive.events import ActionEvent, BeliefEvent, Episode
from tamp.worlds.drake import DrakeWorld


def predicted_insertions(episode: Episode) -> list[float]:
    """The belief's predicted success of each insert action, in order."""
    last: BeliefEvent | None = None
    out = []
    for event in episode.events:
        if isinstance(event, BeliefEvent):
            last = event
        elif isinstance(event, ActionEvent) and isinstance(event.action, Insert):
            if last is None:
                out.append(float("nan"))
                continue
            a = event.action
            blob = last.blobs.get(a.blob)
            p_shape = blob.probability.get(a.shape, 0.0) if blob is not None else 0.0
            out.append(p_shape * (1 - last.eps_xyz) * (1 - last.eps_rot))
    return out


def drake_figures(
    world: DrakeWorld, episode: Episode, wall_s: float, cpu_s: float
) -> dict[str, Any]:
    sim = world.sim.stats
    world.metrics.finish()
    insertions = [r.as_dict() for r in world.metrics.insertions]
    for record, p in zip(insertions, predicted_insertions(episode), strict=False):
        record["predicted"] = round(p, 6)
    return {
        "wall_s": round(wall_s, 3),
        "cpu_s": round(cpu_s, 3),
        "sim_time_s": round(sim.sim_time, 3),
        "sim_wall_s": round(sim.wall_time, 3),
        "sim_cpu_s": round(sim.cpu_time, 3),
        "steps": sim.steps,
        "stats": {k: round(v, 3) for k, v in world.stats.as_dict().items()},
        "insertions": insertions,
        "losses": list(world.metrics.losses),
    }
