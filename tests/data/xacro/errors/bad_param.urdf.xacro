<?xml version="1.0"?>
<robot name="bad" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="broken_macro.xacro"/>
  <link name="a"/>
  <xacro:wheel parent="a" link="oops"/>
</robot>
