"""The Drake world: the executive's domain actions done by two simulated WAMs, seen through
the simulated Kinect, decided from what the robot measures.

The one package that joins the simulation (``tamp.sim.simulation.SimStation``), the motion
layer (``tamp.motion.planner.MotionPlanner``) and perception (``tamp.perception.pipeline``).
Every domain action is a physical behaviour:

* ``assume_pose``: a planned, retimed motion of the arm, followed by its joint controller;
  the catcher presents a cavity facing up, between the arms;
* ``observe_table``: a render of the camera (a window of noisy Kinect frames) through the
  table pipeline; blob ids are kept across looks by an assignment per colour (``tracking``);
* ``pick``: pre-grasp, descend, close, lift; the finger encoders tell whether it holds (closed
  to nothing at the close: a miss; after the lift: a slip; closed on by 2 mm with the piece
  still between the pads: it moved in the fingers, the shows of it are forgotten); after a
  miss or a slip the world looks at the table again to find where the piece lies now;
* ``show_blob``: the picker is at SHOW; the piece is sought where the planned grasp puts it,
  its face compared in the plane of that planned pose, so the measured rotation is the turn of
  the piece in the hand from the planned grasp, its centroid gives the piece's place along the
  pads and its depth in the hand, and the similarity row covers the shapes of its colour
  still to insert;
* ``receive_feedback``: the simulated user names the held piece's shape (wrong with a seeded
  probability), or a person answers through the ``ask`` callback (``user``);
* ``insert``: the picker brings the piece above the cavity, pushes with a force limit and
  searches along the pads by touch (``touch``): the contact geometry of the hollow ball
  decides whether the piece passes, the arm's joint encoders tell the robot. In: the fingers
  open and the piece drops through; not in: the picker backs out still holding it, and
  after a partial jam puts it back on the table where it was picked, to grasp it again.

The episode starts from pixels: ``DrakeWorld.start`` renders the table and builds the
planning ``Instance`` from what perception saw, with no truth in it. The simulator's truth
(``SimStation.truth``) is read only by the simulated user, the recorder and the experimenter
(``metrics``: the true pose at each insertion, whether the piece really went in, the
disturbances); ``tests/worlds/test_drake_truth.py`` checks that nothing else reads it.
"""

from tamp.worlds.disturbances import DEFAULT_DISTURBANCE, DEFAULT_DISTURBANCE_RATE, Disturbances
from tamp.worlds.drake.config import DrakeConfig, DrakeStats, kit_and_layout
from tamp.worlds.drake.progress import ProgressWorld
from tamp.worlds.drake.touch import search_order
from tamp.worlds.drake.user import Asker
from tamp.worlds.drake.world import DrakeWorld, Fault

__all__ = [
    "DEFAULT_DISTURBANCE",
    "DEFAULT_DISTURBANCE_RATE",
    "Asker",
    "Disturbances",
    "DrakeConfig",
    "DrakeStats",
    "DrakeWorld",
    "Fault",
    "ProgressWorld",
    "kit_and_layout",
    "search_order",
]
