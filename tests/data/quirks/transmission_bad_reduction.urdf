<!-- non-numeric reduction -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <transmission name="t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"/>
    <actuator name="m1">
      <mechanicalReduction>fifty</mechanicalReduction>
    </actuator>
  </transmission>
</robot>
