<!-- 1.2 feature in a 1.0 file -->
<robot name="quirk" version="1.0">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1" acceleration="5"/>
  </joint>
</robot>
