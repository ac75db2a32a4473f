"""What the Drake world expects of a piece in the picker's fingers: constants of this gripper
and these motions, measured by the experimenter (the true piece in the TCP frame after each
action, as bench/results/grip-trace.md lists it) and used like a calibrated sensor's offsets;
nothing of an episode's truth is read."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

SHOW_CORRECTION: Mapping[str, float] = MappingProxyType({"star5": 2.2})
"""Per shape, the factor by which the shows' fused rotation (the piece's turn in the fingers
from the planned grasp) turns the aim before an insertion; 0 for a shape not named. Measured
on held pieces (the true turn in the TCP frame against the shows' estimate): the shows'
rotation carries a bias of 0.1 to 1 degree on triangles, crosses and circular sectors, more
than their in-hand turn, so correcting made their insertions worse (a circular sector jammed
on seed 0, also when only turns of 1.5 degrees or more were corrected). A star5 turns as the
fingers close, the shows see that to 0.1 degree (seed 3: 1.9 seen, 2.0 true), and it goes on
turning the same way on the moves to the cavity, as much again and a little more (seeds 3
and 5: 1.9 and 1.7 degrees seen, 4.5 and 3.8 by the push, where 0.4 and 0.1 remain with this
factor); left alone it jammed at 7 of its 10 first pushes (2.1 to 4.4 degrees off, against
the 2 its cavity forgives). The touch search turns the wrist for what remains
(``tamp.worlds.drake.touch``)."""
SHOW_TO_INSERT_DRIFT = (-0.0012, 0.0, 0.0010)
"""m: how far a held piece slides in the fingers (TCP frame: along the pads, across them,
along the approach axis) between where the shows see it and the insertion: the arm's moves
to neutral, to the cavity and down to the standoff. Measured on the ten shapes of seed 0:
along -0.0 (cross, star6) to -2.0 mm, mean -1.2; down +0.8 to +2.3 mm, mean +1.0; the
shows themselves see it to 0.5 mm. The robot expects the mean."""
HELD_OPENING = 0.003
"""m: fingers closed to less than this from the centre line hold nothing (the narrowest
grip of any piece leaves each pad more than 7 mm out)."""
SLIP_CLOSE = 0.002
"""m: fingers that closed this much further since the grasp, still kept apart by the piece,
let it turn or slide between the pads (a jammed push does that to a star: measured, the
piece still held 0.2 to 0.6 m above the table): what the shows saw of it is stale."""
