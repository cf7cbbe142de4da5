<!-- empty texture -->
<robot name="quirk">
  <material name="wood">
    <color rgba="0.6 0.4 0.2 1"/>
    <texture/>
  </material>
  <link name="base"/>
</robot>
