<?xml version="1.0"?>
<!-- A differential drive with two passive castor wheels, written for pfaff's wheeled-URDF
     tests (tests/data/README.md): drive wheels r = 0.05 m on an axle through base_link's origin,
     track 0.30 m; castors 0.20 m behind, each a free vertical swivel and a wheel r = 0.025 m
     trailing 0.03 m behind the swivel axis. All wheels touch the plane z = -0.05 m at q = 0. -->
<robot name="castor_diff_drive">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.05" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <link name="left_wheel">
    <inertial><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.000375"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <inertial><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.000375"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.15 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.15 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="left_fork">
    <inertial><origin xyz="-0.015 0 -0.01" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/></inertial>
  </link>
  <link name="right_fork">
    <inertial><origin xyz="-0.015 0 -0.01" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/></inertial>
  </link>
  <joint name="left_swivel_joint" type="continuous">
    <parent link="base_link"/><child link="left_fork"/>
    <origin xyz="-0.2 0.1 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="right_swivel_joint" type="continuous">
    <parent link="base_link"/><child link="right_fork"/>
    <origin xyz="-0.2 -0.1 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="left_castor">
    <inertial><mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000016"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry></collision>
  </link>
  <link name="right_castor">
    <inertial><mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000016"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.025" length="0.01"/></geometry></collision>
  </link>
  <joint name="left_castor_joint" type="continuous">
    <parent link="left_fork"/><child link="left_castor"/>
    <origin xyz="-0.03 0 -0.025" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_castor_joint" type="continuous">
    <parent link="right_fork"/><child link="right_castor"/>
    <origin xyz="-0.03 0 -0.025" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
