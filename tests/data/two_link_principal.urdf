<?xml version="1.0"?>
<!-- two_link_rotated.urdf with each link frame turned onto its principal axes (v_old = Q v_new): the same arm, diagonal inertias, the joint origins, axes, centres of mass and the flange rewritten in the new frames. -->
<robot name="two_link_principal">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.3" rpy="0.2 -0.3 0.4"/>
    <axis xyz="0.29552020666133955 0.18979606097868743 0.9362933635841992"/>
    <limit lower="-6.3" upper="6.3" velocity="10" effort="100"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0735481794801968 -0.0028070004752247767 0.08415928970399432" rpy="0.0 0.0 0.0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2350886765885193 -0.049187214096636594 0.14937848609913745" rpy="0.1943317204296587 -0.15515970604371987 0.3042135782204933"/>
    <axis xyz="0.5653542083811438 0.6394089303668974 -0.5210862105571308"/>
    <limit lower="-6.3" upper="6.3" velocity="10" effort="100"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.16472735954923623 -0.17594398638475414 -0.07555534839426076" rpy="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.022"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link2"/>
    <child link="flange"/>
    <origin xyz="0.33560608307947887 -0.3619037271810503 -0.07996404975058406" rpy="-1.868583137171362 0.994316575298126 -2.645727169966805"/>
  </joint>
  <link name="flange"/>
</robot>
