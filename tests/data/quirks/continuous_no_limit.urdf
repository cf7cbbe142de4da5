<!-- no limit needed -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
