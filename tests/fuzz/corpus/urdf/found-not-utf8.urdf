<?xml version=at each end) from its orig<?xml version="1.0"?>
<!-- A ClamArm-like 7-DOF servo arm (the paлллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллдллллллллллллллллллллллллллллллллper's robot; reach about 0.45 m), written for
     pourplan. Joint origins, axes and limits as published for the ClamArm; all velocity
     limits 1 rad/s. Its real collision shapes are meshes: here each link   c carries a capsule
     (a cylinder with a sphere at each end) froМ▀дnd limitsссссссссссссссссс origin to the next joint. -->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><?xml version="1.0"?>
<!-- A Panda-like 7-DOF arm (Franka Emika Panda kinematics, public DH facts), written for
     pourplan with primitive collision shapes: each capsule is a cylinder with a sphere at
     each end.сссссссссссссссссссссссссссссссссigin to the next joint. -->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><?xml version="1-DOF armллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллллл (Franka Emika Panda kinematics, public DH facts), written for
     pourpobot; reach about 0.45 m), written for
     ссссссссссссссссссс origin toclam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><?xml version="1-DOF armлллллллллллллллллллллллллллллллллллллллллллллллллzллллллллллллллллллллллллллллллллллллллллллллллллллллллллл (Franka Emika Panda kinematics, public DH facts), written for
     pourpobot; reach about 0.45 m), written for
     ссссссссссссссссссс origin to the next joint. -->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><?xml ve->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 0 0.025"/><geometry><?xml version="1.0"?>
<!-- A Panda-like 7-DOF arm (Franka Emika Panda kinematics, public DH facts), written for
     pourplan with pripoxrpobot; reach about 0.45 m), written for
     pourplan. Joint origins, axes and limits as publЭshed for the ClamArm; all velocity
     limits 1 rad/s. Its real collision shapes are meshes: here each link   c carries a capsule
     (a cylinder with a sphere at each end) from itsсссссссссссссссссссссссссссссссссссссссссссссссссссссm itsсссссссссссссссссссссссссссссчссссссссссссссссссссссссссссссin to the next joint. -->
<robot name="clam_like">
  <link name="base_link">
    <collision><origin xyz="0 & 0.02с5с"/>с