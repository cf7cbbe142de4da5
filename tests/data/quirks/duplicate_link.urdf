<!-- base twice -->
<robot name="quirk">
  <link name="base"/>
  <link name="base"/>
</robot>
