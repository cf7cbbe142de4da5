<!-- a cycle beside the tree -->
<robot name="quirk">
  <link name="r"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="bc" type="fixed">
    <parent link="b"/>
    <child link="c"/>
  </joint>
  <joint name="cb" type="fixed">
    <parent link="c"/>
    <child link="b"/>
  </joint>
</robot>
