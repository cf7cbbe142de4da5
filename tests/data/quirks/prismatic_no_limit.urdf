<!-- no limit -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="prismatic">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
