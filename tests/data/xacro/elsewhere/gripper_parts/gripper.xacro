<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="gripper" params="parent">
    <link name="finger"/>
    <joint name="finger_joint" type="prismatic">
      <parent link="${parent}"/>
      <child link="finger"/>
      <axis xyz="0 1 0"/>
      <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    </joint>
  </xacro:macro>
</robot>
