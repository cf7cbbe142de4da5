<!-- the two rare types -->
<robot name="quirk">
  <link name="world"/>
  <link name="body"/>
  <link name="slider"/>
  <joint name="free" type="floating">
    <parent link="world"/>
    <child link="body"/>
  </joint>
  <joint name="plane" type="planar">
    <parent link="body"/>
    <child link="slider"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
