<?xml version="1.0" ?>
<!-- Fixed-base arm of knowplan (the paper's Jaco 1 at a post, Figure 12b, as a Franka Panda):
     a post 0.72 m high (a table's height) with the Panda on top. The base pose is the
     body's base pose (no base joints). The camera is a fixed RGB-D sensor above the arm
     with no geometry (sim/robots.py). The Panda's links are inserted at the marker below at
     run time, copied from pybullet_data/franka_panda/panda.urdf with absolute mesh paths.
     The post's inertial origin is the link origin: PyBullet's base pose is the pose of the
     inertial frame, so an offset there would shift the post (sim/robots.py compensates too). -->
<robot name="fixed_panda">
  <link name="post">
    <inertial><origin xyz="0 0 0"/><mass value="20"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0 0 0.36"/><geometry><box size="0.2 0.2 0.72"/></geometry>
      <material name="post_grey"><color rgba="0.45 0.45 0.5 1"/></material></visual>
    <collision><origin xyz="0 0 0.365"/><geometry><box size="0.2 0.2 0.71"/></geometry></collision>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="post"/><child link="panda_link0"/>
    <origin xyz="0 0 0.72"/>
  </joint>
  <!-- PANDA_ARM -->
</robot>
