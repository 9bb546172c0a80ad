<?xml version="1.0" ?>
<!-- diff_drive.urdf.xacro beside this file, expanded by xacro 2.1.1 with its defaults (prefix=""):
     `xacro diff_drive.urdf.xacro > diff_drive.urdf`; xacro's generated header replaced by this comment. -->
<robot name="diff_drive">
  <link name="base_link">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.05 0 0.05"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>
    </inertial>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin rpy="-1.5707963267948966 0 0" xyz="0 0.15 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <collision>
      <geometry>
        <cylinder length="0.02" radius="0.05"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1.3e-4" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="2.5e-4"/>
    </inertial>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin rpy="-1.5707963267948966 0 0" xyz="0 -0.15 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <collision>
      <geometry>
        <cylinder length="0.02" radius="0.05"/>
      </geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1.3e-4" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="2.5e-4"/>
    </inertial>
  </link>
</robot>
