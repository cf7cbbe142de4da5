<!-- only a material -->
<robot name="quirk">
  <material name="red">
    <color rgba="1 0 0 1"/>
  </material>
</robot>
