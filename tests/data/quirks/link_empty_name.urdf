<!-- empty name -->
<robot name="quirk">
  <link name=""/>
</robot>
