<!-- j1 twice -->
<robot name="quirk">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link="a"/>
  </joint>
  <joint name="j1" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
