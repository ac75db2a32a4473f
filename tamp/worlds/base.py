"""What the executive needs from a world: observe the table, execute a domain action.

The same ``World`` protocol serves the abstract world (which samples the stochastic
model of docs/domain.md section 5) and a physical simulation; the executive never
reads a world's truth, only the ``Outcome`` of what it did.
"""

from __future__ import annotations

from typing import Protocol

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.domain.observations import Outcome, TableObservation


class World(Protocol):
    """A world the executive acts in."""

    def reset(self, instance: Instance) -> None:
        """Start an episode on ``instance`` (a world may read its truth; planners do not)."""
        ...

    def observe_table(self) -> TableObservation:
        """Look at the table."""
        ...

    def execute(self, action: Action) -> Outcome:
        """Do one domain action and report what happened."""
        ...
