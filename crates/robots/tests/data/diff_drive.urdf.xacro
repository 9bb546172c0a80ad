<?xml version="1.0"?>
<!-- A small differential-drive robot written as xacro source, for pfaff's tests (pfaff project,
     same licence as the repository). It follows the layout of the ROS xacro tutorials and of
     ROBOTIS's turtlebot3 description: properties for the dimensions, an argument for a name
     prefix, a math expression, and a macro instantiated once per wheel. The loaders must refuse
     it; diff_drive.urdf beside it is its expansion: `xacro diff_drive.urdf.xacro > diff_drive.urdf`
     (xacro 2.1.1). -->
<robot name="diff_drive" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:property name="wheel_radius" value="0.05"/>
  <xacro:property name="wheel_separation" value="0.30"/>
  <xacro:property name="wheel_mass" value="0.2"/>
  <xacro:property name="chassis_mass" value="2.0"/>

  <link name="${prefix}base_link">
    <inertial>
      <origin xyz="-0.05 0 0.05" rpy="0 0 0"/>
      <mass value="${chassis_mass}"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>
    </inertial>
  </link>

  <xacro:macro name="wheel" params="side y">
    <joint name="${prefix}wheel_${side}_joint" type="continuous">
      <parent link="${prefix}base_link"/>
      <child link="${prefix}wheel_${side}_link"/>
      <origin xyz="0 ${y} 0" rpy="${-pi/2} 0 0"/>
      <axis xyz="0 0 1"/>
    </joint>
    <link name="${prefix}wheel_${side}_link">
      <collision>
        <geometry>
          <cylinder radius="${wheel_radius}" length="0.02"/>
        </geometry>
      </collision>
      <inertial>
        <mass value="${wheel_mass}"/>
        <inertia ixx="1.3e-4" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="2.5e-4"/>
      </inertial>
    </link>
  </xacro:macro>

  <xacro:wheel side="left" y="${wheel_separation/2}"/>
  <xacro:wheel side="right" y="${-wheel_separation/2}"/>
</robot>
