<?xml version="1.0"?>
<!-- A two-link arm: args, properties, math, a macro from a relative include, a conditional. -->
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="with_tool" default="true"/>
  <xacro:arg name="length" default="0.25"/>

  <xacro:property name="L" value="$(arg length)"/>
  <xacro:property name="half_pi" value="${pi / 2}"/>

  <xacro:include filename="parts/link.xacro"/>

  <link name="$(arg prefix)base_link"/>
  <xacro:segment name="$(arg prefix)link1" parent="$(arg prefix)base_link" z="0.1" yaw="0"/>
  <xacro:segment name="$(arg prefix)link2" parent="$(arg prefix)link1" z="${2 * L}" yaw="${half_pi}"/>

  <xacro:if value="$(arg with_tool)">
    <link name="$(arg prefix)tool"/>
    <joint name="$(arg prefix)tool_joint" type="fixed">
      <parent link="$(arg prefix)link2"/>
      <child link="$(arg prefix)tool"/>
      <origin xyz="0 0 ${L + 0.05}" rpy="0 ${radians(90)} 0"/>
    </joint>
  </xacro:if>
  <xacro:unless value="$(arg with_tool)">
    <link name="$(arg prefix)flange"/>
    <joint name="$(arg prefix)flange_joint" type="fixed">
      <parent link="$(arg prefix)link2"/>
      <child link="$(arg prefix)flange"/>
    </joint>
  </xacro:unless>
</robot>
