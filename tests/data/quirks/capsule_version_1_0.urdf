<!-- capsule in 1.0 -->
<robot name="quirk" version="1.0">
  <link name="base"/>
  <link name="arm">
    <visual>
      <geometry>
        <capsule radius="0.05" length="0.3"/>
      </geometry>
    </visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
