"""Cost-optimal total-order HTN planner for Unified Planning, registered as ``tamp-htn``.

>>> from tamp.planners.htn_engine import register
>>> register()  # then OneshotPlanner(name="tamp-htn") / AnytimePlanner(name="tamp-htn")
"""

from __future__ import annotations

from unified_planning.environment import Environment, get_environment

ENGINE_NAME = "tamp-htn"


def register(env: Environment | None = None) -> None:
    """Add the engine to ``env``'s factory (the global environment by default); idempotent."""
    env = get_environment(env)
    if ENGINE_NAME not in env.factory.engines:
        env.factory.add_engine(ENGINE_NAME, "tamp.planners.htn_engine.engine", "TampHTN")


__all__ = ["ENGINE_NAME", "register"]
