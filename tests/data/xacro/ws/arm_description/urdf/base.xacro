<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="base">
    <link name="base_link">
      <visual>
        <geometry><mesh filename="package://arm_description/meshes/base.stl"/></geometry>
      </visual>
    </link>
  </xacro:macro>
</robot>
