<!-- Robotiq 2F-85 bodies (the mechanism is described in robotiq_2f85.xml). Included inside
     panda_link7 by panda.xml. gripper_base frame = Franka flange frame turned -pi/4 about its z axis
     (so that the fingers close along the world y axis in the "ready" pose).
     Gripper frame (all coordinates below): x = pin axis, y = closing axis (left finger on +y),
     z = approach, pointing out of the gripper. z = 0 flange face; z = 0 .. 0.010 adapter plate
     (flange -> Robotiq coupling); z = 0.010 the gripper's mounting face. -->
<mujoco>
  <body name="gripper_base" childclass="gripper" pos="0 0 0.107" quat="0.9238795325112867 0 0 -0.3826834323650898">
    <inertial pos="0 0 0.045" mass="0.75" diaginertia="0.0012 0.0009 0.0008"/>
    <!-- Adapter plate (10 mm) and the gripper's housing. -->
    <geom name="gripper_adapter" type="cylinder" pos="0 0 0.005" size="0.0375 0.005" rgba="0.55 0.55 0.58 1"/>
    <geom name="gripper_housing" type="cylinder" pos="0 0 0.042" size="0.035 0.032"/>
    <!-- TCP: pad centre at a 40 mm opening (the pad centre moves z = 0.149 .. 0.162 over the stroke);
         z = approach, y = closing axis (toward the left pad). -->
    <site name="tcp" pos="0 0 0.160" size="0.004" rgba="0 1 0 1"/>
    <!-- Left finger (+y side). Driver (outer knuckle): actuated crank on the base. -->
    <body name="gripper_left_driver" pos="0 0.0306 0.0689">
      <inertial pos="0 0.018399 0.006844" mass="0.02" diaginertia="4e-6 4e-6 1e-6"/>
      <joint name="gripper_left_driver" class="gripper_driver" axis="1 0 0"/>
      <geom name="gripper_left_driver_geom" fromto="0 0 0 0 0.036798 0.013688" size="0.006"/>
      <!-- Coupler on the driver's tip; its tip is connected to the follower (equality). -->
      <body name="gripper_left_coupler" pos="0 0.036798 0.013688">
        <inertial pos="0 0 0.015" mass="0.01" diaginertia="1e-6 1e-6 2e-7"/>
        <joint name="gripper_left_coupler" class="gripper_coupler" axis="1 0 0"/>
        <geom name="gripper_left_coupler_geom" fromto="0 0 0 0 0 0.03" size="0.006"/>
      </body>
    </body>
    <!-- Spring link (inner knuckle = proximal phalanx): passive, parallel to driver + coupler. -->
    <body name="gripper_left_spring_link" pos="0 0.0127 0.0754">
      <inertial pos="0 0.018399 0.021844" mass="0.02" diaginertia="6e-6 6e-6 1e-6"/>
      <joint name="gripper_left_spring_link" class="gripper_passive" axis="1 0 0" range="-0.2 1.0"/>
      <geom name="gripper_left_proximal" fromto="0 0 0 0 0.036798 0.043688" size="0.009"/>
      <!-- Follower (distal phalanx, fingertip) with the pad. -->
      <body name="gripper_left_follower" pos="0 0.036798 0.043688">
        <inertial pos="0 0 0.025" mass="0.03" diaginertia="6e-6 6e-6 2e-6"/>
        <joint name="gripper_left_follower" class="gripper_passive" axis="1 0 0" range="-1.2 1.2"/>
        <geom name="gripper_left_distal" fromto="0 0 0 0 0.0179 -0.0065" size="0.006"/>
        <geom name="gripper_left_tip" fromto="0 0 0 0 0 0.012" size="0.0065"/>
        <geom name="gripper_left_pad" class="gripper_pad" fromto="0 0 0.015 0 0 0.045"/>
      </body>
    </body>
    <!-- Right finger (-y side). Driver (outer knuckle): actuated crank on the base. -->
    <body name="gripper_right_driver" pos="0 -0.0306 0.0689">
      <inertial pos="0 -0.018399 0.006844" mass="0.02" diaginertia="4e-6 4e-6 1e-6"/>
      <joint name="gripper_right_driver" class="gripper_driver" axis="-1 0 0"/>
      <geom name="gripper_right_driver_geom" fromto="0 0 0 0 -0.036798 0.013688" size="0.006"/>
      <!-- Coupler on the driver's tip; its tip is connected to the follower (equality). -->
      <body name="gripper_right_coupler" pos="0 -0.036798 0.013688">
        <inertial pos="0 0 0.015" mass="0.01" diaginertia="1e-6 1e-6 2e-7"/>
        <joint name="gripper_right_coupler" class="gripper_coupler" axis="-1 0 0"/>
        <geom name="gripper_right_coupler_geom" fromto="0 0 0 0 0 0.03" size="0.006"/>
      </body>
    </body>
    <!-- Spring link (inner knuckle = proximal phalanx): passive, parallel to driver + coupler. -->
    <body name="gripper_right_spring_link" pos="0 -0.0127 0.0754">
      <inertial pos="0 -0.018399 0.021844" mass="0.02" diaginertia="6e-6 6e-6 1e-6"/>
      <joint name="gripper_right_spring_link" class="gripper_passive" axis="-1 0 0" range="-0.2 1.0"/>
      <geom name="gripper_right_proximal" fromto="0 0 0 0 -0.036798 0.043688" size="0.009"/>
      <!-- Follower (distal phalanx, fingertip) with the pad. -->
      <body name="gripper_right_follower" pos="0 -0.036798 0.043688">
        <inertial pos="0 0 0.025" mass="0.03" diaginertia="6e-6 6e-6 2e-6"/>
        <joint name="gripper_right_follower" class="gripper_passive" axis="-1 0 0" range="-1.2 1.2"/>
        <geom name="gripper_right_distal" fromto="0 0 0 0 -0.0179 -0.0065" size="0.006"/>
        <geom name="gripper_right_tip" fromto="0 0 0 0 0 0.012" size="0.0065"/>
        <geom name="gripper_right_pad" class="gripper_pad" fromto="0 0 0.015 0 0 0.045"/>
      </body>
    </body>
  </body>
</mujoco>
