<!-- red twice -->
<robot name="quirk">
  <material name="red">
    <color rgba="1 0 0 1"/>
  </material>
  <material name="red">
    <color rgba="0.9 0 0 1"/>
  </material>
  <link name="base"/>
</robot>
