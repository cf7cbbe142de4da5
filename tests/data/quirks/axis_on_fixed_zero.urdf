<!-- fixed joints ignore the axis -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 0"/>
  </joint>
</robot>
