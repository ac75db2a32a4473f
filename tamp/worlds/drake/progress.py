"""A Drake world that moves a progress bar on every action."""

from __future__ import annotations

from typing import Protocol

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.domain.observations import Outcome, TableObservation
from tamp.worlds.drake.world import DrakeWorld


class _Bar(Protocol):
    def update(self, n: int = 1) -> object: ...

    def set_postfix_str(self, s: str = "", refresh: bool = True) -> object: ...


class ProgressWorld:
    """A Drake world that moves a progress bar (tqdm's interface) on every action: actions
    done, the action under way, simulated time."""

    def __init__(self, world: DrakeWorld, bar: _Bar) -> None:
        self.world = world
        self.bar = bar

    def reset(self) -> Instance:
        return self.world.reset()

    def observe_table(self) -> TableObservation:
        return self.world.observe_table()

    def clock(self) -> float:
        return self.world.clock()

    def execute(self, action: Action) -> Outcome:
        self.bar.set_postfix_str(f"{action}, sim {self.world.sim.time:.1f} s")
        outcome = self.world.execute(action)
        self.bar.update(1)
        self.bar.set_postfix_str(f"{action}, sim {self.world.sim.time:.1f} s")
        return outcome
