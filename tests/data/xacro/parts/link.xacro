<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- Included from ../arm.urdf.xacro by a relative path; includes ./limits.xacro in turn. -->
  <xacro:include filename="limits.xacro"/>
  <xacro:macro name="segment" params="name parent z yaw">
    <link name="${name}">
      <visual>
        <geometry><cylinder radius="0.02" length="${z}"/></geometry>
      </visual>
    </link>
    <joint name="${name}_joint" type="revolute">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="0 0 ${z}" rpy="0 0 ${yaw}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-limit}" upper="${limit}" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
