<?xml version="1.0"?>
<!-- The smallest visible robot: one link drawn as a cylinder 0.6 m long, 0.2 m in radius,
     centred on the link frame with its axis along z. -->
<robot name="myfirst">
  <link name="base_link">
    <visual>
      <geometry>
        <cylinder length="0.6" radius="0.2"/>
      </geometry>
    </visual>
  </link>
</robot>
