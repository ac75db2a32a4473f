# The shape-sorter scene (world z = 0 is the floor). Placement numbers and their reasons:
# drake_models/README.md. The pieces are added by tamp.sim.station from a Scenario.
directives:
- add_directives:
    file: package://tamp_models/picker.dmd.yaml
# Picker base plate: back-left-bottom corner at (0, 0, 0.72), no rotation; wam_base lies
# below the J1 axis, 0.22 from the back edge and 0.14 from the side: shoulder (0.22, 0.14, 1.066).
- add_weld:
    parent: world
    child: picker::wam_base
    X_PC:
      translation: [0.22, 0.14, 0.72]
- add_directives:
    file: package://tamp_models/catcher.dmd.yaml
# Catcher (ours): across the table facing the picker (yaw pi), shoulder (1.80, 0.14, 1.066).
- add_weld:
    parent: world
    child: catcher::wam_base
    X_PC:
      translation: [1.80, 0.14, 0.72]
      rotation: !Rpy { deg: [0.0, 0.0, 180.0] }
# Table: body frame at the centre of the top (x 0.44..1.63, y -0.49..0.80, top z 0.72).
- add_model:
    name: table
    file: package://tamp_models/table.sdf
- add_weld:
    parent: world
    child: table::table
    X_PC:
      translation: [1.035, 0.155, 0.72]
# The Kinect mount, relative to the picker's shoulder (DH frame 0), as measured at IRI;
# its x axis is the viewing direction (ROS link convention).
- add_frame:
    name: camera_kinect
    X_PF:
      base_frame: picker::wam_shoulder
      translation: [0.901, -0.059, 0.725]
      rotation: !Rpy { deg: [10.98, 79.24, -172.54] }
# Drake's camera frame B looks along +z with +x right and +y down: z_B = x_kinect,
# x_B = -y_kinect, y_B = -z_kinect (the usual ROS link -> optical rotation).
- add_frame:
    name: camera_optical
    X_PF:
      base_frame: camera_kinect
      rotation: !Rpy { deg: [-90.0, 0.0, -90.0] }
