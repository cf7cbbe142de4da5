<?xml version="1.0"?>
<!-- What arm.urdf.xacro expands to with its default arguments, written by hand:
     L = 0.25, so link2's joint is at z = 2 L = 0.5 and the tool at z = L + 0.05 = 0.3;
     yaw = pi/2 = 1.5707963267948966; limit = 170 deg = 2.9670597283903604 rad;
     radians(90) = 1.5707963267948966. -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1">
    <visual>
      <geometry><cylinder radius="0.02" length="0.1"/></geometry>
    </visual>
  </link>
  <joint name="link1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="10" velocity="1"/>
  </joint>
  <link name="link2">
    <visual>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
    </visual>
  </link>
  <joint name="link2_joint" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="10" velocity="1"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0 0 0.3" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
