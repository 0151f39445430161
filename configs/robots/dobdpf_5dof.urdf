<?xml version="1.0"?>
<!--
  The 5-DOF arm of the DOB-DPF paper (seeds/000, section 3.1).

  The paper's DH table is a figure that is not in the text. The numbers here are chosen
  so that the paper's move (300, 0, 100) -> (500, 200, 300) mm with the tool pointing
  down, and the r = 100 mm circle about (400, 0, 200) mm, lie well inside the workspace
  (reach 0.73 m from the shoulder; the move and the circle use at most 82 % of it,
  and keep the forearm at least 52 deg from vertical, away from the wrist singularity
  where the joint-4 axis meets the tool axis), with the structure its IK (eqs. 3-9) implies:
    D1 = 0.25 m  shoulder height (joint 2 above the base)
    D2 = 0.04 m  side offset of the upper arm (eq. 3's asin(D2/r) term)
    A2 = 0.30 m  upper arm, 40 x 80 mm aluminium profile
    A3 = 0.03 m  elbow offset (eq. 6's atan(A3/D4) term)
    D4 = 0.40 m  forearm, 40 x 40 mm aluminium profile
    D6 = 0.15 m  wrist centre (joint 5) to flange
  Link frames follow the classic DH frames rotated by their joint (URDF joint i origin =
  Tz(d) Tx(a) Rx(alpha) of DH row i-1). DH rows (d, a, alpha):
    1: (0.25, 0, +90 deg)  2: (-0.04, 0.30, 0)  3: (0, 0.03, +90 deg)
    4: (0.40, 0, -90 deg)  5: (0, 0.15, 0), flange z along the tool.
  Masses: profiles at 2.6 kg/m (40x80) and 1.5 kg/m (40x40) plus the motors and
  planetary reducers carried by each link (SGMAV-08A + PGX90 at joint 2 on link 1,
  SGMAV-04A + PGX62 at the elbow, two SGMAV-A5A + PGX44 at the wrist). Inertias are
  those of boxes of the link's size about the COM. Efforts are rated motor torque x 100.
-->
<robot name="dobdpf_5dof">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="3.0" effort="239"/>
  </joint>
  <link name="link1">
    <!-- rotating column with the joint-2 motor and reducer at its top -->
    <inertial>
      <origin xyz="0 0 0.20" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.060" ixy="0" ixz="0" iyy="0.060" iyz="0" izz="0.020"/>
    </inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.25" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="2.8" velocity="3.0" effort="239"/>
  </joint>
  <link name="link2">
    <!-- upper arm: 0.30 m of 40x80 profile (0.8 kg) + joint-3 motor and reducer (2.1 kg) -->
    <inertial>
      <origin xyz="0.19 0 -0.04" rpy="0 0 0"/>
      <mass value="2.9"/>
      <inertia ixx="0.0040" ixy="0" ixz="0" iyy="0.0300" iyz="0" izz="0.0300"/>
    </inertial>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.30 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.5" velocity="3.0" effort="127"/>
  </joint>
  <link name="link3">
    <!-- elbow and forearm: 0.40 m of 40x40 profile (0.6 kg) + joint-4 drive (1.1 kg) -->
    <inertial>
      <origin xyz="0.03 -0.15 0" rpy="0 0 0"/>
      <mass value="1.7"/>
      <inertia ixx="0.0250" ixy="0" ixz="0" iyy="0.0020" iyz="0" izz="0.0250"/>
    </inertial>
  </link>

  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.03 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="3.0" effort="15.9"/>
  </joint>
  <link name="link4">
    <!-- wrist housing with the joint-5 motor and reducer, at the end of the forearm -->
    <inertial>
      <origin xyz="0 0 0.37" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0008"/>
    </inertial>
  </link>

  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.40" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="3.0" effort="15.9"/>
  </joint>
  <link name="link5">
    <!-- tool holder, flange and tracker T1 -->
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0009"/>
    </inertial>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="link5"/>
    <child link="flange"/>
    <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="flange"/>
</robot>
