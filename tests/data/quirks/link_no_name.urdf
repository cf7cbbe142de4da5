<!-- no name -->
<robot name="quirk">
  <link/>
</robot>
