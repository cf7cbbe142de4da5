<!-- valid gazebo extensions -->
<robot name="quirk">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <gazebo reference="arm">
    <mu1>0.5</mu1>
  </gazebo>
  <gazebo reference="j1">
    <implicitSpringDamper>true</implicitSpringDamper>
  </gazebo>
  <gazebo>
    <plugin name="ctrl" filename="libgazebo_ros_control.so"/>
  </gazebo>
</robot>
