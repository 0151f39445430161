<?xml version="1.0"?>
<!-- A single link on a horizontal joint (axis y) whose inertia tensor has off-diagonal
     terms: 1.5 kg, centre of mass (0.1, 0.05, -0.4) m from the axis point, so that about
     the axis I = iyy + m (0.1^2 + 0.4^2) = 0.03 + 1.5 * 0.17 = 0.285 kg m^2. -->
<robot name="pendulum_full_inertia">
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
      <origin xyz="0.1 0.05 -0.4" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0.003" ixz="-0.004" iyy="0.03" iyz="0.002" izz="0.025"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="arm"/>
    <child link="flange"/>
    <origin xyz="0 0 -0.8" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
