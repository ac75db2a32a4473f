<?xml version="1.0"?>
<!--
  Two-finger parallel gripper of ours for the picker (IRI's gripper has no published
  geometry). gripper_base is welded to the WAM's wam_tool_plate; its z points away from the
  arm. Each finger slides on its own actuated prismatic joint whose position is the distance
  of the finger's inner face from the centre line (0: closed, 0.045: fully open, 0.09 apart),
  so a 0.05 piece fits with room. The tool centre point gripper_tcp is 0.115 beyond the tool
  plate, 0.013 above the finger tips: a 0.03 piece grasped at its middle clears the table.
  Finger pads and pieces have a friction coefficient of 1.0; a 0.05 kg piece (0.49 N) needs
  only 0.25 N of squeeze per finger, and each finger can push 25 N (its effort limit, which
  is also the grip: tamp.sim.gripper ramps the set-point past the piece). The pads are rigid
  hydroelastic and the pieces compliant, so a grip is two pressure patches that also resist
  the piece turning about the squeeze axis (a point contact would let it swing).
-->
<robot name="gripper" xmlns:drake="http://drake.mit.edu">
  <material name="gripper_dark">
    <color rgba="0.20 0.20 0.22 1"/>
  </material>
  <material name="gripper_pad">
    <color rgba="0.35 0.35 0.38 1"/>
  </material>

  <link name="gripper_base">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.000285" ixy="0" ixz="0" iyy="0.000085" iyz="0" izz="0.000304"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.11 0.04"/></geometry>
      <material name="gripper_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.11 0.04"/></geometry>
    </collision>
  </link>
  <frame name="gripper_tcp" link="gripper_base" xyz="0 0 0.115" rpy="0 0 0"/>

  <link name="gripper_left_finger">
    <inertial>
      <origin xyz="0 0.005 0.084" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.96e-05" ixy="0" ixz="0" iyy="2.04e-05" iyz="0" izz="1.25e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.005 0.084" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.088"/></geometry>
      <material name="gripper_pad"/>
    </visual>
    <collision>
      <origin xyz="0 0.005 0.084" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.088"/></geometry>
      <drake:proximity_properties>
        <drake:rigid_hydroelastic/>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>

  <link name="gripper_right_finger">
    <inertial>
      <origin xyz="0 -0.005 0.084" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.96e-05" ixy="0" ixz="0" iyy="2.04e-05" iyz="0" izz="1.25e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 0.084" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.088"/></geometry>
      <material name="gripper_pad"/>
    </visual>
    <collision>
      <origin xyz="0 -0.005 0.084" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.088"/></geometry>
      <drake:proximity_properties>
        <drake:rigid_hydroelastic/>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>

  <joint name="gripper_left" type="prismatic">
    <parent link="gripper_base"/>
    <child link="gripper_left_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="25" drake:acceleration="1.0"/>
  </joint>
  <joint name="gripper_right" type="prismatic">
    <parent link="gripper_base"/>
    <child link="gripper_right_finger"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="25" drake:acceleration="1.0"/>
  </joint>

  <transmission name="gripper_left_t">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="gripper_left"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="gripper_left_m"/>
  </transmission>
  <transmission name="gripper_right_t">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="gripper_right"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="gripper_right_m"/>
  </transmission>

  <!-- The palm and both fingers never report contact with each other (closed fingers touch). -->
  <drake:collision_filter_group name="gripper_group">
    <drake:member link="gripper_base"/>
    <drake:member link="gripper_left_finger"/>
    <drake:member link="gripper_right_finger"/>
    <drake:ignored_collision_filter_group name="gripper_group"/>
  </drake:collision_filter_group>
</robot>
