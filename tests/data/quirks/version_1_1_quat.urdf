<!-- URDF 1.1 quaternion -->
<robot name="quirk" version="1.1">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.1" quat_xyzw="0 0 0.7071067811865476 0.7071067811865476"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
