<?xml version="1.0"?>
<!--
  Barrett WAM, 7 DOF: our own model, written from docs/scene.md.
  Kinematics: the URDF joint origins of section 1 (equal to the standard DH table;
  tests/sim/test_models.py checks it). Dynamics: Barrett AC-02 masses, COMs and
  inertias (section 3). Limits and reflected rotor inertias: section 2 (gear ratio 1,
  the reflected value as rotor inertia). Geometry: primitives of section 4 sizes.
  Frames: wam_base at the bottom of the base plate, straight below the J1 axis;
  wam_shoulder = DH frame 0 (0.346 above it); wam_tool_plate 0.06 along link 7.
  Load it once per arm under a model instance name ("picker", "catcher").
-->
<robot name="wam7" xmlns:drake="http://drake.mit.edu">
  <material name="wam_plate">
    <color rgba="0.25 0.25 0.27 1"/>
  </material>
  <material name="wam_shell">
    <color rgba="0.78 0.78 0.80 1"/>
  </material>
  <material name="wam_joint">
    <color rgba="0.40 0.40 0.43 1"/>
  </material>

  <!-- Base plate 0.36 x 0.28 x 0.16; the J1 axis 0.22 from its back edge, 0.14 from each side. -->
  <link name="wam_base">
    <inertial>
      <origin xyz="-0.04 0 0.08" rpy="0 0 0"/>
      <mass value="9.0"/>
      <inertia ixx="0.0780" ixy="0" ixz="0" iyy="0.1164" iyz="0" izz="0.1560"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.36 0.28 0.16"/></geometry>
      <material name="wam_plate"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.36 0.28 0.16"/></geometry>
    </collision>
  </link>
  <frame name="wam_shoulder" link="wam_base" xyz="0 0 0.346" rpy="0 0 0"/>

  <!-- Link 1, shoulder yaw: the J1 housing below the shoulder and the two J2 side plates
       (0.35 across the J2 axis). -->
  <link name="wam_link1">
    <inertial>
      <origin xyz="-0.00443 -0.00066 -0.12189" rpy="0 0 0"/>
      <mass value="10.767688"/>
      <inertia ixx="0.13488" ixy="-0.00012485" ixz="0.00213041"
               iyy="0.0904633" iyz="-0.00068555" izz="0.113284"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.116" rpy="0 0 0"/>
      <geometry><cylinder radius="0.14" length="0.14"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <visual>
      <origin xyz="0 0.15 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.05 0.22"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <visual>
      <origin xyz="0 -0.15 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.05 0.22"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.116" rpy="0 0 0"/>
      <geometry><cylinder radius="0.14" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.15 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.05 0.22"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.15 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.05 0.22"/></geometry>
    </collision>
  </link>

  <!-- Link 2, shoulder pitch: the J2 hub between the side plates (its z is the J2 axis). -->
  <link name="wam_link2">
    <inertial>
      <origin xyz="-0.00237 -0.01542 0.03106" rpy="0 0 0"/>
      <mass value="3.8749376"/>
      <inertia ixx="0.0214096" ixy="-2.461e-05" ixz="0.00027172"
               iyy="0.0155891" iyz="0.0018192" izz="0.0137787"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
      <material name="wam_joint"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
    </collision>
  </link>

  <!-- Link 3, upper arm: a tube of radius 0.0445 and length 0.59 along its z. -->
  <link name="wam_link3">
    <inertial>
      <origin xyz="0.00674 0.00003 0.34249" rpy="0 0 0"/>
      <mass value="1.8022814"/>
      <inertia ixx="0.0591108" ixy="7.38e-06" ixz="0.00249612"
               iyy="0.0592704" iyz="1.767e-05" izz="0.0032455"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.295" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.59"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.295" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.59"/></geometry>
    </collision>
  </link>

  <!-- Link 4, forearm: the elbow hub (its z is the J4 axis) and a 0.26 tube along -y. -->
  <link name="wam_link4">
    <inertial>
      <origin xyz="-0.04001 -0.13272 -0.00023" rpy="0 0 0"/>
      <mass value="2.400168"/>
      <inertia ixx="0.0149167" ixy="0.00150604" ixz="1.741e-05"
               iyy="0.00294463" iyz="2.109e-05" izz="0.0148292"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <material name="wam_joint"/>
    </visual>
    <visual>
      <origin xyz="-0.045 -0.13 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.26"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.045 -0.13 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.26"/></geometry>
    </collision>
  </link>

  <!-- Links 5 to 7, the wrist: about 0.085 across; the tool plate a disc of diameter 0.089. -->
  <link name="wam_link5">
    <inertial>
      <origin xyz="0.00009 0.00436 -0.00511" rpy="0 0 0"/>
      <mass value="0.12376019"/>
      <inertia ixx="5.029e-05" ixy="-5e-08" ixz="-2e-07"
               iyy="6.27e-05" iyz="3.59e-06" izz="7.582e-05"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.0425"/></geometry>
      <material name="wam_joint"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.0425"/></geometry>
    </collision>
  </link>

  <link name="wam_link6">
    <inertial>
      <origin xyz="-0.00012 -0.02468 -0.01703" rpy="0 0 0"/>
      <mass value="0.41797364"/>
      <inertia ixx="0.00055516" ixy="7.4e-07" ixz="6.1e-07"
               iyy="0.00045358" iyz="4.59e-05" izz="0.00024367"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.0425" length="0.085"/></geometry>
      <material name="wam_shell"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0425" length="0.085"/></geometry>
    </collision>
  </link>

  <link name="wam_link7">
    <inertial>
      <origin xyz="-0.00008 0.00016 0.05676" rpy="0 0 0"/>
      <mass value="0.06864753"/>
      <inertia ixx="3.773e-05" ixy="-1.9e-07" ixz="0"
               iyy="3.806e-05" iyz="0" izz="7.408e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.035"/></geometry>
      <material name="wam_joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.0575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.005"/></geometry>
      <material name="wam_plate"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.035"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.0575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.005"/></geometry>
    </collision>
  </link>
  <frame name="wam_tool_plate" link="wam_link7" xyz="0 0 0.06" rpy="0 0 0"/>

  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.571" effort="77.3" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="1.047" effort="160.6" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.094" effort="95.6" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" velocity="2.094" effort="29.4" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 -0.3 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.8" upper="1.3" velocity="4.189" effort="11.6" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="4.189" effort="11.6" drake:acceleration="2.0"/>
  </joint>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="1.047" effort="2.7" drake:acceleration="2.0"/>
  </joint>

  <!-- One actuator per joint; gear ratio 1, so the rotor inertia is the reflected one. -->
  <transmission name="wam_t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m1">
      <drake:rotor_inertia value="0.20519"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j2"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m2">
      <drake:rotor_inertia value="0.18886"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t3">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j3"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m3">
      <drake:rotor_inertia value="0.18886"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t4">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j4"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m4">
      <drake:rotor_inertia value="0.03463"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t5">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j5"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m5">
      <drake:rotor_inertia value="0.003225"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t6">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j6"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m6">
      <drake:rotor_inertia value="0.003225"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>
  <transmission name="wam_t7">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wam_j7"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wam_m7">
      <drake:rotor_inertia value="0.000318"/>
      <drake:gear_ratio value="1.0"/>
    </actuator>
  </transmission>

  <!-- Self-collision filters: links that touch by construction (adjacent links and the
       nested shoulder and wrist housings) never report contact with each other. -->
  <drake:collision_filter_group name="wam_shoulder_group">
    <drake:member link="wam_base"/>
    <drake:member link="wam_link1"/>
    <drake:member link="wam_link2"/>
    <drake:member link="wam_link3"/>
    <drake:ignored_collision_filter_group name="wam_shoulder_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="wam_elbow_group">
    <drake:member link="wam_link3"/>
    <drake:member link="wam_link4"/>
    <drake:ignored_collision_filter_group name="wam_elbow_group"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="wam_wrist_group">
    <drake:member link="wam_link4"/>
    <drake:member link="wam_link5"/>
    <drake:member link="wam_link6"/>
    <drake:member link="wam_link7"/>
    <drake:ignored_collision_filter_group name="wam_wrist_group"/>
  </drake:collision_filter_group>
</robot>
