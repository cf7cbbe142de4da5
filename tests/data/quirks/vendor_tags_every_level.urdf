<!-- declared vendor namespaces everywhere -->
<robot name="quirk" xmlns:drake="http://drake.mit.edu" xmlns:mj="urn:mujoco" drake:id="7">
  <drake:collision_filter_group name="g"/>
  <mujoco><compiler meshdir="m"/></mujoco>
  <link name="base" mj:body="b">
    <drake:proximity_properties/>
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
      <mj:extra/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" mj:frame="f"/>
      <geometry>
        <box size="1 1 1" mj:margin="0"/>
        <mj:hint/>
      </geometry>
      <material name="m"><color rgba="1 0 0 1"/><mj:shine/></material>
      <drake:illustration/>
    </visual>
  </link>
  <link name="arm"/>
  <joint name="j1" type="revolute" mj:armature="0.1">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1" mj:ref="0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1" drake:acceleration="3"/>
    <drake:rotor_inertia value="0.1"/>
  </joint>
  <ros2_control name="rc" type="system">
    <hardware><plugin>mock/Mock</plugin></hardware>
  </ros2_control>
</robot>
