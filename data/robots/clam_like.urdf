<?xml version="1.0"?>
<!-- A ClamArm-like 7-DOF servo arm (the paper's robot; reach about 0.45 m), written for
     pourplan. Joint origins, axes and limits as published for the ClamArm; all velocity
     limits 1 rad/s. Its real collision shapes are meshes: here each link carries a capsule
     (a cylinder with a sphere at each end) from its origin to the next joint. -->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.045" length="0.05"/></geometry></collision>
  </link>
  <link name="shoulder_pan_link">
    <collision><origin xyz="-0.0205 0.00105 0" rpy="0 -1.5708 -0"/><geometry><cylinder radius="0.022" length="0.0410537"/></geometry></collision>
    <collision><origin xyz="-0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="-0.041 0.0021 0"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="shoulder_pitch_link">
    <collision><origin xyz="-0.001 0 0.0603" rpy="0.0165822 -0 -1.5708"/><geometry><cylinder radius="0.022" length="0.120617"/></geometry></collision>
    <collision><origin xyz="-0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="-0.002 0 0.1206"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="elbow_roll_link">
    <collision><origin xyz="-0.0175 0 0" rpy="0 -1.5708 -0"/><geometry><cylinder radius="0.022" length="0.035"/></geometry></collision>
    <collision><origin xyz="-0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="-0.035 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="elbow_pitch_link">
    <collision><origin xyz="0 0.00405 -0.124" rpy="3.14159 -0.0326497 1.5708"/><geometry><cylinder radius="0.022" length="0.248132"/></geometry></collision>
    <collision><origin xyz="0 0 -0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="0 0.0081 -0.248"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="wrist_roll_link">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="wrist_pitch_link">
    <collision><origin xyz="0 0 0.04" rpy="-0 -0 -1.5708"/><geometry><cylinder radius="0.022" length="0.08"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="0 0 0.08"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="gripper_roll_link">
    <collision><origin xyz="0 0 0.03" rpy="-0 -0 -1.5708"/><geometry><cylinder radius="0.022" length="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.022"/></geometry></collision>
    <collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.022"/></geometry></collision>
  </link>
  <link name="gripper_tool"/>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/><child link="shoulder_pan_link"/>
    <origin xyz="0 0 0.05" rpy="0 1.570795 0"/><axis xyz="-1 0 0"/>
    <limit lower="-2.61799" upper="1.98395" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_pan_link"/><child link="shoulder_pitch_link"/>
    <origin xyz="-0.041 0.0021 0" rpy="-1.570795 0 1.570795"/><axis xyz="1 0 0"/>
    <limit lower="-1.19963" upper="1.89994" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="elbow_roll" type="revolute">
    <parent link="shoulder_pitch_link"/><child link="elbow_roll_link"/>
    <origin xyz="-0.002 0 0.1206" rpy="3.14159 1.570795 0"/><axis xyz="-1 0 0"/>
    <limit lower="-2.61799" upper="0.70563" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="elbow_pitch" type="revolute">
    <parent link="elbow_roll_link"/><child link="elbow_pitch_link"/>
    <origin xyz="-0.035 0 0" rpy="0.055 1.570795 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.59534" upper="1.93282" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="elbow_pitch_link"/><child link="wrist_roll_link"/>
    <origin xyz="0 0.0081 -0.248" rpy="0 1.570795 3.14159"/><axis xyz="1 0 0"/>
    <limit lower="-2.61799" upper="2.61288" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/><child link="wrist_pitch_link"/>
    <origin xyz="0 0 0.0001" rpy="0 1.570795 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.59534" upper="1.98395" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="gripper_roll" type="revolute">
    <parent link="wrist_pitch_link"/><child link="gripper_roll_link"/>
    <origin xyz="0 0 0.080" rpy="4.712385 -1.570795 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.61799" upper="2.61288" velocity="1.0" effort="2.5"/>
  </joint>
  <joint name="gripper_tool_joint" type="fixed">
    <parent link="gripper_roll_link"/><child link="gripper_tool"/><origin xyz="0 0 0.06"/>
  </joint>
</robot>
