<?xml version="1.0"?>
<robot name="bad" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a"/>
  <xacro:include filename="$(find no_such_package)/urdf/x.xacro"/>
</robot>
