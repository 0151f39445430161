<?xml version="1.0"?>
<!-- A single link hanging from a horizontal joint: 1 kg, centre of mass 0.5 m from the axis,
     flange 1.0 m from it. -->
<robot name="pendulum">
  <link name="base_link"/>
  <joint name="hinge" type="revolute">
    <parent link="base_link"/>
    <child link="arm"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" velocity="10" effort="100"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="arm"/>
    <child link="flange"/>
    <origin xyz="0 0 -1.0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
