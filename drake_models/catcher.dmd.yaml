# The catcher arm: our WAM with the shape-sorter sphere on its tool plate. The scene
# directives weld catcher::wam_base into the world.
directives:
- add_model:
    name: catcher
    file: package://tamp_models/wam7.urdf
- add_model:
    name: catcher_sphere
    file: package://tamp_models/sphere.sdf
- add_weld:
    parent: catcher::wam_tool_plate
    child: catcher_sphere::sphere
