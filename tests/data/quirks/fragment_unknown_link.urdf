<!-- the links live in another file -->
<robot name="part">
  <link name="gripper"/>
  <joint name="mount" type="fixed">
    <parent link="arm_tip"/>
    <child link="gripper"/>
  </joint>
</robot>
