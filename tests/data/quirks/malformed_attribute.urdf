<!-- unquoted attribute -->
<robot name="quirk">
  <link name=base/>
</robot>
