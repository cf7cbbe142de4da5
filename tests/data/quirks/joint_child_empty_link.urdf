<!-- child link="" -->
<robot name="quirk">
  <link name="base"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link=""/>
  </joint>
</robot>
