<!-- Keyframes of the robot alone. MuJoCo 2.2.2 wants a keyframe's qpos to hold exactly nq numbers,
     so this file fits only a model whose degrees of freedom are the robot's (7 arm + 8 gripper
     joints): e.g. LoadCellModel(MjcfDir(), "<include file=\"panda_keyframes.xml\"/>"). Scenes
     that add free objects use twin::SetReadyPose() (twin/gripper_state.h), which sets the same
     state. -->
<mujoco>
  <keyframe>
    <!-- "ready": q = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4), gripper joints open (0), servos holding it. -->
    <key name="ready"
         qpos="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483
               0 0 0 0 0 0 0 0"
         ctrl="0 -0.7853981633974483 0 -2.356194490192345 0 1.5707963267948966 0.7853981633974483 0"/>
  </keyframe>
</mujoco>
