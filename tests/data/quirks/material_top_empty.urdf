<!-- empty material -->
<robot name="quirk">
  <material name="nothing"/>
  <link name="base"/>
</robot>
