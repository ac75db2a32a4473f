"""What the executive needs from a world: observe the table, execute a domain action.

The same ``World`` protocol serves the abstract world (which samples the stochastic
model of docs/domain.md section 5) and a physical simulation. A world is built from its
configuration and ``reset`` once per episode; it alone holds the truth. The executive
sees what ``reset`` returns (the truth-free instance the robot starts from) and the
``Outcome`` of each action, whose diagnostics the world fills in.
"""

from __future__ import annotations

from typing import Protocol

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.domain.observations import Outcome, TableObservation


class World(Protocol):
    """A world the executive acts in."""

    def reset(self) -> Instance:
        """Start an episode: what the robot knows at its start, as a truth-free instance."""
        ...

    def observe_table(self) -> TableObservation:
        """Look at the table."""
        ...

    def execute(self, action: Action) -> Outcome:
        """Do one domain action and report what happened."""
        ...
