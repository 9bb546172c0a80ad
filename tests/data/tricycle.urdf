<?xml version="1.0"?>
<!-- A tricycle for pfaff's tests (issue 21, row 14): a rear axle with two driven wheels and a
     revolute steering joint carrying a fork and a front wheel, i.e. more than a differential
     drive. Written by hand; the inertias are the textbook formulas for the shapes drawn: a box
     of mass m and sides a, b, c has I_xx = m (b^2 + c^2) / 12 (and cyclically), a solid
     cylinder of radius r and length L has m r^2 / 2 about its axis and m (3 r^2 + L^2) / 12
     about a diameter. Masses: chassis 16 kg, rear wheels 1.2 kg each, fork 0.7 kg, front
     wheel 1.2 kg: 20.3 kg in all, 1.9 kg of it on the steering joint. -->
<robot name="tricycle">
  <link name="base_link">
    <inertial>
      <origin xyz="0.2 0 0.05" rpy="0 0 0"/>
      <mass value="16.0"/>
      <!-- box 0.6 x 0.4 x 0.1 m -->
      <inertia ixx="0.22666666666666666" ixy="0" ixz="0" iyy="0.49333333333333335" iyz="0" izz="0.6933333333333334"/>
    </inertial>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel"/>
    <origin xyz="0 0.22 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_left_wheel">
    <collision>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="1.2"/>
      <!-- solid cylinder r = 0.1 m, L = 0.04 m, axis z -->
      <inertia ixx="0.00316" ixy="0" ixz="0" iyy="0.00316" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel"/>
    <origin xyz="0 -0.22 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_right_wheel">
    <collision>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="1.2"/>
      <inertia ixx="0.00316" ixy="0" ixz="0" iyy="0.00316" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="steering_joint" type="revolute">
    <parent link="base_link"/>
    <child link="fork"/>
    <origin xyz="0.5 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.7" effort="5" velocity="2"/>
  </joint>
  <link name="fork">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.7"/>
      <!-- box 0.05 x 0.15 x 0.15 m -->
      <inertia ixx="0.002625" ixy="0" ixz="0" iyy="0.0014583333333333334" iyz="0" izz="0.0014583333333333334"/>
    </inertial>
  </link>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="fork"/>
    <child link="front_wheel"/>
    <origin xyz="0 0 -0.1" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_wheel">
    <collision>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="1.2"/>
      <inertia ixx="0.00316" ixy="0" ixz="0" iyy="0.00316" iyz="0" izz="0.006"/>
    </inertial>
  </link>
</robot>
