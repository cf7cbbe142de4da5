<?xml version="1.0"?>
<robot name="yaml_robot" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- xacro.load_yaml reads a file relative to this one; !degrees converts to radians. -->
  <xacro:property name="cfg" value="${xacro.load_yaml('params.yaml')}"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 ${cfg.height}"/>
    <limit lower="${-cfg.limit}" upper="${cfg.limit}" effort="1" velocity="1"/>
  </joint>
</robot>
