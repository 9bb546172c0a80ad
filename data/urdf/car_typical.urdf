<?xml version="1.0"?>
<!-- The single-track car of pfaff_robots::car with CarParams::TYPICAL (wheelbase 0.5 m, mass
     20 kg at 0.25 m ahead of the rear axle, yaw inertia 0.6 kg m2 about its centre of mass,
     steering-assembly inertia 0.02 kg m2 about the steering axis), written by hand for pfaff
     (data/urdf/README.md). The root link is the chassis, its origin on the rear axle; the
     wheels (radius 0.1 m) are massless, so that the kinetic energy is the car model's
     T = 1/2 m |dPc/dt|^2 + 1/2 Iz dtheta^2 + 1/2 Is (dtheta + dphi)^2 exactly. -->
<robot name="car_typical">
  <link name="chassis">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.6" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="0.6"/>
    </inertial>
  </link>
  <link name="rear_wheel">
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="rear_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="rear_wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="steering">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="steering_joint" type="revolute">
    <parent link="chassis"/><child link="steering"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="3"/>
  </joint>
  <link name="front_wheel">
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="steering"/><child link="front_wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
