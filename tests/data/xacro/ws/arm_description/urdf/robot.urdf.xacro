<?xml version="1.0"?>
<robot name="pkg_robot" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- $(find arm_description) is this file's own package (package.xml two folders up). -->
  <xacro:include filename="$(find arm_description)/urdf/base.xacro"/>
  <xacro:base/>
</robot>
