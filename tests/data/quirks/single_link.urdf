<!-- the smallest valid robot -->
<robot name="quirk">
  <link name="base"/>
</robot>
