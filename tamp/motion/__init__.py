"""Motion of the two arms: inverse kinematics, trajectories, collision checks (pydrake).

The API the Drake world calls (importing this package alone imports no pydrake; the
submodules do, except ``types``):

- ``tamp.motion.types``: ``Arm``, ``MotionState`` (both arms' joints, the pieces on the
  table, the held piece), ``Target`` (NEUTRAL, SHOW, PRE_GRASP, GRASP, LIFT, RETREAT,
  PRE_INSERT, INSERT, CAVITY, JOINTS), ``Motion`` (the retimed trajectory and its checks),
  ``MotionError`` with a ``MotionFailure``;
- ``tamp.motion.planner.MotionPlanner``: built once per episode,
  ``plan_motion(state, arm, target, budget_s) -> Motion``;
- ``tamp.motion.show.show_motion``: a state or motions in Meshcat.

The layers below: ``model`` (one planning plant and collision checker per arm), ``ik``,
``poses`` and ``library`` (the qualitative poses, cached by ``cache``), ``goals`` (target ->
goal configuration), ``trajectory`` (straight line, KinematicTrajectoryOptimization,
RRT-Connect), ``collision`` (the fine check), ``retime`` (Toppra).
"""
