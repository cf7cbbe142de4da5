<!-- unusual but legal names -->
<robot name="my robot">
  <link name="base link"/>
  <link name="arm/upper:1"/>
  <link name="Greifer-ä"/>
  <joint name="joint 1" type="fixed">
    <parent link="base link"/>
    <child link="arm/upper:1"/>
  </joint>
  <joint name="ns:joint/2" type="fixed">
    <parent link="arm/upper:1"/>
    <child link="Greifer-ä"/>
  </joint>
</robot>
