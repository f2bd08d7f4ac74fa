<?xml version="1.0"?>
<!--
  TurtleBot3 Burger for antnav, written for this project from published figures
  (ROBOTIS TurtleBot3 e-manual and spec sheet, the dimensions and masses ROBOTIS publishes for
  the Burger; Dynamixel XL430-W250-T e-manual). Not derived from the ROBOTIS description files.

  Frames: base_footprint on the ground, base_link 0.010 m above it; x forward, y left, z up.
  The wheel axle is at x = 0 in base_link, so base_link's planar origin is the rotation centre.
  Visual elements are left out: antnav only reads collision and inertial data.

  Inertias marked "computed" are not published; they are the solid-body formulas for the
  link's collision shape and its published mass (box: m(a^2+b^2)/12; cylinder: izz = m r^2/2,
  ixx = iyy = m(3r^2 + h^2)/12). The base_link off-diagonal terms are published as small and are
  set to zero here.

  Wheel joint limits come from the XL430-W250-T at 11.1 V: effort = stall torque 1.4 N m,
  velocity = no-load speed 57 rpm = 5.969 rad/s. The motor constants the simulator needs are in
  the sidecar file turtlebot3_burger.motors.toml next to this one.
-->
<robot name="turtlebot3_burger">

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <collision>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <geometry>
        <box size="0.140 0.140 0.143"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.82573504"/>
      <inertia ixx="2.2124416e-03" ixy="0" ixz="0"
               iyy="2.1193702e-03" iyz="0"
               izz="2.0064271e-03"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.080 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1.4" velocity="5.969"/>
  </joint>

  <link name="wheel_left_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder length="0.018" radius="0.033"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2.849894e-02"/>
      <inertia ixx="1.118e-05" ixy="0" ixz="0"
               iyy="1.118e-05" iyz="0"
               izz="2.0712558e-05"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.080 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1.4" velocity="5.969"/>
  </joint>

  <link name="wheel_right_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder length="0.018" radius="0.033"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2.849894e-02"/>
      <inertia ixx="1.118e-05" ixy="0" ixz="0"
               iyy="1.118e-05" iyz="0"
               izz="2.0712558e-05"/>
    </inertial>
  </link>

  <!-- A sliding caster (a skid), not a wheel. Inertia computed (box). -->
  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.081 0 -0.004" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.030 0.009 0.020"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.00417e-07" ixy="0" ixz="0"
               iyy="5.41667e-07" iyz="0"
               izz="4.08750e-07"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.032 0 0.068" rpy="0 0 0"/>
  </joint>

  <link name="imu_link"/>

  <!-- LDS-01 lidar. Inertia computed (cylinder). -->
  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="-0.032 0 0.172" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder length="0.0315" radius="0.055"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.114"/>
      <inertia ixx="9.563888e-05" ixy="0" ixz="0"
               iyy="9.563888e-05" iyz="0"
               izz="1.724250e-04"/>
    </inertial>
  </link>

</robot>
