<?xml version="1.0"?>
<robot name="with_gripper" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find gripper_parts)/gripper.xacro"/>
  <link name="palm"/>
  <xacro:gripper parent="palm"/>
</robot>
