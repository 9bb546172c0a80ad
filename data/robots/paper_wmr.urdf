<?xml version="1.0"?>
<!--
  The differential-drive WMR of Shojaei et al. (ISME2010), eq. (52), as a robot description
  (spec S-4): r = 0.15 m, b = 0.75 m, d = 0.3 m, m_w = 1 kg, m_C = 36 kg,
  I_w = 0.005 kg m^2, I_m = 0.0025 kg m^2, I_C = 15.625 kg m^2.
  Hence m = m_C + 2 m_w = 38 kg and I = I_C + m_C d^2 + 2 m_w b^2 + 2 I_m
  = 15.625 + 3.24 + 1.125 + 0.005 = 19.995 kg m^2.

  Frames (x forward, y left, z up). base_footprint is on the ground under the axle midpoint P0;
  base_link is 0.15 m (= r) above it, at P0 itself. Quarter turns are written to full double
  precision (1.5707963267948966) so that the numbers come out exact to ~1e-16.

  Chassis = base_link (body) + battery_link (battery), rigidly joined; laser_link and
  caster_link are massless frames fixed to it.

    body:    m1 = 30 kg, COM at (0.25, 0, 0.10) in base_link, yaw moment izz1 = 15.0
    battery: m2 =  6 kg. battery_joint: xyz (0.45, 0, -0.05), yaw +pi/2. Its inertial origin
             xyz (0, -0.1, 0) in battery_link; Rz(pi/2) maps (0, -0.1, 0) to (0.1, 0, 0), so the
             battery COM is at (0.55, 0, -0.05) in base_link.
             Its tensor diag(ixx, iyy, izz) = diag(0.2, 0.175, 0.1) in its inertial frame, which
             is rolled by +pi/2 (Rx: y -> z, z -> -y): in battery_link it is diag(0.2, 0.1, 0.175);
             the joint yaw Rz(pi/2) swaps x and y: diag(0.1, 0.2, 0.175) in base_link.
             So its own yaw moment izz2 = 0.175.

    m_C = m1 + m2 = 36
    x_C = (30 * 0.25 + 6 * 0.55) / 36 = (7.5 + 3.3) / 36 = 0.3     => d = x_C - x_P0 = 0.3
    y_C = 0 (both on the forward axis)                              => lateral offset 0
    z_C = (30 * 0.10 + 6 * (-0.05)) / 36 = 0.075 (irrelevant to the planar model)
    I_C = izz1 + izz2 + m1 ((x1 - x_C)^2 + y1^2) + m2 ((x2 - x_C)^2 + y2^2)   (parallel axis)
        = 15.0 + 0.175 + 30 * 0.05^2 + 6 * 0.25^2
        = 15.175 + 0.075 + 0.375 = 15.625

  Wheels: continuous joints at (0, -0.75, 0) (right) and (0, +0.75, 0) (left) in base_link, each
  rolled by -pi/2 like the TurtleBot3 wheels, axis "0 0 1": the spin axis is +y in base_link,
  so b = 0.75 and P0 = (0, 0, 0) in base_link.
  Collision cylinders of radius 0.15 (length 0.05, along the wheel's z = the spin axis).
    right wheel: tensor diag(0.0025, 0.0025, 0.005) directly in the wheel frame;
    left wheel:  tensor diag(0.005, 0.0025, 0.0025) in an inertial frame pitched by +pi/2
                 (Ry: x -> -z, z -> x), i.e. diag(0.0025, 0.0025, 0.005) in the wheel frame.
    I_w = z^T I z = 0.005 (spin axis z). The base vertical in the wheel frame is
    Rx(-pi/2)^T z = (0, -1, 0), so I_m = iyy = 0.0025.
  (A thin disc: I_w = 2 I_m, the triangle inequality holding with equality.)
-->
<robot name="paper_wmr">

  <material name="grey">
    <color rgba="0.5 0.5 0.5 1.0"/>
  </material>
  <material name="black">
    <color rgba="0.05 0.05 0.05 1.0"/>
  </material>

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="0.3 0 0.1" rpy="0 0 0"/>
      <geometry>
        <box size="1.6 1.3 0.2"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.3 0 0.1" rpy="0 0 0"/>
      <geometry>
        <box size="1.6 1.3 0.2"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.25 0 0.1" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="9.0" ixy="0" ixz="0" iyy="7.0" iyz="0" izz="15.0"/>
    </inertial>
  </link>

  <joint name="battery_joint" type="fixed">
    <parent link="base_link"/>
    <child link="battery_link"/>
    <origin xyz="0.45 0 -0.05" rpy="0 0 1.5707963267948966"/>
  </joint>

  <link name="battery_link">
    <collision>
      <origin xyz="0 -0.1 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.4 0.25 0.1"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.175" iyz="0" izz="0.1"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.75 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="10"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <geometry>
        <cylinder radius="0.15" length="0.05"/>
      </geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.15" length="0.05"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.005"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.75 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="10"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <geometry>
        <cylinder radius="0.15" length="0.05"/>
      </geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.15" length="0.05"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <mass value="1"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0025"/>
    </inertial>
  </link>

  <!-- A ball caster, modelled (as on the TurtleBot3) as a massless sphere fixed to the chassis. -->
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="0.95 0 -0.1" rpy="0 0 0"/>
  </joint>

  <link name="caster_link">
    <collision>
      <geometry>
        <sphere radius="0.05"/>
      </geometry>
    </collision>
  </link>

  <!-- A laser scanner frame: no <inertial>, so a massless frame of the chassis. -->
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_link"/>
    <origin xyz="0.6 0 0.3" rpy="0 0 0"/>
  </joint>

  <link name="laser_link">
    <visual>
      <geometry>
        <cylinder radius="0.05" length="0.06"/>
      </geometry>
      <material name="black"/>
    </visual>
  </link>

  <gazebo>
    <plugin name="diff_drive" filename="libgazebo_ros_diff_drive.so">
      <left_joint>wheel_left_joint</left_joint>
      <right_joint>wheel_right_joint</right_joint>
      <wheel_separation>1.5</wheel_separation>
      <wheel_diameter>0.3</wheel_diameter>
    </plugin>
  </gazebo>

</robot>
