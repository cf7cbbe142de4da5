<?xml version="1.0"?>
<robot name="bad" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="dof" default="5"/>
  <xacro:if value="${$(arg dof) != 6}">
    ${xacro.fatal('only 6 joints are supported')}
  </xacro:if>
  <link name="a"/>
</robot>
