<?xml version="1.0"?>
<!--
  TurtleBot3 Waffle Pi for antnav, written for this project from published figures: the link
  geometry, joint origins and masses of ROBOTIS's turtlebot3_description (the Waffle Pi's
  collision box, wheel, caster, lidar and camera positions) and the TurtleBot3 e-manual; the
  Dynamixel XM430-W210-T of the e-manual's TurtleBot3 DYNAMIXEL appendix. Not a copy of the
  ROBOTIS file: visuals and meshes are left out (antnav reads collision and inertial data only).

  Frames: base_footprint on the ground, base_link 0.010 m above it; x forward, y left, z up.
  The wheel axle is at x = 0 in base_link, so base_link's planar origin is the rotation centre.
  The base is a 0.266 m square box behind the axle (x from -0.197 to 0.069 m): its farthest
  corner is 0.238 m from the axle centre (Nav2's TurtleBot3 Waffle params use robot_radius 0.22).
  The links sum to 1.554 kg; the spec sheet gives 1.8 kg for the whole robot.

  Inertias marked "computed" are the solid-body formulas for the link's collision shape and its
  mass (box: m(a^2+b^2)/12; cylinder: izz = m r^2/2, ixx = iyy = m(3r^2 + h^2)/12).

  Wheel joint limits come from the XM430-W210-T at 11.1 V: effort = stall torque 2.7 N m,
  velocity = no-load speed 70 rpm = 7.330 rad/s. The motor constants the simulator needs are in
  the sidecar file turtlebot3_waffle_pi.motors.toml next to this one.
-->
<robot name="turtlebot3_waffle_pi">

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <!-- Inertia computed (box). -->
  <link name="base_link">
    <collision>
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <geometry>
        <box size="0.266 0.266 0.094"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.3729096"/>
      <inertia ixx="9.1060517e-03" ixy="0" ixz="0"
               iyy="9.1060517e-03" iyz="0"
               izz="1.6190265e-02"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.144 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="2.7" velocity="7.330"/>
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
    <origin xyz="0 -0.144 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="2.7" velocity="7.330"/>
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

  <!-- Two sliding casters (skids), not wheels. Inertia computed (box). -->
  <joint name="caster_back_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_right_link"/>
    <origin xyz="-0.177 -0.064 -0.004" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_right_link">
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

  <joint name="caster_back_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_left_link"/>
    <origin xyz="-0.177 0.064 -0.004" rpy="0 0 0"/>
  </joint>

  <link name="caster_back_left_link">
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
    <origin xyz="0 0 0.068" rpy="0 0 0"/>
  </joint>

  <link name="imu_link"/>

  <!-- LDS lidar. Inertia computed (cylinder). -->
  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="-0.064 0 0.122" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <collision>
      <origin xyz="0.015 0 -0.0065" rpy="0 0 0"/>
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

  <!-- Raspberry Pi camera; no published mass (massless here). -->
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.073 -0.011 0.084" rpy="0 0 0"/>
  </joint>

  <link name="camera_link">
    <collision>
      <origin xyz="0.005 0.011 0.013" rpy="0 0 0"/>
      <geometry>
        <box size="0.015 0.030 0.027"/>
      </geometry>
    </collision>
  </link>

</robot>
