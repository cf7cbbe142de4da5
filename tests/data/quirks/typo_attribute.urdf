<?xml version="1.0"?>
<robot name="typo_attribute">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link="arm"/>
    <origin xzy="1 0 0"/>
  </joint>
</robot>
