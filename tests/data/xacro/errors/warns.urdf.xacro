<?xml version="1.0"?>
<robot name="warns" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="pi" value="3.14"/>
  <link name="a"/>
  ${xacro.warning('this robot is a test')}
</robot>
