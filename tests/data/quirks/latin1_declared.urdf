<?xml version="1.0" encoding="ISO-8859-1"?>
<robot name="quirk">
  <link name="base"/>
  <link name="bras_é"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="bras_é"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
