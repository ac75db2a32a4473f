"""Motion of the two arms: inverse kinematics, trajectories, collision checks (pydrake)."""
