<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY len "0.5">
]>
<robot name="quirk">
  <link name="base">
    <visual>
      <geometry>
        <box size="&len; &len; &len;"/>
      </geometry>
    </visual>
  </link>
</robot>
