<?xml version="1.0"?>
<!-- A tractor with three on-axle trailers: pfaff_robots::trailers::NTrailer<3> with
     NTrailerParams::TYPICAL (tractor 30 kg, yaw inertia 1.5 kg m2 about its centre of mass
     0.2 m ahead of its axle; each trailer 10 kg and 0.5 kg m2 at its axle midpoint, hitched
     0.8 m ahead of it at the previous axle midpoint). Written for pfaff by
     scripts/make_trailers_urdf.py (data/urdf/README.md). Wheels (radius 0.1 m, the tractor's
     0.2 m either side of its axle midpoint, one per trailer) are massless, so that the kinetic
     energy is the NTrailer model's exactly. -->
<robot name="tractor_3_trailers">
  <link name="tractor">
    <inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="30"/>
      <inertia ixx="1.5" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="1.5"/></inertial>
  </link>
  <link name="tractor_left_wheel"><collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <joint name="tractor_left_wheel_joint" type="continuous">
    <parent link="tractor"/><child link="tractor_left_wheel"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="tractor_right_wheel"><collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <joint name="tractor_right_wheel_joint" type="continuous">
    <parent link="tractor"/><child link="tractor_right_wheel"/>
    <origin xyz="0 -0.2 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="trailer1">
    <inertial><origin xyz="-0.8 0 0" rpy="0 0 0"/><mass value="10"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <joint name="hitch1" type="continuous">
    <parent link="tractor"/><child link="trailer1"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="trailer1_wheel"><collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <joint name="trailer1_wheel_joint" type="continuous">
    <parent link="trailer1"/><child link="trailer1_wheel"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="trailer2">
    <inertial><origin xyz="-0.8 0 0" rpy="0 0 0"/><mass value="10"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <joint name="hitch2" type="continuous">
    <parent link="trailer1"/><child link="trailer2"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="trailer2_wheel"><collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <joint name="trailer2_wheel_joint" type="continuous">
    <parent link="trailer2"/><child link="trailer2_wheel"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="trailer3">
    <inertial><origin xyz="-0.8 0 0" rpy="0 0 0"/><mass value="10"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <joint name="hitch3" type="continuous">
    <parent link="trailer2"/><child link="trailer3"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="trailer3_wheel"><collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <joint name="trailer3_wheel_joint" type="continuous">
    <parent link="trailer3"/><child link="trailer3_wheel"/>
    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
