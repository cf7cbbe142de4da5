<!-- a and b both roots -->
<robot name="quirk">
  <link name="a"/>
  <link name="b"/>
</robot>
