<!-- no parent element -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="fixed">
    <child link="arm"/>
  </joint>
</robot>
