<!-- a mesh flattened by a zero scale factor -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm">
    <visual>
      <geometry>
        <mesh filename="package://quirk/meshes/arm.stl" scale="1 0 1"/>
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
