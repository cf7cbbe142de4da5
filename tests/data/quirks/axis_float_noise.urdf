<!-- CAD noise -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="-1.2246467991473532e-16 0.0 0.99999999999"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
