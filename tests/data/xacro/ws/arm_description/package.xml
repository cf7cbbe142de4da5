<?xml version="1.0"?>
<package format="3">
  <name>arm_description</name>
  <version>0.1.0</version>
  <description>Test package: found by walking up from a xacro file.</description>
  <maintainer email="dev@example.com">dev</maintainer>
  <license>BSD-3-Clause</license>
</package>
