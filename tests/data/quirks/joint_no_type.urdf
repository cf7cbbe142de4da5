<!-- no type -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1">
    <parent link="base"/>
    <child link="arm"/>
  </joint>
</robot>
