<?xml version="1.0"?>
<!-- A Panda-like 7-DOF arm (Franka Emika Panda kinematics, public DH facts), written for
     pourplan with primitive collision shapes: each capsule is a cylinder with a sphere at
     each end. Joint limits and velocity limits as published for the Panda. -->
<robot name="panda_like">
  <link name="panda_link0">
    <collision><origin xyz="-0.075 0 0.06" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.06" length="0.03"/></geometry></collision>
    <collision><origin xyz="-0.09 0 0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="-0.06 0 0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <collision><origin xyz="0 0 -0.1915" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.283"/></geometry></collision>
    <collision><origin xyz="0 0 -0.333"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 -0.05"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 0 -0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <collision><origin xyz="0 0 -0.145" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry></collision>
    <collision><origin xyz="0 0 -0.22"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 -0.07"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 0 -0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <collision><origin xyz="0 0 -0.26" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.31"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0 -0.21"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0 0.08 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.025" length="0.14"/></geometry></collision>
    <collision><origin xyz="0 0.08 -0.2"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="0 0.08 -0.06"/><geometry><sphere radius="0.025"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.08"/></geometry></collision>
    <collision><origin xyz="0 0 -0.07"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.01"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.14"/></geometry></collision>
    <collision><origin xyz="0 0 -0.06"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><origin xyz="0 0 0.08"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="panda_flange"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link1"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="87"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="87"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="87"/>
  </joint>
  <joint name="panda_flange_joint" type="fixed">
    <parent link="panda_link7"/><child link="panda_flange"/><origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
