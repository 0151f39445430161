<?xml version="1.0"?>
<!-- A planar 2-link arm in the vertical xz plane: both axes along y, each link along its
     frame's x axis. Link 1: 2 kg, 0.4 m, centre of mass at 0.2 m, iyy 0.03 kg m^2 about it.
     Link 2: 1 kg, 0.3 m to the flange, centre of mass at 0.15 m, iyy 0.01 kg m^2. -->
<robot name="two_link">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-20" upper="20" velocity="10" effort="100"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-20" upper="20" velocity="10" effort="100"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="fore"/>
    <child link="flange"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
