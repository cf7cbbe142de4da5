<?xml version="1.0"?>
<!-- Materials: a named top-level material used by reference, and an inline colour.
     The cylinder is moved down 0.3 m and then turned a quarter turn about y. -->
<robot name="materials">
  <material name="blue">
    <color rgba="0 0 0.8 1"/>
  </material>

  <link name="base_link">
    <visual name="body">
      <origin xyz="0 0 -0.3" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder length="0.6" radius="0.2"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <visual name="cap">
      <origin xyz="0 0 0.05"/>
      <geometry>
        <box size="0.1 0.2 0.1"/>
      </geometry>
      <material name="orange">
        <color rgba="1 0.5 0 1"/>
      </material>
    </visual>
  </link>
</robot>
