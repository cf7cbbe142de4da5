<!-- the </visual> is never written -->
<robot name="quirk">
  <link name="base">
    <visual>
      <geometry>
        <sphere radius="0.1"/>
      </geometry>
  </link>
</robot>
