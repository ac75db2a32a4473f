<?xml version="1.0"?>
<package format="2">
  <name>tamp_models</name>
  <version>0.1.0</version>
  <description>
    Model files of the tamp shape-sorter scene: the 7-DOF Barrett WAM (our URDF, built from
    the DH table and Barrett's AC-02 inertias), a parallel gripper, the shape-sorter sphere,
    the ten pieces, the table and the scene directives. Resolved as package://tamp_models/
    through tamp.sim.models.configure_parser; nothing is downloaded.
  </description>
  <maintainer email="tamp@example.invalid">tamp</maintainer>
  <license>BSD-3-Clause</license>
</package>
