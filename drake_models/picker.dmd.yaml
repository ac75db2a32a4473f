# The picker arm: our WAM with the parallel gripper on its tool plate. The scene directives
# weld picker::wam_base into the world; load this file alone (plus such a weld) for a
# picker-only plant, e.g. a controller's model.
directives:
- add_model:
    name: picker
    file: package://tamp_models/wam7.urdf
- add_model:
    name: picker_gripper
    file: package://tamp_models/gripper.urdf
- add_weld:
    parent: picker::wam_tool_plate
    child: picker_gripper::gripper_base
