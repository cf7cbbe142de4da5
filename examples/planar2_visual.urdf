<?xml version="1.0"?>
<!-- The planar two-joint arm with visuals: a translucent red and a green bar, and a small
     cylinder marking the end of the arm. -->
<robot name="planar2">
  <material name="red">
    <color rgba="1 0 0 0.8"/>
  </material>
  <material name="green">
    <color rgba="0 1 0 0.8"/>
  </material>

  <link name="base_link"/>
  <link name="link1">
    <visual>
      <origin xyz="0.5 0 0"/>
      <geometry>
        <box size="1 0.1 0.1"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
  <link name="link2">
    <visual>
      <origin xyz="0.5 0 0"/>
      <geometry>
        <box size="1 0.1 0.1"/>
      </geometry>
      <material name="green"/>
    </visual>
  </link>
  <link name="end">
    <visual>
      <geometry>
        <cylinder radius="0.05" length="0.2"/>
      </geometry>
    </visual>
  </link>

  <joint name="q1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="q2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="link2"/>
    <child link="end"/>
    <origin xyz="1 0 0"/>
  </joint>
</robot>
