<?xml version="1.0"?>
<!-- A spatial 2-link arm whose inertias are not diagonal in the link frames: link1's is given in a rotated inertial frame (rpy 0.2 -0.3 0.4), link2's by its off-diagonal terms (principal frame rpy 0.3 -0.5 0.7, moments 0.004 0.02 0.022). two_link_principal.urdf is the same arm with link frames along the principal axes. -->
<robot name="two_link_rotated">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.3" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.3" upper="6.3" velocity="10" effort="100"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.05 0.0 0.1" rpy="0.2 -0.3 0.4"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-6.3" upper="6.3" velocity="10" effort="100"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.25 0.02 -0.03" rpy="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01284274164202331" ixy="-0.005904889311012107" ixz="-0.005416903233569602" iyy="0.015429055582717266" iyz="-0.005210467371868952" izz="0.017728202775259425"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link2"/>
    <child link="flange"/>
    <origin xyz="0.5 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
  </joint>
  <link name="flange"/>
</robot>
