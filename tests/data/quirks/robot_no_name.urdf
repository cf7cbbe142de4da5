<!-- no name -->
<robot>
  <link name="base"/>
</robot>
