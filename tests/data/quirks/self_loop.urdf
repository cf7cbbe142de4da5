<!-- x -> x -->
<robot name="quirk">
  <link name="r"/>
  <link name="x"/>
  <joint name="rx" type="fixed">
    <parent link="r"/>
    <child link="x"/>
  </joint>
  <joint name="xx" type="fixed">
    <parent link="x"/>
    <child link="x"/>
  </joint>
</robot>
