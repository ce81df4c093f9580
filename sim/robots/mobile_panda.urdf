<?xml version="1.0" ?>
<!-- Mobile manipulator of knowplan (the paper's M-Hubo, Figure 12a, as a Franka Panda):
     a holonomic base driven by three joints of the same body (base_x, base_y prismatic,
     base_yaw continuous) so the base is planned and collision-checked like the arm,
     a column that puts the Panda shoulder (joint 2) at 1.0 m so horizontal side grasps
     reach shelf levels 0.45 .. 1.15 m (the wrist singularity band within 5 cm of shoulder height falls between levels 1 and 2), and a mast with a pan/tilt head camera (1.13 m) beside and above the folded arm.
     The Panda's own links are inserted at the marker below at run time (sim/robots.py),
     copied from pybullet_data/franka_panda/panda.urdf with absolute mesh paths. -->
<robot name="mobile_panda">
  <link name="world">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world"/><child link="base_x_link"/>
    <axis xyz="1 0 0"/><limit lower="-50" upper="50" effort="1000" velocity="1.0"/>
  </joint>
  <link name="base_x_link">
    <inertial><mass value="0.01"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="base_y" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <axis xyz="0 1 0"/><limit lower="-50" upper="50" effort="1000" velocity="1.0"/>
  </joint>
  <link name="base_y_link">
    <inertial><mass value="0.01"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="base_yaw" type="continuous">
    <parent link="base_y_link"/><child link="base_link"/>
    <axis xyz="0 0 1"/><limit effort="1000" velocity="1.5"/>
  </joint>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.16"/><mass value="40"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <!-- chassis 0.5 x 0.5 x 0.3, 1 cm above the floor so it never touches it -->
    <visual><origin xyz="0 0 0.16"/><geometry><box size="0.5 0.5 0.3"/></geometry>
      <material name="base_grey"><color rgba="0.35 0.35 0.4 1"/></material></visual>
    <collision><origin xyz="0 0 0.16"/><geometry><box size="0.5 0.5 0.3"/></geometry></collision>
    <!-- column under the arm: top at 0.667 -->
    <visual><origin xyz="0.12 0 0.4885"/><geometry><box size="0.18 0.18 0.357"/></geometry>
      <material name="column_grey"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><origin xyz="0.12 0 0.4885"/><geometry><box size="0.18 0.18 0.357"/></geometry></collision>
    <!-- camera mast at the rear right corner, beside the folded arm: top at 1.06 -->
    <visual><origin xyz="-0.12 -0.21 0.68"/><geometry><box size="0.05 0.05 0.76"/></geometry>
      <material name="column_grey"/></visual>
    <collision><origin xyz="-0.12 -0.21 0.68"/><geometry><box size="0.05 0.05 0.76"/></geometry></collision>
  </link>
  <joint name="head_pan" type="revolute">
    <parent link="base_link"/><child link="head_pan_link"/>
    <origin xyz="-0.12 -0.21 1.08"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="10" velocity="2"/>
  </joint>
  <link name="head_pan_link">
    <inertial><mass value="0.05"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <visual><geometry><cylinder radius="0.03" length="0.04"/></geometry><material name="column_grey"/></visual>
  </link>
  <joint name="head_tilt" type="revolute">
    <parent link="head_pan_link"/><child link="head_link"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="-0.9" upper="1.3" effort="10" velocity="2"/>
  </joint>
  <!-- head_link: the camera frame, x = viewing direction, z = image up -->
  <link name="head_link">
    <inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <visual><origin xyz="-0.03 0 0"/><geometry><box size="0.05 0.14 0.04"/></geometry>
      <material name="camera_black"><color rgba="0.1 0.1 0.1 1"/></material></visual>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/><child link="panda_link0"/>
    <origin xyz="0.12 0 0.667"/>
  </joint>
  <!-- PANDA_ARM -->
</robot>
