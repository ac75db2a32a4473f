"""A world with a clock: the simulated time the event log's belief events are stamped with.

``events.world_clock`` reads a world's optional ``clock()`` (simulated seconds). A world
that keeps time but lacks the method, or a wrapper around one (the progress display of
``tamp run --world drake``), gets it from ``ClockedWorld``.
"""

from __future__ import annotations

from collections.abc import Callable

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.domain.observations import Outcome, TableObservation
from tamp.worlds.base import World


class ClockedWorld:
    """``world`` with a clock: ``clock()`` reads simulated seconds from ``read``."""

    def __init__(self, world: World, read: Callable[[], float]) -> None:
        self.world = world
        self._read = read

    def clock(self) -> float:
        return float(self._read())

    def reset(self) -> Instance:
        return self.world.reset()

    def observe_table(self) -> TableObservation:
        return self.world.observe_table()

    def execute(self, action: Action) -> Outcome:
        return self.world.execute(action)
