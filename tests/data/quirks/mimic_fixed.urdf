<!-- ja is fixed -->
<robot name="quirk">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="ja" type="fixed">
    <parent link="base"/>
    <child link="a"/>
  </joint>
  <joint name="jb" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="ja" multiplier="-1" offset="0.5"/>
  </joint>
</robot>
