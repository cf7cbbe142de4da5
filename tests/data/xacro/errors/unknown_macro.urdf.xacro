<?xml version="1.0"?>
<robot name="bad" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a"/>
  <xacro:leg side="left"/>
</robot>
