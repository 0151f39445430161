<?xml version="1.0"?>
<!--
  Mitsubishi RV-2AJ, the 5-DOF arm of the DFF-vs-CTC paper (seeds/001). The paper gives
  only the name and the DOF (seed 001, section Experimental Setup); geometry, ranges and
  speeds are the data sheet's, inertials our own proposals, which fit the robot's 17 kg:
    J2 axis 0.300 m above the mounting face, upper arm (J2 -> J3) 0.250 m, forearm
    (J3 -> J5) 0.160 m, wrist (J5 axis -> flange face) 0.072 m, no shoulder or elbow shift.
  The RV-2AJ has no J4: the paper's th1..th5 are J1 (waist yaw about z), J2 shoulder,
  J3 elbow and J5 wrist pitch (parallel axes, about y) and J6 flange roll (about the
  tool axis). Zero is the arm straight up; positive pitch leans the arm towards +x, so
  the flange points down when J2 + J3 + J5 = 180 deg.
  Masses: waist 3.5 kg, upper arm 3.0, forearm 1.8, wrist housing 0.6, flange and a light
  hand 0.3 (moving 9.2 kg; the fixed base makes up the rest). COMs about mid-link, nearer
  the proximal motor; inertias of slender rods m L^2 / 12 plus a cross-section term.
  Check: 2 kg at 0.1 m from J5 gives 2.0 N m, the data sheet's allowable 2.16 N m.
  Ranges: J1 +-150, J2 -60..+120, J3 -110..+120, J5 +-90, J6 +-200 deg; speeds 180, 90,
  135, 180, 210 deg/s. Efforts: our proposed joint torque limits (20, 40, 20, 5, 2.5 N m).
  The paper's plant was a SimMechanics model from CAD (seed 001, section
  Mathematical Model; that its results are from that model is our reading): this description is the
  nominal "CAD" model; the emulator adds what CAD leaves out (rotor inertia, friction,
  as-built deviations: configs/emulator/rv2aj.yaml).
-->
<robot name="rv2aj">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="7.8"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <joint name="J1" type="revolute">
    <parent link="base_link"/>
    <child link="waist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" velocity="3.1416" effort="20"/>
  </joint>
  <link name="waist">
    <!-- the J1 casting with the J2 motor, turning about z -->
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <joint name="J2" type="revolute">
    <parent link="waist"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.300" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="2.0944" velocity="1.5708" effort="40"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.004"/>
    </inertial>
  </link>

  <joint name="J3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.250" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9199" upper="2.0944" velocity="2.3562" effort="20"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0012"/>
    </inertial>
  </link>

  <joint name="J5" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0 0 0.160" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="3.1416" effort="5"/>
  </joint>
  <link name="wrist">
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <joint name="J6" type="revolute">
    <parent link="wrist"/>
    <child link="hand"/>
    <origin xyz="0 0 0.052" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.4907" upper="3.4907" velocity="3.6652" effort="2.5"/>
  </joint>
  <link name="hand">
    <!-- the flange and a light hand, 0.02 m out from the J6 bearing -->
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <!-- the flange face, 0.072 m from the J5 axis; its z is the tool axis -->
  <joint name="flange_joint" type="fixed">
    <parent link="hand"/>
    <child link="flange"/>
    <origin xyz="0 0 0.020" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
