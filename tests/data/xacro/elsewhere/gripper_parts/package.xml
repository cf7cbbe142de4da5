<?xml version="1.0"?>
<package format="3">
  <name>gripper_parts</name>
  <version>0.1.0</version>
  <description>Test package: not above the robot file; found by mapping or ROS_PACKAGE_PATH.</description>
  <maintainer email="dev@example.com">dev</maintainer>
  <license>BSD-3-Clause</license>
</package>
