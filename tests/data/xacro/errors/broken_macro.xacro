<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="parent">
    <link name="wheel"/>
    <joint name="wheel_joint" type="continuous">
      <parent link="${parent}"/>
      <child link="wheel"/>
      <origin xyz="0 0 ${wheel_radius * 2}"/>
    </joint>
  </xacro:macro>
</robot>
