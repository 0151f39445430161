<?xml version="1.0"?>
<!--
  The 2-link rigid arm of the acceleration-based DOB paper (seeds/002): joints 1 and 4 of
  a service manipulator's 5-DOF arm used as "a two link structure" (section 4.1), the
  other joints held. The paper gives no link data; the numbers are our own proposals:
    l1 = l2 = 0.25 m   humanoid upper arm and forearm; the paper's path (x0 = 0.32 m,
                       y0 = 0.196 m, 0.2 m strokes) then stays well inside the 0.5 m reach
    link 1: 2.0 kg, COM 0.12 m from joint 1, 0.012 kg m^2 about the COM (the upper arm
            with the actuators of the held joints 2-3; a uniform 0.25 m rod of 2 kg
            would have 0.0104 kg m^2)
    link 2: 1.2 kg, COM 0.12 m from joint 2, 0.007 kg m^2 (forearm, wrist, hand and the
            accelerometer; a uniform rod would have 0.0063 kg m^2)
  The paper's (x, y) plane is this base's x-z plane, vertical, gravity along -z; the base
  frame sits at joint 1 (the shoulder). Both joint axes are the base y axis, pointing to
  -y so that positive angles turn counterclockwise with x to the right and z up, the
  textbook convention of the paper's 2-link formulas: at q = 0 the arm lies along +x and
    x = l1 cos q1 + l2 cos(q1 + q2),  z = l1 sin q1 + l2 sin(q1 + q2).
  Only iyy (about the joint axes) matters in the plane; ixx and izz are those of a slender
  cylinder of about 40 mm radius (izz = iyy, ixx = m r^2 / 2), consistent with iyy.
  Limits: flat motors and harmonic drives (N = 100, +-20 N m peak, about 8 N m continuous;
  the gravity torque at the shoulder, arm stretched horizontally, is 6.7 N m); 3 rad/s
  (a flat BLDC at about 3000 rpm through 100:1). The elbow bends to one side only,
  0 to 170 deg, as a human elbow does, so the joint limits fix the branch (the paper's
  elbow q4 > 0) and targets closer than 2 l cos(85 deg) = 44 mm to the shoulder are out
  of reach. The shoulder turns -120 to +120 deg: from below the horizontal to past the
  vertical, short of the column the arm is mounted on.
-->
<robot name="planar_2link">
  <link name="base_link">
    <!-- the mounting column; fixed, so its inertia never enters the dynamics -->
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.01"/>
    </inertial>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0944" upper="2.0944" velocity="3.0" effort="20"/>
  </joint>
  <link name="link1">
    <!-- upper arm, along its x axis -->
    <inertial>
      <origin xyz="0.12 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/>
    </inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="2.9671" velocity="3.0" effort="20"/>
  </joint>
  <link name="link2">
    <!-- forearm, hand and accelerometer, along its x axis -->
    <inertial>
      <origin xyz="0.12 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0010" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.007"/>
    </inertial>
  </link>

  <!-- the hand's end point, flange z (the tool axis) out of the hand along the forearm -->
  <joint name="flange_joint" type="fixed">
    <parent link="link2"/>
    <child link="flange"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="flange"/>
</robot>
